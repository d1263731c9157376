// Replay files: our CSV written and read back bit-exact, malformed files refused with file, line
// and column, the real motion-capture file, the atomic writer, and the replay device's order,
// pacing, timeouts and loops.

#include <cw/tracking/Replay.h>
#include <cw/tracking/Tracker.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <cw/core/Clock.h>

#include "RecordingSink.h"
#include "TestData.h"
#include "ThrownError.h"

namespace {

using cw::test::thrownMessage;

using namespace cw::tracking;
using namespace std::chrono_literals;

using CollectingSink = cw::test::RecordingSink;
using cw::ManualClock;

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

std::string readText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<std::string> entries(const std::filesystem::path& directory) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(directory)) names.push_back(entry.path().filename().string());
    return names;
}

bool sameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

TrackerSample posed(glm::dvec3 position_m, glm::dquat orientation) {
    TrackerSample sample;
    sample.hasPose = true;
    sample.pose.position_m = position_m;
    sample.pose.orientation = glm::normalize(orientation);
    return sample;
}

std::unique_ptr<TrackerDevice> makeDevice(const std::string& specText) {
    return makeReplayDevice(parseTrackerSpec(specText));
}

PollStatus pollToEnd(TrackerDevice& device, SampleSink& sink, std::chrono::milliseconds timeout = 50ms) {
    const auto giveUp = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < giveUp) {
        const PollStatus status = device.poll(timeout, sink);
        if (status != PollStatus::Ok) return status;
    }
    return PollStatus::Ok;
}

/// A file of `rows` head rows, `step_s` apart from time `start_s`.
std::string headRows(int rows, double start_s, double step_s) {
    std::string text = std::string(kReplayCsvHeader) + "\n";
    for (int i = 0; i < rows; ++i)
        text += std::to_string(start_s + i * step_s) + ",head," + std::to_string(0.01 * i) + ",1.7,0.5,1,0,0,0,0,\n";
    return text;
}

// ---- writing and reading our format --------------------------------------------------------

TEST(ReplayWriter, RoundTripIsBitExact) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayWriter.RoundTrip") / "session.csv";
    std::vector<std::pair<std::string, TrackerSample>> written;
    written.emplace_back("head", posed({0.1, 1.0 / 3.0, -2.718281828459045}, glm::dquat(0.3, -0.1, 0.7, 0.2)));
    written.emplace_back("body 3", posed({1e-300, -1e300, 5e-324}, glm::dquat(1, 0, 0, 0)));
    written.back().second.buttons = 0xffffffffu;
    TrackerSample puck;  // no pose, six axes
    puck.buttons = 5;
    puck.axisCount = 6;
    puck.axes = {0.1f, -1.0f, 1.0f, 1e-7f, -0.333333343f, 0.0f, 0, 0};
    written.emplace_back("spacemouse", puck);
    TrackerSample wand = posed({-0.0, 2, 3}, glm::dquat(0.5, 0.5, -0.5, 0.5));
    wand.axisCount = 8;
    for (int i = 0; i < 8; ++i) wand.axes[i] = -1.0f + 0.25f * static_cast<float>(i);
    written.emplace_back("wand", wand);
    written.emplace_back("empty", TrackerSample{});
    const double times_s[] = {0.0, 1e-9, 12345.678901234567, 1606153863.3622961, -4.5};

    ReplayWriter writer = ReplayWriter::create(path);
    for (std::size_t i = 0; i < written.size(); ++i)
        ASSERT_TRUE(writer.write(written[i].first, written[i].second, times_s[i]));
    EXPECT_EQ(writer.rowsWritten(), written.size());
    writer.commit();

    const ReplayReader reader = ReplayReader::read(path);
    EXPECT_EQ(reader.format(), ReplayFormat::Citywall);
    ASSERT_EQ(reader.records().size(), written.size());
    for (std::size_t i = 0; i < written.size(); ++i) {
        SCOPED_TRACE(written[i].first);
        const ReplayRecord& record = reader.records()[i];
        const TrackerSample& in = written[i].second;
        EXPECT_EQ(record.target, written[i].first);
        EXPECT_TRUE(sameBits(record.sample.deviceTime_s, times_s[i]));
        EXPECT_EQ(record.sample.frame, i);
        EXPECT_EQ(record.sample.hasPose, in.hasPose);
        if (in.hasPose) {
            for (int c = 0; c < 3; ++c) EXPECT_TRUE(sameBits(record.sample.pose.position_m[c], in.pose.position_m[c])) << c;
            for (int c = 0; c < 4; ++c) EXPECT_TRUE(sameBits(record.sample.pose.orientation[c], in.pose.orientation[c])) << c;
        }
        EXPECT_EQ(record.sample.buttons, in.buttons);
        ASSERT_EQ(record.sample.axisCount, in.axisCount);
        for (int a = 0; a < in.axisCount; ++a)
            EXPECT_EQ(std::bit_cast<std::uint32_t>(record.sample.axes[a]), std::bit_cast<std::uint32_t>(in.axes[a])) << a;
    }
    // The text itself: shortest numbers, empty pose fields for a sample without one.
    const std::string text = readText(path);
    EXPECT_EQ(text.substr(0, kReplayCsvHeader.size() + 1), std::string(kReplayCsvHeader) + "\n");
    EXPECT_NE(text.find("\n1e-09,body 3,1e-300,-1e+300,5e-324,1,0,0,0,4294967295,\n"), std::string::npos) << text;
    EXPECT_NE(text.find(",spacemouse,,,,,,,,5,0.1 -1 1 1e-07 -0.33333334 0\n"), std::string::npos) << text;
    EXPECT_NE(text.find("\n-4.5,empty,,,,,,,,0,\n"), std::string::npos) << text;
}

