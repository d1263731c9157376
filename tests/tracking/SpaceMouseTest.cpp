// The SpaceMouse driver at the byte level: the report decoder on hand-made reports, and the whole
// device (decode, publish, pacing, recording) on recorded report streams, the real driver code
// with a file instead of hidapi underneath.

#include <cw/tracking/SpaceMouse.h>
#include <cw/tracking/Tracker.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <set>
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

const std::filesystem::path kSession = std::filesystem::path(CW_SOURCE_DIR) / "tests/tracking/data/spacemouse_session.cwhid";

/// What a device handed over, in order.
using CollectingSink = cw::test::RecordingSink;

std::vector<std::uint8_t> axisReport(std::uint8_t id, std::initializer_list<std::int16_t> values) {
    std::vector<std::uint8_t> report{id};
    for (const std::int16_t value : values) {
        const auto bits = static_cast<std::uint16_t>(value);
        report.push_back(static_cast<std::uint8_t>(bits & 0xff));
        report.push_back(static_cast<std::uint8_t>(bits >> 8));
    }
    return report;
}

float scaled(double raw) { return static_cast<float>(raw / kSpaceMouseFullScale); }

std::unique_ptr<TrackerDevice> makeDevice(const std::string& specText) {
    return makeSpaceMouseDevice(parseTrackerSpec(specText));
}

/// Polls until the device finishes (or `limit` passes); the statuses seen before the end are Ok.
PollStatus pollToEnd(TrackerDevice& device, SampleSink& sink, std::chrono::milliseconds timeout = 50ms,
                     std::chrono::seconds limit = 10s) {
    const auto giveUp = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < giveUp) {
        const PollStatus status = device.poll(timeout, sink);
        if (status != PollStatus::Ok) return status;
    }
    return PollStatus::Ok;
}

std::vector<std::uint8_t> fileBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

/// A recording with the given (t_us, report) records, built byte by byte as the format says.
std::vector<std::uint8_t> recording(const std::vector<std::pair<std::uint64_t, std::vector<std::uint8_t>>>& records) {
    std::vector<std::uint8_t> bytes{'C', 'W', 'H', 'I', 'D', '1', '\n'};
    for (const auto& [time_us, report] : records) {
        for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<std::uint8_t>(report.size() >> (8 * i)));
        for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<std::uint8_t>(time_us >> (8 * i)));
        bytes.insert(bytes.end(), report.begin(), report.end());
    }
    return bytes;
}

// ---- the decoder ----------------------------------------------------------------------------

TEST(SpaceMouseDecoder, TranslationReportMapsRawAxesIntoThePuckFrame) {
    SpaceMouseDecoder decoder;
    // raw x right 175, y toward the user 70, z down -35
    EXPECT_EQ(decoder.decode(axisReport(1, {175, 70, -35})), SpaceMouseReport::Translation);
    const SpaceMouseState& state = decoder.state();
    EXPECT_FLOAT_EQ(state.axes[0], 0.5f);           // tx = x
    EXPECT_FLOAT_EQ(state.axes[1], scaled(35));     // ty = -z: lifted
    EXPECT_FLOAT_EQ(state.axes[2], scaled(70));     // tz = y: toward the user
    for (int i = 3; i < 6; ++i) EXPECT_EQ(state.axes[i], 0.0f);
    EXPECT_EQ(decoder.count(SpaceMouseReport::Translation), 1u);
}

TEST(SpaceMouseDecoder, RotationReportMapsRawAxesIntoThePuckFrame) {
    SpaceMouseDecoder decoder;
    decoder.decode(axisReport(1, {10, 20, 30}));
    EXPECT_EQ(decoder.decode(axisReport(2, {-70, 105, -175})), SpaceMouseReport::Rotation);
    const SpaceMouseState& state = decoder.state();
    EXPECT_FLOAT_EQ(state.axes[3], scaled(-70));  // rx = rx
    EXPECT_FLOAT_EQ(state.axes[4], 0.5f);         // ry = -rz: twisted counter-clockwise from above
    EXPECT_FLOAT_EQ(state.axes[5], scaled(105));  // rz = ry
    EXPECT_FLOAT_EQ(state.axes[0], scaled(10));   // the translation stays
    EXPECT_FLOAT_EQ(state.axes[1], scaled(-30));
    EXPECT_FLOAT_EQ(state.axes[2], scaled(20));
}

