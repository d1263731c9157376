#include "HidApiSession.h"

#include <mutex>

#include <hidapi.h>

#include <cw/core/Error.h>

namespace cw::tracking::detail {
namespace {

struct SessionCount {
    std::mutex mutex;
    int holds = 0;  // guarded by mutex; hid_init() ran iff holds > 0
};

SessionCount& sessionCount() {
    // Process-wide because the state it guards (hidapi's) is process-wide; see HidApiSession.
    static SessionCount count;
    return count;
}

}  // namespace

HidApiSession HidApiSession::acquire() {
    SessionCount& count = sessionCount();
    const std::lock_guard lock(count.mutex);
    if (count.holds == 0 && hid_init() != 0)
        throw Error("hidapi: hid_init failed: " + narrowHidString(hid_error(nullptr)));
    ++count.holds;
    HidApiSession session;
    session.m_held = true;
    return session;
}

HidApiSession& HidApiSession::operator=(HidApiSession&& other) noexcept {
    if (this != &other) {
        release();
        m_held = other.m_held;
        other.m_held = false;
    }
    return *this;
}

void HidApiSession::release() noexcept {
    if (!m_held) return;
    m_held = false;
    SessionCount& count = sessionCount();
    const std::lock_guard lock(count.mutex);
    if (--count.holds == 0) hid_exit();
}

std::string narrowHidString(const wchar_t* text) {
    std::string narrow;
    if (!text) return narrow;
    for (; *text; ++text) narrow += (*text > 0 && *text < 0x80) ? static_cast<char>(*text) : '?';
    return narrow;
}

}  // namespace cw::tracking::detail