TEST(ReplayWriter, AnAbortedRecordingLeavesNothingBehind) {
    const std::filesystem::path directory = cw::test::scratchDirectory("ReplayWriter.Abort");
    const std::filesystem::path path = directory / "session.csv";
    {
        ReplayWriter writer = ReplayWriter::create(path);
        ASSERT_TRUE(writer.write("head", posed({1, 2, 3}, glm::dquat(1, 0, 0, 0)), 1.0));
        EXPECT_EQ(entries(directory).size(), 1u) << "the temporary file, beside the destination";
        EXPECT_FALSE(std::filesystem::exists(path));
    }  // destroyed without commit()
    EXPECT_TRUE(entries(directory).empty());

    // An existing destination survives an aborted run untouched.
    writeText(path, "the previous session\n");
    ReplayWriter writer = ReplayWriter::create(path);
    ASSERT_TRUE(writer.write("head", posed({1, 2, 3}, glm::dquat(1, 0, 0, 0)), 1.0));
    writer.abort();
    writer.abort();
    EXPECT_EQ(readText(path), "the previous session\n");
    EXPECT_EQ(entries(directory), std::vector<std::string>{"session.csv"});
    EXPECT_EQ(thrownMessage([&] { writer.commit(); }),
              "cannot write " + path.string() + ": the recording was already committed or aborted");
}

TEST(ReplayWriter, ACommitReplacesTheDestinationWhole) {
    const std::filesystem::path directory = cw::test::scratchDirectory("ReplayWriter.Commit");
    const std::filesystem::path path = directory / "session.csv";
    writeText(path, "the previous session\n");
    ReplayWriter writer = ReplayWriter::create(path);
    ASSERT_TRUE(writer.write("head", posed({1, 2, 3}, glm::dquat(1, 0, 0, 0)), 2.0));
    writer.commit();
    EXPECT_EQ(readText(path), std::string(kReplayCsvHeader) + "\n2,head,1,2,3,1,0,0,0,0,\n");
    EXPECT_EQ(entries(directory), std::vector<std::string>{"session.csv"});
}

TEST(ReplayWriter, FlushesWhileRecording) {
    const std::filesystem::path directory = cw::test::scratchDirectory("ReplayWriter.Flush");
    ManualClock clock;
    ReplayWriter writer = ReplayWriter::create(directory / "session.csv", clock);
    ASSERT_TRUE(writer.write("head", posed({1, 2, 3}, glm::dquat(1, 0, 0, 0)), 1.0));
    const std::vector<std::string> before = entries(directory);
    ASSERT_EQ(before.size(), 1u);
    EXPECT_EQ(readText(directory / before[0]), "") << "a fresh row stays buffered";
    clock.advance(1.1);
    ASSERT_TRUE(writer.write("head", posed({1, 2, 3}, glm::dquat(1, 0, 0, 0)), 2.0));
    const std::vector<std::string> names = entries(directory);
    ASSERT_EQ(names.size(), 1u);
    EXPECT_EQ(readText(directory / names[0]),
              std::string(kReplayCsvHeader) + "\n1,head,1,2,3,1,0,0,0,0,\n2,head,1,2,3,1,0,0,0,0,\n");
}

