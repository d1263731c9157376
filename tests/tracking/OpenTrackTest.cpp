// opentrack's UDP output: the six little-endian doubles, the axis conventions (OpenTrack.h), and
// the device over loopback UDP.

#include <cw/tracking/OpenTrack.h>

#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <cw/tracking/DTrackWriter.h>

#include "RecordingSink.h"  // UdpSender
#include "ThrownError.h"

namespace cw::tracking {
namespace {

using cw::test::thrownMessage;

using namespace std::chrono_literals;
using Datagram = std::array<std::byte, kOpenTrackPacketBytes>;

/// x, y, z (cm), yaw, pitch, roll (degrees) as opentrack writes them: little-endian doubles.
Datagram datagram(double x_cm, double y_cm, double z_cm, double yaw_deg, double pitch_deg, double roll_deg) {
    Datagram bytes{};
    const std::array<double, 6> values{x_cm, y_cm, z_cm, yaw_deg, pitch_deg, roll_deg};
    for (std::size_t i = 0; i < values.size(); ++i) {
        std::uint64_t bits = std::bit_cast<std::uint64_t>(values[i]);
        for (std::size_t b = 0; b < 8; ++b, bits >>= 8) bytes[i * 8 + b] = std::byte(bits & 0xff);
    }
    return bytes;
}

Pose parse(const Datagram& bytes) {
    PacketError error;
    const std::optional<Pose> pose = parseOpenTrackPacket(bytes, error);
    EXPECT_TRUE(pose) << error.message;
    return pose.value_or(Pose{});
}

PacketFault faultOf(std::span<const std::byte> bytes) {
    PacketError error;
    EXPECT_FALSE(parseOpenTrackPacket(bytes, error));
    EXPECT_FALSE(error.message.empty());
    return error.fault;
}

void expectNear(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance = 1e-12) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

const glm::dvec3 kForward{0, 0, -1};
const glm::dvec3 kRight{1, 0, 0};

TEST(OpenTrackParser, ZerosAreTheOriginLookingForward) {
    const Pose pose = parse(datagram(0, 0, 0, 0, 0, 0));
    expectNear(pose.position_m, {0, 0, 0});
    EXPECT_DOUBLE_EQ(pose.orientation.w, 1.0);
}

TEST(OpenTrackParser, HandWrittenLittleEndianBytes) {
    // 1.0 is 0x3ff0000000000000: little-endian, its last byte is 0x3f. x = 1 cm, yaw = 2 degrees
    // (0x4000000000000000).
    Datagram bytes{};
    bytes[7] = std::byte{0x3f};
    bytes[6] = std::byte{0xf0};
    bytes[3 * 8 + 7] = std::byte{0x40};
    const Pose pose = parse(bytes);
    expectNear(pose.position_m, {-0.01, 0, 0});
    const glm::dquat expected = glm::angleAxis(glm::radians(-2.0), glm::dvec3(0, 1, 0));
    EXPECT_NEAR(std::abs(glm::dot(pose.orientation, expected)), 1.0, 1e-12);
}

TEST(OpenTrackParser, CentimetresBecomeMetresWithOpentracksXToTheLeft) {
    const Pose pose = parse(datagram(10, 20, -30, 0, 0, 0));
    expectNear(pose.position_m, {-0.10, 0.20, -0.30});
}

TEST(OpenTrackParser, PositiveYawTurnsRight) {
    expectNear(parse(datagram(0, 0, 0, 90, 0, 0)).orientation * kForward, kRight);
}

TEST(OpenTrackParser, PositivePitchLooksUp) {
    expectNear(parse(datagram(0, 0, 0, 0, 90, 0)).orientation * kForward, {0, 1, 0});
}

TEST(OpenTrackParser, PositiveRollTiltsTheHeadLeft) {
    // The right ear goes up, the top of the head to the left.
    const glm::dquat q = parse(datagram(0, 0, 0, 0, 0, 90)).orientation;
    expectNear(q * kRight, {0, 1, 0});
    expectNear(q * glm::dvec3(0, 1, 0), {-1, 0, 0});
}

TEST(OpenTrackParser, YawIsOutermost) {
    // Turned right, then looking up 45 degrees: the gaze goes right and up, not forward.
    const glm::dvec3 gaze = parse(datagram(0, 0, 0, 90, 45, 0)).orientation * kForward;
    expectNear(gaze, {std::sqrt(0.5), std::sqrt(0.5), 0}, 1e-12);
}

TEST(OpenTrackParser, OrientationIsUnit) {
    const glm::dquat q = parse(datagram(1, 2, 3, 170, -80, 33)).orientation;
    EXPECT_NEAR(glm::length(q), 1.0, 1e-12);
}

TEST(OpenTrackParser, ShortDatagramIsTruncatedLongIsMalformed) {
    const Datagram bytes = datagram(1, 2, 3, 4, 5, 6);
    EXPECT_EQ(faultOf({}), PacketFault::Truncated);
    EXPECT_EQ(faultOf(std::span(bytes).first(47)), PacketFault::Truncated);
    std::vector<std::byte> longer(bytes.begin(), bytes.end());
    longer.push_back(std::byte{0});
    EXPECT_EQ(faultOf(longer), PacketFault::Malformed);
    longer.resize(96);
    EXPECT_EQ(faultOf(longer), PacketFault::Malformed);
}

TEST(OpenTrackParser, NonFiniteAndHugeValuesAreMalformed) {
    constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (int field = 0; field < 6; ++field) {
        for (const double bad : {kNan, kInf, -kInf, 1e300}) {
            std::array<double, 6> values{};
            values[static_cast<std::size_t>(field)] = bad;
            PacketError error;
            const Datagram bytes = datagram(values[0], values[1], values[2], values[3], values[4], values[5]);
            EXPECT_FALSE(parseOpenTrackPacket(bytes, error)) << field;
            EXPECT_EQ(error.fault, PacketFault::Malformed);
        }
    }
    EXPECT_EQ(faultOf(datagram(0, 0, 0, 400, 0, 0)), PacketFault::Malformed);
    PacketError error;
    parseOpenTrackPacket(datagram(0, 0, 0, 0, kNan, 0), error);
    EXPECT_NE(error.message.find("pitch"), std::string::npos) << error.message;
}

TEST(OpenTrackParser, RandomBytesGiveAUnitPoseOrAreMalformed) {
    std::mt19937 random(4242);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int round = 0; round < 5000; ++round) {
        Datagram bytes{};
        for (std::byte& b : bytes) b = std::byte(static_cast<unsigned char>(byte(random)));
        PacketError error;
        if (const std::optional<Pose> pose = parseOpenTrackPacket(bytes, error)) {
            EXPECT_NEAR(glm::length(pose->orientation), 1.0, 1e-9);
            EXPECT_TRUE(std::isfinite(pose->position_m.x));
        } else {
            EXPECT_EQ(error.fault, PacketFault::Malformed);
        }
    }
}

// ---- the device over loopback UDP ---------------------------------------------------------

using cw::test::RecordingSink;

using cw::test::pollFor;

TEST(OpenTrackDevice, PublishesTheHeadAndCountsBadDatagrams) {
    OpenTrackDevice device({.host = "127.0.0.1", .port = 0});
    device.open();
    ASSERT_GT(device.boundPort(), 0);
    UdpSender sender(device.boundPort());

    const Datagram first = datagram(-5, 160, 60, 0, 0, 0);
    ASSERT_TRUE(sender.send(first));
    ASSERT_TRUE(sender.send(std::span(first).first(40)));                              // truncated
    ASSERT_TRUE(sender.send(std::vector<std::byte>(600, std::byte{1})));                 // too long
    ASSERT_TRUE(sender.send(datagram(0, 0, 0, std::numeric_limits<double>::quiet_NaN(), 0, 0)));  // malformed
    ASSERT_TRUE(sender.send(datagram(0, 150, 0, 90, 0, 0)));

    RecordingSink sink;
    pollFor(device, sink, 5);
    EXPECT_EQ(sink.packets, 2);
    EXPECT_EQ(sink.truncated, 1);
    EXPECT_EQ(sink.malformed, 2);
    ASSERT_EQ(sink.published.size(), 2u);
    EXPECT_EQ(sink.published[0].target, "head");
    EXPECT_EQ(sink.published[1].target, "head");
    EXPECT_EQ(sink.published[0].sample.frame, 1u);
    EXPECT_EQ(sink.published[1].sample.frame, 2u);
    EXPECT_TRUE(sink.published[0].sample.hasPose);
    EXPECT_TRUE(std::isnan(sink.published[0].sample.deviceTime_s));
    expectNear(sink.published[0].sample.pose.position_m, {0.05, 1.6, 0.6});
    expectNear(sink.published[1].sample.pose.orientation * kForward, kRight);
    for (const std::string& message : sink.messages) EXPECT_NE(message.find("opentrack udp://127.0.0.1:"), std::string::npos);
}

TEST(OpenTrackDevice, ClosedDeviceReportsLost) {
    OpenTrackDevice device({.host = "127.0.0.1", .port = 0});
    RecordingSink sink;
    EXPECT_EQ(device.poll(1ms, sink), PollStatus::Lost);
    device.open();
    EXPECT_EQ(device.poll(1ms, sink), PollStatus::Ok);
    device.close();
    EXPECT_EQ(device.poll(1ms, sink), PollStatus::Lost);
    EXPECT_EQ(device.boundPort(), 0);
}

TEST(OpenTrackDevice, MadeFromASpec) {
    std::unique_ptr<TrackerDevice> device = makeOpenTrackDevice(parseTrackerSpec("opentrack:udp://127.0.0.1:0"));
    ASSERT_TRUE(device);
    EXPECT_NO_THROW(device->open());

    const TrackerSpec withOption = parseTrackerSpec("opentrack:udp://:4242?smooth=1");
    EXPECT_EQ(thrownMessage([&] { makeOpenTrackDevice(withOption); }),
              "opentrack:udp://:4242?smooth=1: opentrack takes no options, got 'smooth'");
}

}  // namespace
}  // namespace cw::tracking
