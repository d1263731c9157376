// USB hot-plug for the SpaceMouse driver without USB hardware: the tests stand in for libusb and
// feed DeviceArrivals themselves, and the device they plug in and pull is a recorded report
// stream (.cwhid records played through RecordedHidSource). They check that an arrival makes the
// tracker open the device at once and that nothing else makes it scan, that an arrival before the
// hidraw node exists is followed up, that a departure closes the open device (and only that one),
// and that without hot-plug news the tracker still retries by interval. Every wait is for a
// condition, with a deadline far above what the outcome needs; no sleep decides anything.

#include <cw/core/Clock.h>
#include <cw/core/Error.h>
#include <cw/tracking/SpaceMouse.h>
#include <cw/tracking/Tracker.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "DeviceArrivals.h"
#include "HidRecording.h"
#include "HidReportSource.h"
#include "RecordingSink.h"
#include "RescanSchedule.h"
#include "SpaceMouseDriver.h"
#include "TestData.h"
#include "UsbHotplug.h"

namespace {

using namespace cw::tracking;
using namespace std::chrono_literals;
namespace detail = cw::tracking::detail;

constexpr std::chrono::seconds kGenerousDeadline{20};

/// Waits until `done` holds (checked after everything the tracker's thread does: scans happen in
/// its open attempts) or the generous deadline passes; returns whether it held.
bool waitFor(const Tracker& tracker, const std::function<bool()>& done) { return tracker.waitUntil(done, kGenerousDeadline); }

/// A puck pushed right (raw x 175: tx 0.5) at once, then nothing for ten minutes, so playback
/// never finishes while a test runs.
std::shared_ptr<const std::vector<detail::HidRecord>> pushedRightRecording() {
    auto records = std::make_shared<std::vector<detail::HidRecord>>();
    records->push_back({0, {1, 175, 0, 0, 0, 0, 0}});
    records->push_back({600'000'000, {1, 0, 0, 0, 0, 0, 0}});
    return records;
}

/// A recorded device that sits on the USB at `location`.
class PluggedSource final : public detail::HidReportSource {
public:
    PluggedSource(std::shared_ptr<const std::vector<detail::HidRecord>> records, detail::UsbLocation location)
        : m_playback(std::move(records), 1.0), m_location(location) {}
    detail::HidRead read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout, const cw::Clock& clock) override {
        return m_playback.read(buffer, timeout, clock);
    }
    std::optional<detail::UsbLocation> usbLocation() const override { return m_location; }

private:
    detail::RecordedHidSource m_playback;
    detail::UsbLocation m_location;
};

/// A SpaceMouse the test plugs in and pulls. A scan finds it while it is plugged (and its node is
/// ready); each scan is counted and timed.
class SimulatedSpaceMouse {
public:
    static constexpr detail::UsbLocation kLocation{3, 7};

    std::atomic<bool> plugged{false};
    /// Scans that still find nothing after plugging (udev has not made the hidraw node yet).
    std::atomic<int> unreadyScans{0};

    detail::HidSourceFactory factory() {
        return [this]() -> std::unique_ptr<detail::HidReportSource> {
            {
                const std::lock_guard lock(m_mutex);
                m_scanTimes.push_back(std::chrono::steady_clock::now());
            }
            if (!plugged.load()) throw cw::Error("no SpaceMouse found (simulated)");
            if (unreadyScans.load() > 0) {
                unreadyScans.fetch_sub(1);
                throw cw::Error("no SpaceMouse found (simulated, node not ready)");
            }
            return std::make_unique<PluggedSource>(m_records, kLocation);
        };
    }
    int scans() const {
        const std::lock_guard lock(m_mutex);
        return static_cast<int>(m_scanTimes.size());
    }
    std::vector<std::chrono::steady_clock::time_point> scanTimes() const {
        const std::lock_guard lock(m_mutex);
        return m_scanTimes;
    }

private:
    std::shared_ptr<const std::vector<detail::HidRecord>> m_records = pushedRightRecording();
    mutable std::mutex m_mutex;
    std::vector<std::chrono::steady_clock::time_point> m_scanTimes;
};