TEST(ReplayWriter, BadRowsFailTheRecordingAndLeaveNothing) {
    const std::filesystem::path directory = cw::test::scratchDirectory("ReplayWriter.BadRows");
    const std::filesystem::path path = directory / "session.csv";
    for (const auto& [target, time_s, message] :
         {std::tuple{std::string("a,b"), 1.0, "target 'a,b' is empty or holds a comma or line break"},
          std::tuple{std::string(""), 1.0, "target '' is empty or holds a comma or line break"},
          std::tuple{std::string("head"), std::nan(""), "row 0 has a non-finite time"}}) {
        ReplayWriter writer = ReplayWriter::create(path);
        EXPECT_FALSE(writer.write(target, TrackerSample{}, time_s));
        EXPECT_FALSE(writer.write("head", TrackerSample{}, 1.0)) << "a failed writer stays failed";
        EXPECT_EQ(thrownMessage([&] { writer.commit(); }), "cannot write " + path.string() + ": " + message);
        EXPECT_TRUE(entries(directory).empty());
    }
    EXPECT_EQ(thrownMessage([] { ReplayWriter::create("/no/such/dir/session.csv"); }),
              "cannot write /no/such/dir/session.csv: open: No such file or directory");
}

TEST(ReplayReader, MalformedFilesAreRefusedNamingFileLineAndColumn) {
    const std::filesystem::path directory = cw::test::scratchDirectory("ReplayReader.Malformed");
    const std::string header = std::string(kReplayCsvHeader) + "\n";
    const std::string good = "1,head,0,0,0,1,0,0,0,0,\n";
    const std::pair<std::string, std::string> cases[] = {
        {"", ": empty file (expected the header '" + std::string(kReplayCsvHeader) + "')"},
        {"time,target\n1,head\n", ":1: unknown header 'time,target' (expected '" + std::string(kReplayCsvHeader) +
                                      "' or '" + std::string(kMocapCsvHeader) + "')"},
        {header + good + "1,head,0,0,0,1,0,0,0,0\n", ":3: 10 columns, expected 11"},
        {header + "1,head,0,abc,0,1,0,0,0,0,\n", ":2: column 'y_m': 'abc' is not a finite number"},
        {header + "nan,head,0,0,0,1,0,0,0,0,\n", ":2: column 'time_s': 'nan' is not a finite number"},
        {header + "1,,0,0,0,1,0,0,0,0,\n", ":2: column 'target': empty target name"},
        {header + "1,head,0,0,,1,0,0,0,0,\n", ":2: column 'z_m': empty, but the row has other pose fields (give all seven or none)"},
        {header + "1,head,0,0,0,0.5,0,0,0,0,\n", ":2: column 'qw': quaternion (w x y z) 0.5 0 0 0 has norm 0.5, not 1"},
        {header + "1,head,0,0,0,0,0,0,0,0,\n", ":2: column 'qw': quaternion (w x y z) 0 0 0 0 has norm 0, not 1"},
        {header + "1,head,,,,,,,,-1,\n", ":2: column 'buttons': '-1' is not an unsigned 32-bit bitmask"},
        {header + "1,head,,,,,,,,4294967296,\n", ":2: column 'buttons': '4294967296' is not an unsigned 32-bit bitmask"},
        {header + "1,head,,,,,,,,0,0.5 1.5\n", ":2: column 'axes': axis value 1.5 is outside [-1, 1]"},
        {header + "1,head,,,,,,,,0,0 x\n", ":2: column 'axes': 'x' is not a finite number"},
        {header + "1,head,,,,,,,,0,0 0 0 0 0 0 0 0 0\n", ":2: column 'axes': more than 8 axes"},
        {std::string(kMocapCsvHeader) + "\n1.5,0,0,0,0,0,0,1\n", ":2: column 'timestamp [ns]': '1.5' is not an integer number of nanoseconds"},
        {std::string(kMocapCsvHeader) + "\n1,0,0,0,0,0,0\n", ":2: 7 columns, expected 8"},
        {std::string(kMocapCsvHeader) + "\n1,0,0,0,0,0,0,2\n", ":2: column 'qw': quaternion (w x y z) 2 0 0 0 has norm 2, not 1"},
    };
    int index = 0;
    for (const auto& [text, message] : cases) {
        const std::filesystem::path path = directory / ("case" + std::to_string(index++) + ".csv");
        writeText(path, text);
        EXPECT_EQ(thrownMessage([&] { ReplayReader::read(path); }), path.string() + message);
    }
    EXPECT_EQ(thrownMessage([&] { ReplayReader::read(directory / "missing.csv"); }),
              (directory / "missing.csv").string() + ": cannot read: No such file or directory");
}

