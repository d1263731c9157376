#pragma once
// When a driver whose device is not open scans for it again (hid_enumerate, opening the node).
// Without hot-plug news that is every attempt the tracker makes (every kReopenInterval, as
// before). With it, a scan follows an arrival at once, and otherwise only:
//   - after an arrival whose scan found nothing, every settleStep for settleWindow: libusb reports
//     the USB device as soon as the kernel enumerates it, before usbhid has bound its interfaces
//     and udev has made (and given permissions to) the hidraw node;
//   - afterLoss after the device was lost, once (a read error that was no unplugging);
//   - every rescanInterval as a safety net for news that never comes (a container whose libusb has
//     no udev events, a Bluetooth device, permissions changed by hand).
// The schedule only decides; the device thread waits in waitUntilScanDue(), which the tracker
// calls, in short slices, between a failed open() and the next (TrackerDevice::waitForArrival).

#include <chrono>
#include <memory>

#include "DeviceArrivals.h"

namespace cw::tracking::detail {

struct RescanTiming {
    std::chrono::milliseconds rescanInterval{5000};
    std::chrono::milliseconds settleStep{50};
    std::chrono::milliseconds settleWindow{2000};
    std::chrono::milliseconds afterLoss{500};
};

class RescanSchedule {
public:
    using Clock = std::chrono::steady_clock;

    /// `arrivals` null: no hot-plug news, every attempt scans and waiting is plain sleeping.
    RescanSchedule(std::shared_ptr<DeviceArrivals> arrivals, RescanTiming timing)
        : m_arrivals(std::move(arrivals)), m_timing(timing) {}

    bool hotplug() const noexcept { return m_arrivals != nullptr; }
    /// Whether open() should scan at `now` (the first attempt always does).
    bool scanDue(Clock::time_point now) const noexcept;
    /// A scan ran at `now` and found the device or not.
    void scanned(bool found, Clock::time_point now) noexcept;
    /// The open device was lost (or closed) at `now`.
    void lost(Clock::time_point now) noexcept;
    /// Waits at most `timeout` until a scan is due (an arrival, or one of the times above); true
    /// when it is, false after the whole timeout. Without hot-plug it sleeps `timeout`.
    bool waitUntilScanDue(std::chrono::milliseconds timeout);

private:
    /// The earliest time a scan is due without news.
    Clock::time_point nextScan() const noexcept;

    std::shared_ptr<DeviceArrivals> m_arrivals;
    RescanTiming m_timing;
    bool m_scanRequested = true;    // the first attempt, or an arrival taken by waitUntilScanDue
    bool m_arrivalTaken = false;    // the pending scan follows an arrival
    Clock::time_point m_lastScan{};
    Clock::time_point m_settleUntil{};
    Clock::time_point m_scanAfterLoss = Clock::time_point::max();
};

}  // namespace cw::tracking::detail
