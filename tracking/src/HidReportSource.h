#pragma once
// Where HID input reports come from: a device through hidapi, or a recording played back at its
// recorded pace. The SpaceMouse driver reads both through this one interface, so playback drives
// exactly the decode-and-publish code a device does.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "DeviceArrivals.h"
#include "HidApiSession.h"
#include "HidRecording.h"
#include "PlaybackClock.h"

struct hid_device_;

namespace cw::tracking::detail {

struct HidRead {
    enum class Status {
        Report,    ///< `length` bytes of one report are in the buffer
        Timeout,   ///< nothing within the timeout
        Lost,      ///< the device went away (unplugged)
        Finished,  ///< a recording played to its end
    };
    Status status = Status::Timeout;
    std::size_t length = 0;
    /// The recorded time of a played-back report; std::nullopt for a live device.
    std::optional<std::uint64_t> recordedTime_us;
};

class HidReportSource {
public:
    virtual ~HidReportSource() = default;
    /// Waits at most `timeout` for one report and copies it into `buffer` (a longer one is cut).
    virtual HidRead read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout, const Clock& clock) = 0;
    /// Where the device sits on the USB, so that a hot-plug departure can be matched to it;
    /// std::nullopt when it is not a USB device (Bluetooth, a recording).
    virtual std::optional<UsbLocation> usbLocation() const { return std::nullopt; }
};

using HidId = UsbId;

/// The USB device behind the hidraw node `devicePath` ("/dev/hidraw3"), read from sysfs under
/// `sysRoot`: the nearest parent of /sys/class/hidraw/NAME/device with `busnum` and `devnum`.
/// std::nullopt for a node that is not a hidraw one or not on the USB.
std::optional<UsbLocation> usbLocationOfHidraw(const std::filesystem::path& devicePath,
                                               const std::filesystem::path& sysRoot = "/sys");

/// Which device to open: the first one with a known id, or one with this serial number or path.
struct HidSelector {
    std::vector<HidId> knownIds;
    std::string deviceKind;                 ///< for messages: "SpaceMouse"
    std::optional<std::string> serial;      ///< match the USB serial number
    std::optional<std::string> path;        ///< open this hidraw node (no id check)
};

/// A device opened through hidapi. Its hold on hidapi outlives the handle (member order).
class LiveHidSource final : public HidReportSource {
public:
    /// Never null; throws cw::Error with a one-line message when no matching device is there (or
    /// it cannot be opened).
    static std::unique_ptr<LiveHidSource> open(const HidSelector& selector);
    ~LiveHidSource() override;
    LiveHidSource(const LiveHidSource&) = delete;
    LiveHidSource& operator=(const LiveHidSource&) = delete;

    HidRead read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout, const Clock& clock) override;
    std::optional<UsbLocation> usbLocation() const override { return m_location; }

private:
    LiveHidSource(HidApiSession session, hid_device_* device, std::optional<UsbLocation> location)
        : m_session(std::move(session)), m_device(device), m_location(location) {}
    HidApiSession m_session;
    hid_device_* m_device;
    std::optional<UsbLocation> m_location;
};

/// A recording played back: each report is returned when its recorded time is due (the time of
/// the first report is the moment of construction), `speed` times faster; +infinity plays as fast
/// as possible.
class RecordedHidSource final : public HidReportSource {
public:
    RecordedHidSource(std::shared_ptr<const std::vector<HidRecord>> records, double speed);
    HidRead read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout, const Clock& clock) override;

private:
    std::shared_ptr<const std::vector<HidRecord>> m_records;
    std::size_t m_next = 0;
    PlaybackClock m_clock;
};

}  // namespace cw::tracking::detail