TEST(ReplayReader, NearlyUnitQuaternionsAreNormalised) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayReader.Normalise") / "session.csv";
    writeText(path, std::string(kReplayCsvHeader) + "\n1,head,0,0,0,0.9995,0,0,0,0,\n2,head,0,0,0,0,0.6,0.8001,0,0,\n");
    const ReplayReader reader = ReplayReader::read(path);
    ASSERT_EQ(reader.records().size(), 2u);
    EXPECT_DOUBLE_EQ(reader.records()[0].sample.pose.orientation.w, 1.0);
    const glm::dquat q = reader.records()[1].sample.pose.orientation;
    EXPECT_NEAR(glm::length(q), 1.0, 1e-15);
    EXPECT_NEAR(q.x, 0.6 / std::hypot(0.6, 0.8001), 1e-15);
}

TEST(ReplayReader, AcceptsCrLfBlankLinesAndAByteOrderMark) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayReader.Lenient") / "session.csv";
    writeText(path, "\xEF\xBB\xBF" + std::string(kReplayCsvHeader) + "\r\n1,head,0,0,0,1,0,0,0,,\r\n\r\n2,wand,,,,,,,,2,0.5\r\n");
    const ReplayReader reader = ReplayReader::read(path);
    ASSERT_EQ(reader.records().size(), 2u);
    EXPECT_EQ(reader.records()[0].sample.buttons, 0u);
    EXPECT_EQ(reader.records()[1].target, "wand");
    EXPECT_EQ(reader.records()[1].sample.frame, 1u);
    EXPECT_EQ(reader.records()[1].sample.axisCount, 1);
    EXPECT_EQ(reader.records()[1].sample.axes[0], 0.5f);
}

TEST(ReplayReader, ReadsTheRealMotionCaptureFile) {
    CW_REQUIRE_TEST_DATA(path, "tracking/yac_mocap_d435i/body0_camera_rig_poses.csv");
    const ReplayReader reader = ReplayReader::read(path);
    EXPECT_EQ(reader.format(), ReplayFormat::Mocap);
    const std::vector<ReplayRecord>& records = reader.records();
    ASSERT_EQ(records.size(), 6128u);
    EXPECT_NEAR(records.back().sample.deviceTime_s - records.front().sample.deviceTime_s, 307.0, 0.1);

    // First row: 1606153863362296104,-0.873523,1.00945,0.88692,0.311367,-0.125602,-0.938746,0.0776556
    const TrackerSample& first = records.front().sample;
    EXPECT_EQ(records.front().target, "body0_camera_rig_poses");
    EXPECT_NEAR(first.deviceTime_s, 1606153863.362296104, 1e-6);
    EXPECT_TRUE(first.hasPose);
    EXPECT_DOUBLE_EQ(first.pose.position_m.x, -0.873523);
    EXPECT_DOUBLE_EQ(first.pose.position_m.y, 1.00945);
    EXPECT_DOUBLE_EQ(first.pose.position_m.z, 0.88692);
    EXPECT_NEAR(first.pose.orientation.w, 0.0776556, 1e-6);  // scalar-last in the file
    EXPECT_NEAR(first.pose.orientation.x, 0.311367, 1e-6);
    EXPECT_NEAR(first.pose.orientation.y, -0.125602, 1e-6);
    EXPECT_NEAR(first.pose.orientation.z, -0.938746, 1e-6);

    std::size_t stepsNear20Hz = 0;
    for (std::size_t i = 0; i < records.size(); ++i) {
        EXPECT_EQ(records[i].sample.frame, i);
        EXPECT_NEAR(glm::length(records[i].sample.pose.orientation), 1.0, 1e-12);
        if (i > 0) {
            const double step_s = records[i].sample.deviceTime_s - records[i - 1].sample.deviceTime_s;
            EXPECT_GT(step_s, 0.0) << "row " << i;
            stepsNear20Hz += std::abs(step_s - 0.05) < 0.005;
        }
    }
    EXPECT_GT(stepsNear20Hz, records.size() / 2) << "the file is about 20 Hz";

    const ReplayReader named = ReplayReader::read(path, "rig");
    EXPECT_EQ(named.records().front().target, "rig");
}

