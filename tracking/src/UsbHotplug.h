#pragma once
// libusb's hot-plug notifications, turned into DeviceArrivals news for one driver. libusb is used
// for nothing else: the devices themselves are read through their kernel drivers (hidraw for the
// SpaceMouse), which libusb would have to detach.
//
// Each monitor has its own libusb context and its own event thread. The thread is the monitor's,
// not the device thread's wait, because the device thread spends its time blocked where libusb's
// descriptors cannot join in (inside hid_read_timeout, while the device is open), and a departure
// must still be heard then; and so that libusb stays in this one file, the drivers seeing only
// DeviceArrivals.

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "DeviceArrivals.h"

struct libusb_context;

namespace cw::tracking::detail {

class UsbHotplugMonitor {
public:
    /// Watches for devices with one of `ids` (every USB device when `ids` is empty) arriving and
    /// leaving, and tells `arrivals`. Never fails: where libusb cannot watch (libusb_init fails,
    /// as in a container without /dev/bus/usb, or the platform has no hot-plug), the monitor is
    /// inactive and unavailableReason() says why in one line.
    UsbHotplugMonitor(std::vector<UsbId> ids, std::shared_ptr<DeviceArrivals> arrivals);
    /// Deregisters the callbacks, stops and joins the event thread, then libusb_exit().
    ~UsbHotplugMonitor();
    UsbHotplugMonitor(const UsbHotplugMonitor&) = delete;
    UsbHotplugMonitor& operator=(const UsbHotplugMonitor&) = delete;

    bool active() const noexcept { return m_context != nullptr; }
    /// Why the monitor is inactive ("libusb_init failed: LIBUSB_ERROR_OTHER"); empty when active.
    const std::string& unavailableReason() const noexcept { return m_unavailableReason; }

    /// Called by libusb on the event thread (public only for the C callback's sake).
    void deliver(UsbId id, UsbLocation where, bool arrived) noexcept;

private:
    bool registerCallbacks();
    void deregisterCallbacks() noexcept;
    void handleEvents() noexcept;

    std::vector<UsbId> m_ids;
    std::shared_ptr<DeviceArrivals> m_arrivals;
    libusb_context* m_context = nullptr;
    std::vector<int> m_callbacks;  // libusb_hotplug_callback_handle values
    std::string m_unavailableReason;
    std::atomic<bool> m_stop{false};
    std::thread m_thread;
};

}  // namespace cw::tracking::detail