/// Forwards to a device and counts the tracker's open() calls (scans are counted by the source).
class CountingDevice final : public TrackerDevice {
public:
    CountingDevice(std::unique_ptr<TrackerDevice> inner, std::atomic<int>& opens)
        : m_inner(std::move(inner)), m_opens(opens) {}
    void open() override {
        m_opens.fetch_add(1);
        m_inner->open();
    }
    PollStatus poll(std::chrono::milliseconds timeout, SampleSink& sink) override { return m_inner->poll(timeout, sink); }
    void close() noexcept override { m_inner->close(); }
    bool waitForArrival(std::chrono::milliseconds timeout) override { return m_inner->waitForArrival(timeout); }

private:
    std::unique_ptr<TrackerDevice> m_inner;
    std::atomic<int>& m_opens;
};

detail::HotplugNews newsFrom(std::shared_ptr<detail::DeviceArrivals> arrivals, detail::RescanTiming timing = {}) {
    detail::HotplugNews news;
    news.arrivals = std::move(arrivals);
    news.timing = timing;
    news.waitingNote = ", waiting (test)";
    return news;
}

/// Hot-plug news whose safety-net rescan is an hour away: within a test only an arrival (or a
/// loss) can make the driver scan.
detail::RescanTiming arrivalsOnly() {
    detail::RescanTiming timing;
    timing.rescanInterval = std::chrono::hours(1);
    return timing;
}

struct RunningTracker {
    std::atomic<int> opens{0};
    std::unique_ptr<Tracker> tracker;

    RunningTracker(SimulatedSpaceMouse& mouse, detail::HotplugNews news) {
        auto driver = detail::makeSpaceMouseDriver(mouse.factory(), std::move(news), std::nullopt);
        tracker = Tracker::run(std::make_unique<CountingDevice>(std::move(driver), opens), "simulated", {});
    }
    bool pushedRight() const {
        const std::optional<TrackerSample> sample = tracker->latest(kSpaceMouseTarget);
        return sample && sample->axes[0] == 0.5f;
    }
    bool atRest() const {
        const std::optional<TrackerSample> sample = tracker->latest(kSpaceMouseTarget);
        if (!sample) return false;
        for (int axis = 0; axis < 6; ++axis)
            if (sample->axes[axis] != 0.0f) return false;
        return true;
    }
};

// ---- the driver in a tracker ---------------------------------------------------------------

TEST(SpaceMouseHotplug, AnArrivalOpensTheDeviceAtOnceAndNothingElseScans) {
    SimulatedSpaceMouse mouse;
    auto arrivals = std::make_shared<detail::DeviceArrivals>();
    RunningTracker running(mouse, newsFrom(arrivals, arrivalsOnly()));

    // Three attempts of the tracker (about a second), one scan: the first; the rest just repeat its answer.
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return running.opens.load() >= 3; }));
    EXPECT_EQ(mouse.scans(), 1);
    EXPECT_FALSE(running.tracker->connected());
    EXPECT_EQ(running.tracker->stats().lastError, "no SpaceMouse found (simulated), waiting (test)");

    mouse.plugged = true;
    arrivals->notifyArrived();
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return running.tracker->connected(); })) << "the next scan is an hour away";
    EXPECT_EQ(mouse.scans(), 2);
    EXPECT_TRUE(waitFor(*running.tracker, [&] { return running.pushedRight(); }));
    EXPECT_EQ(running.tracker->stats().reconnects, 0u);
}

TEST(SpaceMouseHotplug, AnArrivalBeforeTheNodeIsReadyIsFollowedUpUntilItOpens) {
    SimulatedSpaceMouse mouse;
    auto arrivals = std::make_shared<detail::DeviceArrivals>();
    RunningTracker running(mouse, newsFrom(arrivals, arrivalsOnly()));
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return mouse.scans() >= 1; }));

    mouse.unreadyScans = 2;
    mouse.plugged = true;
    arrivals->notifyArrived();
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return running.tracker->connected(); }));
    EXPECT_EQ(mouse.scans(), 1 + 3) << "the arrival's scan and two follow-ups found no node, the third opened it";
}