// ---- the device ------------------------------------------------------------------------------

TEST(ReplayDevice, PlaysEveryRowInOrderAsFastAsPossible) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayDevice.Max") / "session.csv";
    std::string text = std::string(kReplayCsvHeader) + "\n";
    for (int i = 0; i < 1000; ++i) {
        text += std::to_string(100.0 + i * 0.5) + (i % 2 ? ",wand,,,,,,,,3,0.25 -0.5\n" : ",head,0.5,1.5,2.5,1,0,0,0,0,\n");
    }
    writeText(path, text);
    auto device = makeDevice("replay:" + path.string() + "?speed=max");
    ASSERT_TRUE(device);
    device->open();
    ManualClock clock;  // stands still: every row must come out without time passing
    CollectingSink sink;
    sink.timeSource = &clock;
    EXPECT_EQ(pollToEnd(*device, sink), PollStatus::Finished) << "500 s of rows, not paced";
    ASSERT_EQ(sink.published.size(), 1000u);
    EXPECT_EQ(sink.packets, 1000u);
    EXPECT_EQ(sink.faults(), 0);
    for (std::size_t i = 0; i < sink.published.size(); ++i) {
        const auto& [target, sample] = sink.published[i];
        EXPECT_EQ(target, i % 2 ? "wand" : "head");
        EXPECT_EQ(sample.frame, i);
        EXPECT_DOUBLE_EQ(sample.deviceTime_s, 100.0 + static_cast<double>(i) * 0.5);
        EXPECT_EQ(sample.hasPose, i % 2 == 0);
        if (i > 0) {
            EXPECT_GE(sample.time_s, sink.published[i - 1].sample.time_s);
        }
    }
    EXPECT_EQ(sink.published[1].sample.buttons, 3u);
    EXPECT_EQ(sink.published[1].sample.axes[1], -0.5f);
    EXPECT_EQ(sink.published[0].sample.pose.position_m, glm::dvec3(0.5, 1.5, 2.5));
}

TEST(ReplayDevice, PlaysTheRealMotionCaptureFile) {
    CW_REQUIRE_TEST_DATA(path, "tracking/yac_mocap_d435i/body0_camera_rig_poses.csv");
    auto device = makeDevice("replay:" + path.string() + "?speed=max&target=body0");
    ASSERT_TRUE(device);
    device->open();
    CollectingSink sink;
    EXPECT_EQ(pollToEnd(*device, sink), PollStatus::Finished);
    ASSERT_EQ(sink.published.size(), 6128u);
    EXPECT_EQ(sink.published.back().target, "body0");
    EXPECT_EQ(sink.published.back().sample.frame, 6127u);
}

/// Plays `device` on `clock` in steps of `step_s`: polls (without waiting) until a poll brings
/// nothing new, then moves time on. Returns the last status.
PollStatus playOnClock(TrackerDevice& device, CollectingSink& sink, ManualClock& clock, double step_s) {
    for (int polls = 0; polls < 1'000'000; ++polls) {
        const std::size_t before = sink.published.size();
        const PollStatus status = device.poll(0ms, sink);
        if (status != PollStatus::Ok) return status;
        if (sink.published.size() == before) clock.advance(step_s);
    }
    return PollStatus::Ok;
}

