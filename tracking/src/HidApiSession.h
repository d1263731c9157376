#pragma once
// hidapi's library-wide initialisation, shared by every open HID device.

#include <string>

namespace cw::tracking::detail {

/// A hold on hidapi's process-global state. hid_init() and hid_exit() set up and tear down state
/// that all hid_device handles of the process share (the backend's global error string, locale
/// setup), so a device that called hid_exit() when it closed would pull that state from under
/// every other device still open (a second SpaceMouse, a device on another tracker's thread).
/// The holds are therefore counted: the first one calls hid_init(), the last one to go calls
/// hid_exit(). The count mirrors hidapi's own global and is the only process-wide mutable state in
/// this module.
class HidApiSession {
public:
    /// A hold; throws cw::Error ("hidapi: hid_init failed: ...") when hid_init() fails.
    static HidApiSession acquire();

    HidApiSession(HidApiSession&& other) noexcept : m_held(other.m_held) { other.m_held = false; }
    HidApiSession& operator=(HidApiSession&& other) noexcept;
    HidApiSession(const HidApiSession&) = delete;
    HidApiSession& operator=(const HidApiSession&) = delete;
    ~HidApiSession() { release(); }

private:
    HidApiSession() = default;
    void release() noexcept;
    bool m_held = false;
};

/// hidapi's wide-character strings (errors, serial numbers) as UTF-8-safe ASCII: characters
/// outside ASCII become '?'. Null gives "".
std::string narrowHidString(const wchar_t* text);

}  // namespace cw::tracking::detail
