#pragma once
// The SpaceMouse driver over any source of HID reports, for makeSpaceMouseDevice() and for the
// tests, which hand it recorded reports and drive its hot-plug news themselves.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <cw/tracking/TrackerDevice.h>

#include "DeviceArrivals.h"
#include "HidRecording.h"
#include "HidReportSource.h"
#include "RescanSchedule.h"
#include "UsbHotplug.h"

namespace cw::tracking::detail {

/// Makes a source of reports anew on every scan (so a replugged device is found again); never
/// null, throws cw::Error with a one-line message when the device is not there.
using HidSourceFactory = std::function<std::unique_ptr<HidReportSource>()>;

/// How the driver hears that its device arrived or left.
struct HotplugNews {
    /// null: no news, every open() scans (the tracker retries every kReopenInterval).
    std::shared_ptr<DeviceArrivals> arrivals;
    RescanTiming timing;
    /// What feeds `arrivals` in production; the driver keeps it alive. null in the tests.
    std::unique_ptr<UsbHotplugMonitor> monitor;
    /// Appended to the message of every open() that finds no device (", waiting for USB hot-plug").
    std::string waitingNote;
};

std::unique_ptr<TrackerDevice> makeSpaceMouseDriver(HidSourceFactory makeSource, HotplugNews news,
                                                    std::optional<HidRecordingWriter> recorder);

}  // namespace cw::tracking::detail