TEST(SpaceMouseDecoder, ThirteenByteReportCarriesTranslationAndRotation) {
    SpaceMouseDecoder decoder;
    EXPECT_EQ(decoder.decode(axisReport(1, {-35, 35, 0, 0, 105, 0})), SpaceMouseReport::Motion);
    const SpaceMouseState& state = decoder.state();
    EXPECT_FLOAT_EQ(state.axes[0], -0.1f);
    EXPECT_EQ(state.axes[1], 0.0f);
    EXPECT_FALSE(std::signbit(state.axes[1])) << "rest reads +0, not -0";
    EXPECT_FLOAT_EQ(state.axes[2], 0.1f);
    EXPECT_EQ(state.axes[3], 0.0f);
    EXPECT_EQ(state.axes[4], 0.0f);
    EXPECT_FLOAT_EQ(state.axes[5], 0.3f);
    EXPECT_EQ(decoder.count(SpaceMouseReport::Motion), 1u);
}

TEST(SpaceMouseDecoder, ValuesPastFullScaleClampToOne) {
    SpaceMouseDecoder decoder;
    decoder.decode(axisReport(1, {32767, -32768, 351, -500, 2000, -351}));
    const SpaceMouseState& state = decoder.state();
    EXPECT_EQ(state.axes[0], 1.0f);
    EXPECT_EQ(state.axes[1], -1.0f);  // -z with z = 351
    EXPECT_EQ(state.axes[2], -1.0f);  // y = -32768
    EXPECT_EQ(state.axes[3], -1.0f);
    EXPECT_EQ(state.axes[4], 1.0f);   // -rz with rz = -351
    EXPECT_EQ(state.axes[5], 1.0f);
    decoder.decode(axisReport(2, {350, -350, 349}));
    EXPECT_EQ(decoder.state().axes[3], 1.0f);
    EXPECT_EQ(decoder.state().axes[5], -1.0f);
    EXPECT_FLOAT_EQ(decoder.state().axes[4], -scaled(349));
}

TEST(SpaceMouseDecoder, ButtonReportIsALittleEndianBitmask) {
    SpaceMouseDecoder decoder;
    EXPECT_EQ(decoder.decode(std::vector<std::uint8_t>{3, 0x03, 0x00}), SpaceMouseReport::Buttons);
    EXPECT_EQ(decoder.state().buttons, 0x3u);
    decoder.decode(std::vector<std::uint8_t>{3, 0x01, 0x80});  // SpaceNavigator-size report
    EXPECT_EQ(decoder.state().buttons, 0x8001u);
    decoder.decode(std::vector<std::uint8_t>{3, 0x10, 0x20, 0x40, 0x80});  // SpaceMouse Pro size
    EXPECT_EQ(decoder.state().buttons, 0x80402010u);
    decoder.decode(std::vector<std::uint8_t>{3, 0x01, 0x00, 0x00, 0x00, 0xff, 0xff});  // bits past 31 dropped
    EXPECT_EQ(decoder.state().buttons, 0x1u);
    decoder.decode(std::vector<std::uint8_t>{3, 0x00});
    EXPECT_EQ(decoder.state().buttons, 0u);
    EXPECT_EQ(decoder.count(SpaceMouseReport::Buttons), 5u);
}

TEST(SpaceMouseDecoder, UnknownReportIdsAreIgnoredAndCounted) {
    SpaceMouseDecoder decoder;
    decoder.decode(axisReport(1, {100, 0, 0}));
    const SpaceMouseState before = decoder.state();
    EXPECT_EQ(decoder.decode(std::vector<std::uint8_t>{0x17, 0x64}), SpaceMouseReport::Unknown);
    EXPECT_EQ(decoder.decode(axisReport(4, {1, 2, 3})), SpaceMouseReport::Unknown);
    EXPECT_EQ(decoder.decode(std::vector<std::uint8_t>{0x00}), SpaceMouseReport::Unknown);
    EXPECT_EQ(decoder.count(SpaceMouseReport::Unknown), 3u);
    EXPECT_EQ(decoder.state().axes, before.axes);
}

