// The tracker's thread and fault rules, driven by a scripted device (the device is test input;
// the Tracker is the code under test). The real drivers have their own byte-level tests.
#include <cw/tracking/Tracker.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include <cw/core/Clock.h>
#include <cw/core/Error.h>

#include "ThrownError.h"

namespace cw::tracking {
namespace {

using namespace std::chrono_literals;
using cw::test::thrownMessage;

/// One step of a scripted device: what poll() does when it is reached.
enum class Step { Sample, Garbage, Lost, Throw, Finish };

class ScriptedDevice final : public TrackerDevice {
public:
    ScriptedDevice(int failedOpens, std::deque<Step> script) : m_failedOpens(failedOpens), m_script(std::move(script)) {}
    void open() override {
        if (m_failedOpens-- > 0) throw Error("scripted device", "not plugged in");
    }
    PollStatus poll(std::chrono::milliseconds timeout, SampleSink& sink) override {
        if (m_script.empty()) {  // a device with nothing to say blocks for (part of) its timeout
            std::this_thread::sleep_for(std::min<std::chrono::milliseconds>(timeout, 10ms));
            return PollStatus::Ok;
        }
        const Step step = m_script.front();
        m_script.pop_front();
        switch (step) {
        case Step::Sample: {
            TrackerSample sample;
            sample.time_s = sink.clock().now_s();
            sample.frame = ++m_frame;
            sample.hasPose = true;
            sample.pose.position_m = glm::dvec3(1.0, 0.0, 0.0);
            sink.countPacket();
            sink.publish("head", sample);
            return PollStatus::Ok;
        }
        case Step::Garbage: sink.countMalformed("scripted garbage"); return PollStatus::Ok;
        case Step::Lost: return PollStatus::Lost;
        case Step::Throw: throw std::runtime_error("scripted fault");
        case Step::Finish: return PollStatus::Finished;
        }
        return PollStatus::Ok;
    }
    void close() noexcept override {}

private:
    int m_failedOpens;
    std::deque<Step> m_script;
    std::uint64_t m_frame = 0;
};

/// Waits until `done` holds, checked after everything `tracker`'s thread does. With `clock`, time
/// moves on by 0.1 s at every check that fails, so the thread lives through simulated time while the
/// test waits. The real deadline only bounds a failing test.
bool waitFor(const Tracker& tracker, const std::function<bool()>& done, ManualClock* clock = nullptr) {
    if (!clock) return tracker.waitUntil(done, 60s);
    const auto end = std::chrono::steady_clock::now() + 60s;
    while (!tracker.waitUntil(done, 1ms)) {
        if (std::chrono::steady_clock::now() > end) return false;
        clock->advance(0.1);
    }
    return true;
}

TEST(Tracker, MapsSamplesIntoTheWallFrameAndTellsTheListener) {
    TrackerOptions options;
    // Device x axis is wall z, and the device origin is 2 m up.
    options.T_wall_device.rotation = glm::angleAxis(-glm::half_pi<double>(), glm::dvec3(0.0, 1.0, 0.0));
    options.T_wall_device.translation_m = glm::dvec3(0.0, 2.0, 0.0);
    std::mutex mutex;
    std::vector<std::string> heard;
    options.onSample = [&](std::string_view target, const TrackerSample&) {
        const std::lock_guard lock(mutex);
        heard.emplace_back(target);
    };
    auto tracker = Tracker::run(std::make_unique<ScriptedDevice>(0, std::deque{Step::Sample, Step::Finish}),
                                "scripted", options);
    ASSERT_TRUE(waitFor(*tracker, [&] { return tracker->stats().finished; }));
    const auto head = tracker->latest("head");
    ASSERT_TRUE(head);
    EXPECT_NEAR(head->pose.position_m.x, 0.0, 1e-12);
    EXPECT_NEAR(head->pose.position_m.y, 2.0, 1e-12);
    EXPECT_NEAR(head->pose.position_m.z, 1.0, 1e-12);
    const std::lock_guard lock(mutex);
    EXPECT_EQ(heard, (std::vector<std::string>{"head"}));
    EXPECT_EQ(tracker->stats().packets, 1u);
    EXPECT_EQ(tracker->stats().samples, 1u);
}

TEST(Tracker, RetriesAnAbsentDeviceAndReopensALostOne) {
    ManualClock clock;
    TrackerOptions options;
    options.clock = &clock;
    auto tracker = Tracker::run(
        std::make_unique<ScriptedDevice>(2, std::deque{Step::Sample, Step::Lost, Step::Throw, Step::Garbage,
                                                       Step::Sample, Step::Finish}),
        "scripted", options);
    EXPECT_TRUE(waitFor(*tracker, [&] { return !tracker->stats().lastError.empty(); }));
    EXPECT_NE(tracker->stats().lastError.find("not plugged in"), std::string::npos);
    // Time stands still: the thread waits out its reopen interval and never opens again.
    for (int i = 0; i < 20; ++i) std::this_thread::yield();
    EXPECT_EQ(tracker->stats().samples, 0u);
    ASSERT_TRUE(waitFor(*tracker, [&] { return tracker->stats().finished; }, &clock));
    EXPECT_GE(clock.now_s() - 1000.0, 4 * std::chrono::duration<double>(kReopenInterval).count())
        << "two failed opens, a loss and a fault: four reopen intervals of simulated time";
    const TrackerStats stats = tracker->stats();
    EXPECT_EQ(stats.samples, 2u);
    EXPECT_EQ(stats.malformed, 1u);
    EXPECT_EQ(stats.reconnects, 2u) << "once after Lost, once after the thrown fault";
    EXPECT_FALSE(stats.connected);
    EXPECT_EQ(tracker->latest("head")->frame, 2u);
}

TEST(Tracker, StopsWhileTheDeviceIsAbsentEvenIfTimeStandsStill) {
    // The reopen interval never passes on a clock that does not move: stopping must not wait for it.
    ManualClock clock;
    TrackerOptions options;
    options.clock = &clock;
    auto tracker = Tracker::run(std::make_unique<ScriptedDevice>(1000, std::deque<Step>{}), "absent", options);
    ASSERT_TRUE(waitFor(*tracker, [&] { return !tracker->stats().lastError.empty(); })) << "the first open failed";
    tracker.reset();  // returns (a hang here is the failure; ctest's timeout reports it)
    SUCCEED();
}

/// A device whose open() fails with something other than cw::Error, and whose wait between
/// attempts throws once the test says so: the thread's edges, not the device, decide what happens.
class FaultyDevice final : public TrackerDevice {
public:
    void open() override { throw std::runtime_error("faulty device: driver bug"); }
    PollStatus poll(std::chrono::milliseconds, SampleSink&) override { return PollStatus::Ok; }
    void close() noexcept override {}
    bool waitForArrival(std::chrono::milliseconds) override {
        if (breakWaiting.load()) throw std::logic_error("faulty device: waiting broke");
        return false;
    }