TEST(ReplayDevice, KeepsTheFilesPaceAtTheGivenSpeed) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayDevice.Pace") / "session.csv";
    writeText(path, headRows(21, 50.0, 0.01));  // 0.2 s of rows
    constexpr double kStep_s = 0.001;
    for (const auto& [speed, factor] : {std::pair{"1", 1.0}, std::pair{"2.5", 2.5}}) {
        auto device = makeDevice("replay:" + path.string() + "?speed=" + speed);
        ASSERT_TRUE(device);
        device->open();
        ManualClock clock;
        CollectingSink sink;
        sink.timeSource = &clock;
        const double start_s = clock.now_s();
        EXPECT_EQ(playOnClock(*device, sink, clock, kStep_s), PollStatus::Finished);
        ASSERT_EQ(sink.published.size(), 21u);
        for (std::size_t i = 0; i < sink.published.size(); ++i) {
            // Each row at the first clock step at or after its time: never early, at most a step late.
            const double due_s = start_s + (sink.published[i].sample.deviceTime_s - 50.0) / factor;
            EXPECT_GE(sink.published[i].sample.time_s, due_s - 1e-9) << "speed " << speed << ", row " << i;
            EXPECT_LE(sink.published[i].sample.time_s, due_s + kStep_s + 1e-9) << "speed " << speed << ", row " << i;
        }
    }
}

TEST(ReplayDevice, PollReturnsWithinItsTimeoutWhenTheNextRowIsFarAhead) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayDevice.FarAhead") / "session.csv";
    writeText(path, headRows(2, 0.0, 3600.0));
    auto device = makeDevice("replay:" + path.string());
    ASSERT_TRUE(device);
    device->open();
    ManualClock clock;
    CollectingSink sink;
    sink.timeSource = &clock;
    // The second row is an hour ahead and time stands still: each poll gives up after its (real)
    // timeout, so a stop request is never kept waiting. A poll that waited for the row would hang.
    EXPECT_EQ(device->poll(5ms, sink), PollStatus::Ok);
    EXPECT_EQ(device->poll(5ms, sink), PollStatus::Ok);
    EXPECT_EQ(sink.published.size(), 1u);
    clock.advance(3599.0);
    EXPECT_EQ(device->poll(5ms, sink), PollStatus::Ok);
    EXPECT_EQ(sink.published.size(), 1u) << "still a second early";
    clock.advance(1.0);
    EXPECT_EQ(device->poll(5ms, sink), PollStatus::Finished) << "the last row, then the end of the file";
    ASSERT_EQ(sink.published.size(), 2u);
    EXPECT_EQ(sink.published[1].sample.time_s, clock.now_s());
}

TEST(ReplayDevice, LoopsWithFramesCountingOn) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayDevice.Loop") / "session.csv";
    writeText(path, headRows(3, 0.0, 0.001));
    auto device = makeDevice("replay:" + path.string() + "?speed=max&loop=1");
    ASSERT_TRUE(device);
    device->open();
    CollectingSink sink;
    for (int i = 0; i < 20 && sink.published.size() < 10; ++i) ASSERT_EQ(device->poll(5ms, sink), PollStatus::Ok);
    ASSERT_GE(sink.published.size(), 10u);
    for (std::size_t i = 0; i < 10; ++i) {
        EXPECT_EQ(sink.published[i].sample.frame, i);
        EXPECT_DOUBLE_EQ(sink.published[i].sample.deviceTime_s, 0.001 * static_cast<double>(i % 3));
    }
}

TEST(ReplayDevice, TargetKeepsOnlyThatTargetsRowsOfOurFormat) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayDevice.Target") / "session.csv";
    writeText(path, std::string(kReplayCsvHeader) + "\n0,head,,,,,,,,0,\n0.1,wand,,,,,,,,1,\n0.2,head,,,,,,,,0,\n0.3,wand,,,,,,,,2,\n");
    auto device = makeDevice("replay:" + path.string() + "?speed=max&target=wand");
    ASSERT_TRUE(device);
    device->open();
    CollectingSink sink;
    EXPECT_EQ(pollToEnd(*device, sink), PollStatus::Finished);
    ASSERT_EQ(sink.published.size(), 2u);
    EXPECT_EQ(sink.published[0].sample.frame, 1u);  // the row index in the file
    EXPECT_EQ(sink.published[1].sample.buttons, 2u);

    EXPECT_EQ(thrownMessage([&] { makeDevice("replay:" + path.string() + "?target=body"); }),
              path.string() + " has no rows of target 'body' (it has head, wand)");
}