TEST(SpaceMouseDecoder, WrongLengthsAreTruncatedOrMalformedAndLeaveTheStateAlone) {
    SpaceMouseDecoder decoder;
    decoder.decode(axisReport(1, {70, 70, 70, 70, 70, 70}));
    decoder.decode(std::vector<std::uint8_t>{3, 0x05});
    const SpaceMouseState before = decoder.state();

    std::vector<std::uint8_t> shortTranslation = axisReport(1, {350, 350, 350});
    shortTranslation.pop_back();
    EXPECT_EQ(decoder.decode(shortTranslation), SpaceMouseReport::Truncated);
    std::vector<std::uint8_t> cutCombined = axisReport(1, {350, 350, 350, 350, 350, 350});
    cutCombined.resize(10);
    EXPECT_EQ(decoder.decode(cutCombined), SpaceMouseReport::Truncated);
    EXPECT_EQ(decoder.decode(std::vector<std::uint8_t>{2, 0x10, 0x00, 0x05}), SpaceMouseReport::Truncated);
    EXPECT_EQ(decoder.decode(std::vector<std::uint8_t>{3}), SpaceMouseReport::Truncated);
    EXPECT_EQ(decoder.decode(std::vector<std::uint8_t>{}), SpaceMouseReport::Truncated);

    std::vector<std::uint8_t> garbage(20, 0xa5);
    garbage[0] = 1;
    EXPECT_EQ(decoder.decode(garbage), SpaceMouseReport::Malformed);
    std::vector<std::uint8_t> longRotation = axisReport(2, {350, 350, 350, 350});
    EXPECT_EQ(decoder.decode(longRotation), SpaceMouseReport::Malformed);

    EXPECT_EQ(decoder.count(SpaceMouseReport::Truncated), 5u);
    EXPECT_EQ(decoder.count(SpaceMouseReport::Malformed), 2u);
    EXPECT_EQ(decoder.state().axes, before.axes);
    EXPECT_EQ(decoder.state().buttons, before.buttons);
}

TEST(SpaceMouseDecoder, ResetStateReturnsToRestButKeepsCounts) {
    SpaceMouseDecoder decoder;
    decoder.decode(axisReport(1, {1, 2, 3, 4, 5, 6}));
    decoder.decode(std::vector<std::uint8_t>{3, 0xff});
    decoder.resetState();
    for (const float axis : decoder.state().axes) EXPECT_EQ(axis, 0.0f);
    EXPECT_EQ(decoder.state().buttons, 0u);
    EXPECT_EQ(decoder.count(SpaceMouseReport::Motion), 1u);
}

TEST(SpaceMouse, KnownModelsHoldSpacenavdsIdsOnce) {
    std::set<std::pair<std::uint16_t, std::uint16_t>> ids;
    for (const SpaceMouseModel& model : knownSpaceMouseModels()) {
        EXPECT_TRUE(model.vendorId == 0x046d || model.vendorId == 0x256f) << model.name;
        EXPECT_TRUE(ids.emplace(model.vendorId, model.productId).second) << "twice: " << model.name;
    }
    for (const std::uint16_t product : {0xc603, 0xc605, 0xc606, 0xc621, 0xc623, 0xc625, 0xc626, 0xc627, 0xc628, 0xc629, 0xc62b})
        EXPECT_TRUE(ids.count({0x046d, product})) << std::hex << product;
    for (const std::uint16_t product : {0xc62e, 0xc62f, 0xc631, 0xc632, 0xc633, 0xc635, 0xc636, 0xc652})
        EXPECT_TRUE(ids.count({0x256f, product})) << std::hex << product;
}

// ---- the device on the recorded session --------------------------------------------------

struct Expected {
    std::uint64_t time_us;
    std::array<float, 6> axes;
    std::uint32_t buttons;
};