TEST(SpaceMouseHotplug, ADepartureClosesTheOpenDeviceAtRestAndTheNextArrivalReopensIt) {
    SimulatedSpaceMouse mouse;
    mouse.plugged = true;
    auto arrivals = std::make_shared<detail::DeviceArrivals>();
    RunningTracker running(mouse, newsFrom(arrivals, arrivalsOnly()));
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return running.tracker->connected() && running.pushedRight(); }));
    EXPECT_EQ(mouse.scans(), 1);

    // The recording would go on playing: only the departure news can close it.
    mouse.plugged = false;
    arrivals->notifyLeft(SimulatedSpaceMouse::kLocation);
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return !running.tracker->connected(); }));
    EXPECT_TRUE(running.atRest()) << "a pulled puck must not stay deflected";
    // One scan follows a loss (it might have been a read error, not a pull); it finds nothing.
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return mouse.scans() == 2; }));

    mouse.plugged = true;
    arrivals->notifyArrived();
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return running.tracker->connected() && running.pushedRight(); }));
    EXPECT_EQ(mouse.scans(), 3);
    EXPECT_EQ(running.tracker->stats().reconnects, 1u);
}

TEST(SpaceMouseHotplug, WithoutNewsTheTrackerRetriesByInterval) {
    SimulatedSpaceMouse mouse;
    RunningTracker running(mouse, newsFrom(nullptr));
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return mouse.scans() >= 2; }));
    mouse.plugged = true;  // and nobody says so
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return running.tracker->connected(); }));
    EXPECT_EQ(mouse.scans(), running.opens.load()) << "every attempt scans";

    const auto times = mouse.scanTimes();
    for (std::size_t i = 1; i < times.size(); ++i)
        EXPECT_GE(times[i] - times[i - 1], kReopenInterval) << "scan " << i << " came before the interval";
}

TEST(SpaceMouseHotplug, AMissedArrivalIsCaughtByTheSafetyNetRescan) {
    SimulatedSpaceMouse mouse;
    auto arrivals = std::make_shared<detail::DeviceArrivals>();
    detail::RescanTiming timing;
    timing.rescanInterval = 300ms;
    RunningTracker running(mouse, newsFrom(arrivals, timing));
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return mouse.scans() >= 1; }));
    mouse.plugged = true;  // libusb missed it
    ASSERT_TRUE(waitFor(*running.tracker, [&] { return running.tracker->connected(); }));
    const auto times = mouse.scanTimes();
    for (std::size_t i = 1; i < times.size(); ++i) EXPECT_GE(times[i] - times[i - 1], timing.rescanInterval);
}

// ---- the driver alone ------------------------------------------------------------------------

TEST(SpaceMouseHotplug, OnlyTheOpenDevicesOwnDepartureClosesIt) {
    SimulatedSpaceMouse mouse;
    mouse.plugged = true;
    auto arrivals = std::make_shared<detail::DeviceArrivals>();
    auto device = detail::makeSpaceMouseDriver(mouse.factory(), newsFrom(arrivals), std::nullopt);
    arrivals->notifyLeft(SimulatedSpaceMouse::kLocation);  // an earlier plugging of it, before open
    device->open();
    cw::test::RecordingSink sink;
    EXPECT_EQ(device->poll(20ms, sink), PollStatus::Ok);
    ASSERT_EQ(sink.published.size(), 1u);

    arrivals->notifyLeft({3, 8});  // another device on the same bus
    EXPECT_EQ(device->poll(10ms, sink), PollStatus::Ok);
    arrivals->notifyLeft(SimulatedSpaceMouse::kLocation);
    EXPECT_EQ(device->poll(10ms, sink), PollStatus::Lost);
    ASSERT_EQ(sink.published.size(), 2u);
    EXPECT_EQ(sink.published.back().sample.axes[0], 0.0f) << "the loss publishes the puck at rest";
    device->close();
}

// ---- the pieces ------------------------------------------------------------------------------