TEST(ReplayDevice, TrackerMapsTheReplayedPosesIntoTheWallFrame) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayDevice.Tracker") / "session.csv";
    writeText(path, headRows(5, 0.0, 0.01));
    TrackerOptions options;
    options.T_wall_device.translation_m = {10.0, 0.0, 0.0};
    auto tracker = Tracker::open("replay:" + path.string() + "?speed=max", std::move(options));
    ASSERT_TRUE(tracker);
    // Awaited by condition; the deadline only bounds a failing test.
    tracker->waitUntil([&] { return tracker->stats().finished; }, std::chrono::seconds(60));
    EXPECT_TRUE(tracker->stats().finished);
    EXPECT_EQ(tracker->stats().samples, 5u);
    const std::optional<TrackerSample> head = tracker->latest("head");
    ASSERT_TRUE(head);
    EXPECT_EQ(head->frame, 4u);
    EXPECT_NEAR(head->pose.position_m.x, 10.04, 1e-12);
}

// An offline run (a headless view) drives the tracker's clock frame by frame and waits for the
// playback to catch up each time: every frame then sees exactly the rows due by it, however the
// device thread is scheduled.
TEST(ReplayDevice, ATrackerOnADrivenClockIsAwaitedToTheRowsDueByNow) {
    const std::filesystem::path path = cw::test::scratchDirectory("ReplayDevice.Awaited") / "session.csv";
    writeText(path, headRows(9, 0.0, 0.25));  // rows at 0, 0.25, ..., 2 s
    ManualClock clock;
    TrackerOptions options;
    options.clock = &clock;
    auto tracker = Tracker::open("replay:" + path.string(), std::move(options));
    const double start_s = clock.now_s();
    for (int frame = 0; frame <= 4; ++frame) {
        clock.set(start_s + 0.5 * frame);
        ASSERT_TRUE(tracker->awaitPlayback(clock.now_s(), std::chrono::seconds(60))) << "frame " << frame;
        const std::optional<TrackerSample> head = tracker->latest("head");
        ASSERT_TRUE(head) << "frame " << frame;
        EXPECT_EQ(head->frame, static_cast<std::uint64_t>(2 * frame)) << "the newest row due by frame " << frame;
        EXPECT_EQ(tracker->stats().samples, static_cast<std::uint64_t>(2 * frame + 1));
    }
    EXPECT_GE(tracker->stats().playedUpTo_s, start_s + 1.5);
    // Past the end: finished, so waiting for any later time returns at once.
    clock.set(start_s + 10.0);
    ASSERT_TRUE(tracker->awaitPlayback(clock.now_s() + 100.0, std::chrono::seconds(60)));
    EXPECT_TRUE(tracker->stats().finished);
    // A time the playback cannot reach while the clock stands still: false after the timeout.
    auto looping = Tracker::open("replay:" + path.string() + "?loop=1", [&] {
        TrackerOptions again;
        again.clock = &clock;
        return again;
    }());
    EXPECT_FALSE(looping->awaitPlayback(clock.now_s() + 1.0, std::chrono::milliseconds(50)));
}

TEST(ReplayDevice, BadSpecsAreRefusedWithOneLine) {
    const std::filesystem::path directory = cw::test::scratchDirectory("ReplayDevice.BadSpecs");
    const std::filesystem::path good = directory / "good.csv";
    writeText(good, headRows(2, 0.0, 1.0));
    const std::filesystem::path headerOnly = directory / "header.csv";
    writeText(headerOnly, std::string(kReplayCsvHeader) + "\n");
    const std::filesystem::path broken = directory / "broken.csv";
    writeText(broken, std::string(kReplayCsvHeader) + "\n1,head\n");
    const std::pair<std::string, std::string> cases[] = {
        {"replay:", "replay needs a file: replay:FILE.csv"},
        {"replay:" + good.string() + "?rate=2", "unknown option 'rate' (known: speed, loop, target)"},
        {"replay:" + good.string() + "?speed=-1", "speed '-1' is not a positive number or 'max'"},
        {"replay:" + good.string() + "?speed=1x", "speed '1x' is not a positive number or 'max'"},
        {"replay:" + good.string() + "?loop=yes", "loop 'yes' is not 1, 0, true or false"},
        {"replay:" + good.string() + "?target=", "target is empty"},
        {"replay:" + headerOnly.string(), headerOnly.string() + " has no rows"},
        {"replay:" + broken.string(), broken.string() + ":2: 2 columns, expected 11"},
    };
    for (const auto& [spec, message] : cases) EXPECT_EQ(thrownMessage([&] { makeDevice(spec); }), message) << spec;
}

}  // namespace
