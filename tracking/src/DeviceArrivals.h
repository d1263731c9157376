#pragma once
// Hot-plug news for one driver: a USB device it knows arrived, or one left. Fed by
// UsbHotplugMonitor (libusb) in production and directly by the tests, so the waiting it drives is
// tested without USB hardware; the drivers see only this class, never libusb.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

namespace cw::tracking::detail {

/// USB vendor and product id.
struct UsbId {
    std::uint16_t vendorId = 0;
    std::uint16_t productId = 0;
};

/// Where a USB device sits now: its bus number and device address (libusb_get_bus_number and
/// libusb_get_device_address; `busnum` and `devnum` in sysfs). The kernel gives a replugged
/// device a new address, so a location names one plugging of one device.
struct UsbLocation {
    std::uint8_t bus = 0;
    std::uint8_t address = 0;
    bool operator==(const UsbLocation&) const = default;
};

/// A thread-safe latch of arrivals and a short list of departures. Any thread notifies; one
/// driver (its device thread) waits and takes.
class DeviceArrivals {
public:
    /// A device arrived: wakes a waitForArrival() at once, or makes the next one return at once.
    void notifyArrived();
    /// The device at `where` left. Kept until takeDeparture() asks for it (the newest
    /// kMaxDepartures only: an old one names a device that is long gone anyway).
    void notifyLeft(UsbLocation where);

    /// Waits until an arrival is pending or `deadline` passes; true, and the arrival consumed,
    /// when one was pending. Arrivals before the call count (they are latched, not lost).
    bool waitForArrivalUntil(std::chrono::steady_clock::time_point deadline);
    bool waitForArrival(std::chrono::milliseconds timeout) {
        return waitForArrivalUntil(std::chrono::steady_clock::now() + timeout);
    }
    /// true, once, when the device at `where` was reported left.
    bool takeDeparture(UsbLocation where);
    /// Forgets the departures reported so far (a device just opened is not one of them).
    void discardDepartures();

    static constexpr std::size_t kMaxDepartures = 16;

private:
    std::mutex m_mutex;
    std::condition_variable m_arrived;
    bool m_arrivalPending = false;        // guarded by m_mutex
    std::vector<UsbLocation> m_departed;  // guarded by m_mutex, oldest first
};

}  // namespace cw::tracking::detail