TEST(DeviceArrivals, AnArrivalIsLatchedAndTakenOnce) {
    detail::DeviceArrivals arrivals;
    EXPECT_FALSE(arrivals.waitForArrival(0ms));
    arrivals.notifyArrived();
    arrivals.notifyArrived();
    EXPECT_TRUE(arrivals.waitForArrival(0ms)) << "an arrival before the wait is not lost";
    EXPECT_FALSE(arrivals.waitForArrival(0ms)) << "two arrivals before a wait are one scan's worth";
}

TEST(DeviceArrivals, AnArrivalFromAnotherThreadEndsALongWait) {
    detail::DeviceArrivals arrivals;
    std::atomic<bool> waiting{false};
    std::jthread notifier([&] {
        while (!waiting.load()) std::this_thread::yield();
        arrivals.notifyArrived();
    });
    waiting = true;
    EXPECT_TRUE(arrivals.waitForArrival(std::chrono::minutes(10)));
}

TEST(DeviceArrivals, DeparturesAreTakenByLocationOnceAndKeptBounded) {
    detail::DeviceArrivals arrivals;
    arrivals.notifyLeft({1, 4});
    arrivals.notifyLeft({2, 4});
    EXPECT_FALSE(arrivals.takeDeparture({1, 5}));
    EXPECT_TRUE(arrivals.takeDeparture({2, 4}));
    EXPECT_FALSE(arrivals.takeDeparture({2, 4}));
    arrivals.discardDepartures();
    EXPECT_FALSE(arrivals.takeDeparture({1, 4}));

    for (int address = 0; address <= static_cast<int>(detail::DeviceArrivals::kMaxDepartures); ++address)
        arrivals.notifyLeft({9, static_cast<std::uint8_t>(address)});
    EXPECT_FALSE(arrivals.takeDeparture({9, 0})) << "the oldest went when the list was full";
    EXPECT_TRUE(arrivals.takeDeparture({9, 1}));
    EXPECT_TRUE(arrivals.takeDeparture({9, static_cast<std::uint8_t>(detail::DeviceArrivals::kMaxDepartures)}));
}

TEST(RescanSchedule, ScansFirstThenOnlyOnNewsAfterALossOrByTheSafetyNet) {
    auto arrivals = std::make_shared<detail::DeviceArrivals>();
    detail::RescanTiming timing;  // rescan 5 s, settle 50 ms for 2 s, after a loss 500 ms
    detail::RescanSchedule schedule(arrivals, timing);
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_TRUE(schedule.scanDue(t0));
    schedule.scanned(false, t0);
    EXPECT_FALSE(schedule.scanDue(t0 + 4999ms));
    EXPECT_TRUE(schedule.scanDue(t0 + 5s));

    schedule.scanned(true, t0 + 5s);
    schedule.lost(t0 + 6s);
    EXPECT_FALSE(schedule.scanDue(t0 + 6s + 499ms));
    EXPECT_TRUE(schedule.scanDue(t0 + 6s + 500ms));
    schedule.scanned(false, t0 + 7s);
    EXPECT_FALSE(schedule.scanDue(t0 + 7s + 500ms)) << "the after-loss scan is a single one";
}

TEST(RescanSchedule, AFruitlessScanAfterAnArrivalIsFollowedUpForTheSettleWindow) {
    auto arrivals = std::make_shared<detail::DeviceArrivals>();
    detail::RescanTiming timing;
    detail::RescanSchedule schedule(arrivals, timing);
    auto now = std::chrono::steady_clock::now();
    schedule.scanned(false, now);
    arrivals->notifyArrived();
    EXPECT_TRUE(schedule.waitUntilScanDue(0ms));
    EXPECT_TRUE(schedule.scanDue(std::chrono::steady_clock::now()));
    now = std::chrono::steady_clock::now();
    schedule.scanned(false, now);
    const auto windowEnd = now + timing.settleWindow;
    int followUps = 0;
    while (schedule.scanDue(now + timing.settleStep) && now < windowEnd + timing.settleStep) {
        EXPECT_FALSE(schedule.scanDue(now + timing.settleStep - 1ms));
        now += timing.settleStep;
        schedule.scanned(false, now);
        ++followUps;
    }
    EXPECT_EQ(followUps, timing.settleWindow / timing.settleStep);
    EXPECT_FALSE(schedule.scanDue(now + timing.rescanInterval - 1ms)) << "after the window, the safety net only";
}