// What tests/tracking/data/make_spacemouse_session.py's records decode to, one per motion or
// button report (the garbage, unknown and truncated ones publish nothing).
const std::vector<Expected> kSessionSamples = {
    {0, {0, 0, 0, 0, 0, 0}, 0},
    {10'000, {0, 0, 0, 0, 0, 0}, 0},
    {20'000, {0.5f, 0, -1, 0, 0, 0}, 0},
    {30'000, {1, 0.5f, 0, 0, 0, 0}, 0},
    {40'000, {1, 0.5f, 0, 0, 0.5f, 0}, 0},
    {50'000, {0, -1, 0, 0, 0.5f, 0}, 0},
    {50'000, {0, -1, 0, 0.2f, 0, 0}, 0},
    {60'000, {-0.1f, 0, 0.1f, 0, 0, 0.3f}, 0},
    {70'000, {-0.1f, 0, 0.1f, 0, 0, 0.3f}, 0x1},
    {80'000, {-0.1f, 0, 0.1f, 0, 0, 0.3f}, 0x3},
    {120'000, {-0.1f, 0, 0.1f, 0, 0, 0.3f}, 0},
    {130'000, {0, 0, 0, 0, 0, 0}, 0},
};

TEST(SpaceMouseDevice, PlaysTheRecordedSessionInOrderThroughTheDecoder) {
    auto device = makeDevice("spacemouse:" + kSession.string() + "?speed=max");
    ASSERT_TRUE(device);
    device->open();
    CollectingSink sink;
    const double before_s = sink.clock().now_s();
    EXPECT_EQ(pollToEnd(*device, sink), PollStatus::Finished);

    ASSERT_EQ(sink.published.size(), kSessionSamples.size());
    for (std::size_t i = 0; i < kSessionSamples.size(); ++i) {
        SCOPED_TRACE("sample " + std::to_string(i));
        const auto& [target, sample] = sink.published[i];
        const Expected& expected = kSessionSamples[i];
        EXPECT_EQ(target, kSpaceMouseTarget);
        EXPECT_EQ(sample.frame, i);
        EXPECT_FALSE(sample.hasPose);
        EXPECT_EQ(sample.axisCount, 6);
        EXPECT_DOUBLE_EQ(sample.deviceTime_s, static_cast<double>(expected.time_us) * 1e-6);
        EXPECT_GE(sample.time_s, before_s);
        if (i > 0) {
            EXPECT_GE(sample.time_s, sink.published[i - 1].sample.time_s);
        }
        for (int axis = 0; axis < 6; ++axis) EXPECT_FLOAT_EQ(sample.axes[axis], expected.axes[axis]) << "axis " << axis;
        EXPECT_EQ(sample.buttons, expected.buttons);
    }
    EXPECT_EQ(sink.packets, 13u);  // 12 motion and button reports and the unknown one
    EXPECT_EQ(sink.malformed, 1u);
    EXPECT_EQ(sink.truncated, 1u);
    EXPECT_EQ(sink.reordered, 0u);
    ASSERT_EQ(sink.messages.size(), 2u);
    EXPECT_EQ(sink.messages[0], "spacemouse: HID report 1 has 20 bytes, expected 7 or 13");
    EXPECT_EQ(sink.messages[1], "spacemouse: HID report 2 has 4 bytes, expected 7");
    device->close();
}

TEST(SpaceMouseDevice, ReopeningPlaysTheRecordingAgainWithRunningFrames) {
    auto device = makeDevice("spacemouse:" + kSession.string() + "?speed=max");
    ASSERT_TRUE(device);
    CollectingSink sink;
    for (int pass = 0; pass < 2; ++pass) {
        device->open();
        EXPECT_EQ(pollToEnd(*device, sink), PollStatus::Finished);
        device->close();
    }
    ASSERT_EQ(sink.published.size(), 2 * kSessionSamples.size());
    EXPECT_EQ(sink.published.back().sample.frame, 2 * kSessionSamples.size() - 1);
}

TEST(SpaceMouseDevice, PlaybackKeepsTheRecordedPace) {
    constexpr double kStep_s = 0.001;
    for (const auto& [speed, factor] : {std::pair{"1", 1.0}, std::pair{"2", 2.0}}) {
        auto device = makeDevice("spacemouse:" + kSession.string() + "?speed=" + speed);
        ASSERT_TRUE(device);
        device->open();
        cw::ManualClock clock;
        CollectingSink sink;
        sink.timeSource = &clock;
        const double start_s = clock.now_s();
        // Polls without waiting until a poll brings nothing, then moves simulated time on.
        PollStatus status = PollStatus::Ok;
        for (int polls = 0; polls < 100'000 && status == PollStatus::Ok; ++polls) {
            const int before = sink.events();
            status = device->poll(0ms, sink);
            if (sink.events() == before) clock.advance(kStep_s);
        }
        EXPECT_EQ(status, PollStatus::Finished);
        ASSERT_EQ(sink.published.size(), kSessionSamples.size());
        const double firstReport_s = sink.published.front().sample.deviceTime_s;
        for (std::size_t i = 0; i < sink.published.size(); ++i) {
            // Each report at the first clock step at or after its recorded time: never early.
            const double due_s = start_s + (sink.published[i].sample.deviceTime_s - firstReport_s) / factor;
            EXPECT_GE(sink.published[i].sample.time_s, due_s - 1e-9) << "speed " << speed << ", sample " << i;
            EXPECT_LE(sink.published[i].sample.time_s, due_s + kStep_s + 1e-9) << "speed " << speed << ", sample " << i;
        }
    }
}

TEST(SpaceMouseDevice, PollReturnsWithinItsTimeoutWhenTheNextReportIsFarAhead) {
    const std::filesystem::path path = cw::test::scratchDirectory("SpaceMouseDevice.FarAhead") / "late.cwhid";
    writeBytes(path, recording({{0, axisReport(1, {1, 2, 3})}, {60'000'000, axisReport(1, {4, 5, 6})}}));
    auto device = makeDevice("spacemouse:" + path.string());
    ASSERT_TRUE(device);
    device->open();
    cw::ManualClock clock;  // stands still: a poll that waited for the next report would hang
    CollectingSink sink;
    sink.timeSource = &clock;
    EXPECT_EQ(device->poll(5ms, sink), PollStatus::Ok);  // the first report, at once
    EXPECT_EQ(sink.published.size(), 1u);
    EXPECT_EQ(device->poll(5ms, sink), PollStatus::Ok);  // nothing due: gives up after its timeout
    EXPECT_EQ(sink.published.size(), 1u);
    clock.advance(60.0);
    EXPECT_EQ(device->poll(5ms, sink), PollStatus::Finished) << "the last report, then the end of the recording";
    EXPECT_EQ(sink.published.size(), 2u) << "due once the clock reached it";
}

TEST(SpaceMouseDevice, RecordingAPlaybackReproducesItsBytes) {
    const std::filesystem::path copy = cw::test::scratchDirectory("SpaceMouseDevice.Record") / "copy.cwhid";
    auto device = makeDevice("spacemouse:" + kSession.string() + "?speed=max&record=" + copy.string());
    ASSERT_TRUE(device);
    device->open();
    CollectingSink sink;
    EXPECT_EQ(pollToEnd(*device, sink), PollStatus::Finished);
    device.reset();  // closes the recording
    EXPECT_EQ(fileBytes(copy), fileBytes(kSession));
}

TEST(SpaceMouseDevice, TrackerRunsTheRecordedSessionToTheEnd) {
    auto tracker = Tracker::open("spacemouse:" + kSession.string() + "?speed=max", {});
    ASSERT_TRUE(tracker);
    // Awaited by condition; the deadline only bounds a failing test.
    tracker->waitUntil([&] { return tracker->stats().finished; }, std::chrono::seconds(60));
    const TrackerStats stats = tracker->stats();
    EXPECT_TRUE(stats.finished);
    EXPECT_EQ(stats.samples, kSessionSamples.size());
    EXPECT_EQ(stats.packets, 13u);
    EXPECT_EQ(stats.malformed, 1u);
    EXPECT_EQ(stats.truncated, 1u);
    const std::optional<TrackerSample> last = tracker->latest(kSpaceMouseTarget);
    ASSERT_TRUE(last);
    EXPECT_EQ(last->frame, kSessionSamples.size() - 1);
    EXPECT_FALSE(last->hasPose);
}

// ---- no device, bad specs, bad files ------------------------------------------------------

TEST(SpaceMouseDevice, OpenWithoutADeviceFailsWithOneLineNamingTheKnownIdsAndWhatFollows) {
    auto device = makeDevice("spacemouse");  // an absent device is no spec error
    ASSERT_TRUE(device);
    std::string error;
    try {
        device->open();
    } catch (const cw::Error& failure) {
        error = failure.what();
    }
    if (error.empty()) {
        device->close();
        GTEST_SKIP() << "a SpaceMouse is plugged into this machine";
    }
    EXPECT_EQ(error.rfind("no SpaceMouse found (known ids: 046d:c603 046d:c605 ", 0), 0u) << error;
    EXPECT_NE(error.find("256f:c652), "), std::string::npos) << "the id list is whole: " << error;
    // What the tracker does next, where libusb can watch this machine's USB and where it cannot.
    const bool watching = error.ends_with("), waiting for one to be plugged in (USB hot-plug)");
    const bool retrying = error.find("), retrying every 0.5 s (no USB hot-plug: libusb") != std::string::npos &&
                          error.back() == ')';
    EXPECT_TRUE(watching || retrying) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    CollectingSink sink;
    EXPECT_EQ(device->poll(10ms, sink), PollStatus::Lost) << "poll before a successful open";
}

TEST(SpaceMouseDevice, OpenWithAnAbsentSerialOrPathFailsCleanly) {
    auto bySerial = makeDevice("spacemouse?serial=NO-SUCH-SERIAL");
    ASSERT_TRUE(bySerial);
    std::string error = thrownMessage([&] { bySerial->open(); });
    EXPECT_EQ(error.rfind("no SpaceMouse with serial NO-SUCH-SERIAL found (known ids: ", 0), 0u) << error;

    auto byPath = makeDevice("spacemouse?path=/dev/no-such-hidraw");
    ASSERT_TRUE(byPath);
    error = thrownMessage([&] { byPath->open(); });
    EXPECT_EQ(error.rfind("cannot open SpaceMouse /dev/no-such-hidraw", 0), 0u) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST(SpaceMouseDevice, BadSpecsAreRefusedWithOneLine) {
    const std::pair<std::string, std::string> cases[] = {
        {"spacemouse?speed=2", "unknown option 'speed' (known: serial, path, record)"},
        {"spacemouse?serial=A&path=/dev/hidraw0", "give serial or path, not both"},
        {"spacemouse:" + kSession.string() + "?serial=A", "unknown option 'serial' (known: speed, record)"},
        {"spacemouse:" + kSession.string() + "?speed=0", "speed '0' is not a positive number or 'max'"},
        {"spacemouse:" + kSession.string() + "?speed=fast", "speed 'fast' is not a positive number or 'max'"},
        {"spacemouse:/no/such/file.cwhid", "/no/such/file.cwhid: cannot read: No such file or directory"},
        {"spacemouse?record=/no/such/dir/out.cwhid", "cannot write /no/such/dir/out.cwhid: open: No such file or directory"},
    };
    for (const auto& [spec, message] : cases) EXPECT_EQ(thrownMessage([&] { makeDevice(spec); }), message) << spec;
}

TEST(SpaceMouseDevice, MalformedRecordingsAreRefusedWithFileRecordAndOffset) {
    const std::filesystem::path directory = cw::test::scratchDirectory("SpaceMouseDevice.Malformed");
    const std::vector<std::uint8_t> good = recording({{0, axisReport(1, {1, 2, 3})}, {5, axisReport(2, {1, 2, 3})}});

    std::vector<std::uint8_t> badMagic = good;
    badMagic[5] = '2';
    std::vector<std::uint8_t> pastEnd = good;
    pastEnd.resize(pastEnd.size() - 3);  // the second record's report is cut
    std::vector<std::uint8_t> cutHeader = good;
    cutHeader.resize(7 + 12 + 7 + 5);
    std::vector<std::uint8_t> tooLong = recording({{0, std::vector<std::uint8_t>(4097, 1)}});
    const std::vector<std::uint8_t> backwards = recording({{10, axisReport(1, {1, 2, 3})}, {9, axisReport(1, {1, 2, 3})}});

    const std::pair<std::vector<std::uint8_t>, std::string> cases[] = {
        {{}, ": not a HID recording (the file does not start with \"CWHID1\\n\")"},
        {badMagic, ": not a HID recording (the file does not start with \"CWHID1\\n\")"},
        {pastEnd, ": record 1 at byte 26: length 7 runs past the end of the file (42 bytes)"},
        {cutHeader, ": record 1 at byte 26: header cut off (5 of 12 bytes)"},
        {tooLong, ": record 0 at byte 7: length 4097 exceeds 4096"},
        {backwards, ": record 1 at byte 26: time 9 us is before the previous record's 10 us"},
    };
    int index = 0;
    for (const auto& [bytes, message] : cases) {
        const std::filesystem::path path = directory / ("case" + std::to_string(index++) + ".cwhid");
        writeBytes(path, bytes);
        EXPECT_EQ(thrownMessage([&] { makeDevice("spacemouse:" + path.string()); }), path.string() + message);
    }

    // The good one, and one without records (plays nothing and finishes), are accepted.
    const std::filesystem::path goodPath = directory / "good.cwhid";
    writeBytes(goodPath, good);
    const std::filesystem::path emptyPath = directory / "empty.cwhid";
    writeBytes(emptyPath, recording({}));
    for (const auto& path : {goodPath, emptyPath}) {
        auto device = makeDevice("spacemouse:" + path.string() + "?speed=max");
        ASSERT_TRUE(device);
        device->open();
        CollectingSink sink;
        EXPECT_EQ(pollToEnd(*device, sink), PollStatus::Finished);
        EXPECT_EQ(sink.published.size(), path == goodPath ? 2u : 0u);
    }
}

}  // namespace