    std::atomic<bool> breakWaiting{false};
};

TEST(Tracker, DeviceThreadKeepsWhatADeviceThrowsAndNeverLetsItEscape) {
    auto device = std::make_unique<FaultyDevice>();
    FaultyDevice& faulty = *device;
    auto tracker = Tracker::run(std::move(device), "faulty", {});
    // An open that throws anything is kept as it was said, and retried.
    ASSERT_TRUE(waitFor(*tracker, [&] { return !tracker->stats().lastError.empty(); }));
    EXPECT_EQ(tracker->stats().lastError, "faulty device: driver bug");
    // What escapes the loop ends the thread with that said, instead of terminating the process.
    faulty.breakWaiting.store(true);
    ASSERT_TRUE(waitFor(*tracker, [&] { return tracker->stats().lastError.starts_with("device thread stopped"); }));
    EXPECT_EQ(tracker->stats().lastError, "device thread stopped: faulty device: waiting broke");
    EXPECT_FALSE(tracker->connected());
}

TEST(Tracker, OpenNamesABadSpec) {
    EXPECT_EQ(thrownMessage([] { Tracker::open("vicon:udp://:800", {}); }),
              "tracker 'vicon:udp://:800': unknown scheme 'vicon' (dtrack, opentrack, spacemouse, apriltag, replay)");
    EXPECT_EQ(thrownMessage([] { Tracker::open("dtrack:tcp://:5000", {}); }),
              "tracker 'dtrack:tcp://:5000': dtrack:tcp://:5000: 'tcp://:5000' is not udp://[HOST]:PORT");
    EXPECT_EQ(thrownMessage([] { Tracker::open("", {}); }),
              "tracker '': no scheme (dtrack:, opentrack:, spacemouse, apriltag:, replay:)");
}

}  // namespace
}  // namespace cw::tracking