TEST(RescanSchedule, WithoutNewsEveryAttemptScansAndWaitingIsSleeping) {
    detail::RescanSchedule schedule(nullptr, {});
    const auto now = std::chrono::steady_clock::now();
    schedule.scanned(false, now);
    EXPECT_TRUE(schedule.scanDue(now));
    const auto before = std::chrono::steady_clock::now();
    EXPECT_FALSE(schedule.waitUntilScanDue(20ms));
    EXPECT_GE(std::chrono::steady_clock::now() - before, 20ms);
}

// ---- what libusb and sysfs give ------------------------------------------------------------

TEST(UsbHotplugMonitor, StartsOrSaysWhyNotInOneLineAndStopsCleanly) {
    for (const std::vector<detail::UsbId>& ids : {std::vector<detail::UsbId>{{0x256f, 0xc635}, {0x046d, 0xc626}},
                                                  std::vector<detail::UsbId>{}}) {
        auto arrivals = std::make_shared<detail::DeviceArrivals>();
        detail::UsbHotplugMonitor monitor(ids, arrivals);
        if (monitor.active()) {
            EXPECT_TRUE(monitor.unavailableReason().empty());
        } else {
            EXPECT_EQ(monitor.unavailableReason().rfind("libusb", 0), 0u) << monitor.unavailableReason();
            EXPECT_EQ(monitor.unavailableReason().find('\n'), std::string::npos);
        }
    }  // the destructor deregisters, joins and exits; a hang here times the test out
}

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path) << text;
}

TEST(UsbLocationOfHidraw, FollowsTheNodeToItsUsbDeviceInSysfs) {
    const std::filesystem::path sys = cw::test::scratchDirectory("UsbLocationOfHidraw") / "sys";
    const std::filesystem::path usbDevice = sys / "devices/pci0000:00/0000:00:14.0/usb3/3-2";
    const std::filesystem::path hidDevice = usbDevice / "3-2:1.0/0003:256F:C635.0004";
    writeText(usbDevice / "busnum", "3\n");
    writeText(usbDevice / "devnum", "17\n");
    writeText(usbDevice / "3-2:1.0/bInterfaceNumber", "00\n");
    std::filesystem::create_directories(hidDevice);
    std::filesystem::create_directories(sys / "class/hidraw/hidraw5");
    std::filesystem::create_symlink("../../../devices/pci0000:00/0000:00:14.0/usb3/3-2/3-2:1.0/0003:256F:C635.0004",
                                    sys / "class/hidraw/hidraw5/device");
    // A Bluetooth puck behind a USB adapter: its parent is an hci connection, not a USB interface.
    const std::filesystem::path bluetoothDevice = usbDevice / "3-2:1.0/bluetooth/hci0/hci0:256/0005:256F:C63A.0005";
    std::filesystem::create_directories(bluetoothDevice);
    std::filesystem::create_directories(sys / "class/hidraw/hidraw6");
    std::filesystem::create_symlink(bluetoothDevice, sys / "class/hidraw/hidraw6/device");

    const std::optional<detail::UsbLocation> found = detail::usbLocationOfHidraw("/dev/hidraw5", sys);
    ASSERT_TRUE(found);
    EXPECT_EQ(found->bus, 3);
    EXPECT_EQ(found->address, 17);
    EXPECT_FALSE(detail::usbLocationOfHidraw("/dev/hidraw6", sys));
    EXPECT_FALSE(detail::usbLocationOfHidraw("/dev/hidraw7", sys)) << "no such node";
    EXPECT_FALSE(detail::usbLocationOfHidraw("/dev/input/event3", sys)) << "not a hidraw node";
}

}  // namespace
