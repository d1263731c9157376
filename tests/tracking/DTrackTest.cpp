// The DTrack2 ASCII parser against packets written from the manual's format, and the device over
// loopback UDP. Every test is deterministic and needs no DTrack.

#include <cw/tracking/DTrack.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <cw/tracking/DTrackWriter.h>

#include "RecordingSink.h"
#include "ThrownError.h"

namespace cw::tracking {
namespace {

using cw::test::thrownMessage;

using namespace std::chrono_literals;

// Written by hand from the DTrack2 manual's line examples (technical appendix B.2), so the parser
// is not only checked against the test's own writer. CRLF line ends, as DTrack sends.
constexpr std::string_view kManualPacket =
    "fr 21753\r\n"
    "ts 39596.024831\r\n"
    "6dcal 4\r\n"
    "6d 1 [0 1.000][326.848 -187.216 109.503][-0.940508 -0.339238 -0.019025 0.333599 -0.932599 0.137735 "
    "-0.064467 0.123194 0.990286]\r\n"
    "6df2 2 2 [0 1.000 6 2][261.103 116.520 41.085][-0.241543 0.968868 -0.054332 -0.482366 -0.168461 "
    "-0.859619 -0.842010 -0.181427 0.508039][5 0.000 -0.500] [1 -1.000 6 2][0.000 0.000 0.000][0.000 0.000 "
    "0.000 0.000 0.000 0.000 0.000 0.000 0.000][32 1.000 0.000]\r\n"
    "3d 2 [71 1.000][-331.364 -58.633 1048.259] [72 1.000][1000.000 -2500.500 0.001]\r\n";

std::optional<DTrackFrame> parse(std::string_view packet) {
    PacketError error;
    std::optional<DTrackFrame> frame = parseDTrackPacket(packet, error);
    EXPECT_TRUE(frame.has_value()) << error.message;
    return frame;
}

/// The fault of a packet that must fail, with its message checked to be one line.
PacketFault faultOf(std::string_view packet) {
    PacketError error;
    const std::optional<DTrackFrame> frame = parseDTrackPacket(packet, error);
    EXPECT_FALSE(frame.has_value()) << "parsed: " << packet;
    EXPECT_FALSE(error.message.empty());
    EXPECT_EQ(error.message.find('\n'), std::string::npos) << error.message;
    return error.fault;
}

/// A packet of a frame counter and `line`.
std::string packetWithLine(std::string_view line) {
    return "fr 1\r\n" + std::string(line) + "\r\n";
}

void expectNear(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

TEST(DTrackParser, ParsesTheManualsExampleLines) {
    const std::optional<DTrackFrame> frame = parse(kManualPacket);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->frameCounter, 21753u);
    ASSERT_TRUE(frame->timestamp_s);
    EXPECT_DOUBLE_EQ(*frame->timestamp_s, 39596.024831);
    EXPECT_EQ(frame->calibratedBodies, 4);

    ASSERT_EQ(frame->bodies.size(), 1u);
    const DTrackTarget& body = frame->bodies[0];
    EXPECT_EQ(body.id, 0);
    EXPECT_TRUE(body.tracked());
    expectNear(body.position_room_m, {0.326848, -0.187216, 0.109503}, 1e-12);
    // Column-wise: b1 is R(1,0) (glm: column 0, row 1), b3 is R(0,1) (column 1, row 0).
    EXPECT_DOUBLE_EQ(body.R_room_target[0][0], -0.940508);
    EXPECT_DOUBLE_EQ(body.R_room_target[0][1], -0.339238);
    EXPECT_DOUBLE_EQ(body.R_room_target[1][0], 0.333599);
    EXPECT_DOUBLE_EQ(body.R_room_target[2][2], 0.990286);

    ASSERT_EQ(frame->flysticks.size(), 2u);
    const DTrackFlystick& held = frame->flysticks[0];
    EXPECT_TRUE(held.tracked());
    EXPECT_EQ(held.buttonCount, 6);
    EXPECT_EQ(held.buttons, 5u);  // buttons 0 and 2
    ASSERT_EQ(held.controllers.size(), 2u);
    EXPECT_DOUBLE_EQ(held.controllers[0], 0.0);
    EXPECT_DOUBLE_EQ(held.controllers[1], -0.5);
    const DTrackFlystick& away = frame->flysticks[1];
    EXPECT_FALSE(away.tracked());  // kept, with its buttons and joystick
    EXPECT_EQ(away.buttons, 32u);
    EXPECT_DOUBLE_EQ(away.controllers[0], 1.0);

    ASSERT_EQ(frame->markers.size(), 2u);
    EXPECT_EQ(frame->markers[0].id, 71);
    expectNear(frame->markers[0].position_room_m, {-0.331364, -0.058633, 1.048259}, 1e-12);
}

TEST(DTrackParser, MillimetresBecomeMetres) {
    const std::optional<DTrackFrame> frame = parse(kManualPacket);
    ASSERT_TRUE(frame);
    expectNear(frame->markers[1].position_room_m, {1.0, -2.5005, 0.000001}, 1e-12);
}

TEST(DTrackParser, LfLineEndsParseLikeCrlf) {
    std::string lf(kManualPacket);
    std::erase(lf, '\r');
    const std::optional<DTrackFrame> crlf = parse(kManualPacket);
    const std::optional<DTrackFrame> lfOnly = parse(lf);
    ASSERT_TRUE(crlf && lfOnly);
    EXPECT_EQ(lfOnly->frameCounter, crlf->frameCounter);
    EXPECT_EQ(lfOnly->markers.size(), 2u);
    EXPECT_EQ(lfOnly->flysticks[0].buttons, crlf->flysticks[0].buttons);
}

TEST(DTrackParser, RotationMatrixIsColumnWise) {
    // R rotates +90 degrees about z: its first column, b0 b1 b2, is the image of x = (0, 1, 0).
    const std::optional<DTrackFrame> frame = parse(packetWithLine("6d 1 [3 0.950][0 0 0][0 1 0 -1 0 0 0 0 1]"));
    ASSERT_TRUE(frame);
    const glm::dmat3& R = frame->bodies[0].R_room_target;
    expectNear(R * glm::dvec3(1, 0, 0), {0, 1, 0}, 1e-12);
    expectNear(R * glm::dvec3(0, 1, 0), {-1, 0, 0}, 1e-12);
    const glm::dquat q = glm::quat_cast(R);
    const glm::dquat expected = glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 0, 1));
    EXPECT_NEAR(std::abs(glm::dot(q, expected)), 1.0, 1e-12);
}

TEST(DTrackParser, WrittenRotationRoundTrips) {
    const glm::dquat q = glm::angleAxis(0.7, glm::normalize(glm::dvec3(1, -2, 3)));
    DTrackPacketRecord record;
    record.frame = 9;
    record.bodies.push_back({.id = 2, .quality = 0.8, .position_m = {0.25, 1.5, -0.75}, .R_room_body = glm::mat3_cast(q)});
    const std::optional<DTrackFrame> frame = parse(formatDTrackPacket(record));
    ASSERT_TRUE(frame);
    ASSERT_EQ(frame->bodies.size(), 1u);
    EXPECT_EQ(frame->bodies[0].id, 2);
    EXPECT_DOUBLE_EQ(frame->bodies[0].quality, 0.8);
    expectNear(frame->bodies[0].position_room_m, {0.25, 1.5, -0.75}, 1e-6);
    const glm::dquat parsed = glm::normalize(glm::quat_cast(frame->bodies[0].R_room_target));
    EXPECT_NEAR(std::abs(glm::dot(parsed, q)), 1.0, 1e-9);
}

TEST(DTrackParser, OldPositionBlockWithAnglesIsAccepted) {
    // DTrack2's manual still prints the Euler angles after the position; they are ignored.
    const std::optional<DTrackFrame> frame = parse(
        "fr 5\r\n6d 1 [0 1.000][326.848 -187.216 109.503 -160.4704 -3.6963 -7.0913][-0.940508 -0.339238 "
        "-0.019025 0.333599 -0.932599 0.137735 -0.064467 0.123194 0.990286]\r\n");
    ASSERT_TRUE(frame);
    expectNear(frame->bodies[0].position_room_m, {0.326848, -0.187216, 0.109503}, 1e-12);
}

TEST(DTrackParser, ParsesMeasurementToolsAndOldFlysticks) {
    const std::optional<DTrackFrame> frame = parse(
        "fr 6\r\n"
        "6dmt2 1 1 [0 1.000 4 2.000][326.848 -187.216 109.503][0.911812 -0.038421 0.408806 0.095040 0.988324 "
        "-0.119094 -0.399457 0.147444 0.904817][1][8.178e-04 9.166e-04 1.084e-03 4.463e-02 9.025e-03 1.286e-02]\r\n"
        "6df 1 [0 1.000 2][261.103 116.520 41.085 19.6522 -57.3530 116.5992][-0.241543 0.968868 -0.054332 "
        "-0.482366 -0.168461 -0.859619 -0.842010 -0.181427 0.508039]\r\n");
    ASSERT_TRUE(frame);
    ASSERT_EQ(frame->tools.size(), 1u);
    EXPECT_EQ(frame->tools[0].buttons, 1u);
    EXPECT_DOUBLE_EQ(frame->tools[0].tipRadius_m, 0.002);
    ASSERT_EQ(frame->flysticks.size(), 1u);
    EXPECT_EQ(frame->flysticks[0].buttons, 2u);
    EXPECT_TRUE(frame->flysticks[0].controllers.empty());
}

TEST(DTrackParser, SkipsUnknownLineTypes) {
    const std::optional<DTrackFrame> frame = parse(
        "fr 7\r\n"
        "6di 1 [0 2 0.000][1 2 3][1 0 0 0 1 0 0 0 1]\r\n"
        "gl 1 [0 1.000 1 3][...anything...]\r\n"
        "st 0\r\n"
        "ts2 39596 24831\r\n"
        "futurething 3 [x y z] {whatever}\r\n"
        "6d 0\r\n");
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->frameCounter, 7u);
    EXPECT_TRUE(frame->bodies.empty());
}

TEST(DTrackParser, TrailingNulAndBlankLinesAreAccepted) {
    using namespace std::string_literals;
    const std::optional<DTrackFrame> frame = parse("fr 8\r\n\r\n6d 0\r\n\0"s);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->frameCounter, 8u);
}

TEST(DTrackParser, EmptyPacketIsMalformed) {
    using namespace std::string_literals;
    EXPECT_EQ(faultOf(""), PacketFault::Malformed);
    EXPECT_EQ(faultOf("\0\0"s), PacketFault::Malformed);
    EXPECT_EQ(faultOf("\r\n\r\n"), PacketFault::Malformed);  // no frame counter
}

TEST(DTrackParser, GarbageTextIsMalformed) {
    EXPECT_EQ(faultOf("hello world\r\n"), PacketFault::Malformed);          // no 'fr'
    EXPECT_EQ(faultOf("fr 1\r\nHELLO world\r\n"), PacketFault::Malformed);  // not a line type
    EXPECT_EQ(faultOf("fr 1\r\n[0 1.000]\r\n"), PacketFault::Malformed);
    EXPECT_EQ(faultOf("fr 1 2\r\n"), PacketFault::Malformed);
    EXPECT_EQ(faultOf("fr 1\r\nfr 2\r\n"), PacketFault::Malformed);  // a line type twice
}

TEST(DTrackParser, NonPrintableBytesAreMalformed) {
    using namespace std::string_literals;
    EXPECT_EQ(faultOf("fr 1\r\n6d 0\0\r\n"s), PacketFault::Malformed);
    EXPECT_EQ(faultOf("fr 1\r\n6d \xff\r\n"), PacketFault::Malformed);
}

TEST(DTrackParser, RandomBinaryIsRejectedWithoutCrashing) {
    std::mt19937 random(20240611);
    std::uniform_int_distribution<int> byte(0, 255);
    std::uniform_int_distribution<int> length(1, 400);
    for (int round = 0; round < 2000; ++round) {
        std::string packet(static_cast<std::size_t>(length(random)), '\0');
        for (char& c : packet) c = static_cast<char>(byte(random));
        packet.back() = 'x';  // not all trailing NULs
        PacketError error;
        EXPECT_FALSE(parseDTrackPacket(packet, error)) << round;
        EXPECT_EQ(error.fault, PacketFault::Malformed) << error.message;
    }
}

TEST(DTrackParser, BadNumbersAreMalformed) {
    for (const std::string_view line : {
             "fr abc", "fr -1", "fr 4294967296", "fr 1.5", "fr 99999999999999999999999",
         }) {
        EXPECT_EQ(faultOf(std::string(line) + "\r\n"), PacketFault::Malformed) << line;
    }
    for (const std::string_view line : {
             "ts nan", "ts inf", "ts -3", "ts 1e999", "6dcal x",
             "6d 1 [0 x][1 2 3][1 0 0 0 1 0 0 0 1]",
             "6d 1 [0 2.5][1 2 3][1 0 0 0 1 0 0 0 1]",                 // quality beyond [-1, 1]
             "6d 1 [-1 1.000][1 2 3][1 0 0 0 1 0 0 0 1]",              // negative id
             "6d 1 [0 1.000][1e999 2 3][1 0 0 0 1 0 0 0 1]",           // overflows a double
             "6d 1 [0 1.000][2e6 2 3][1 0 0 0 1 0 0 0 1]",             // 2 km: garbage
             "6d 1 [0 1.000][nan 2 3][1 0 0 0 1 0 0 0 1]",
             "6d 1 [0 1.000][1 2 3][1 0 0 0 1 0 0 0 inf]",
             "6d 1 [0 1.000][1 2 3][0 0 0 0 0 0 0 0 0]",               // tracked, but no rotation
             "6d 1 [0 1.000][1 2 3][-1 0 0 0 1 0 0 0 1]",              // a reflection
             "6d 1 [0 1.000][1 2 3][2 0 0 0 1 0 0 0 1]",               // not orthonormal
             "6df2 1 1 [0 1.000 6 2][1 2 3][1 0 0 0 1 0 0 0 1][1 0.5 7.0]",  // joystick beyond 1
             "6df2 1 1 [0 1.000 6 9][1 2 3][1 0 0 0 1 0 0 0 1][1 0 0 0 0 0 0 0 0 0]",  // 9 controllers
             "6df2 1 1 [0 1.000 6 2][1 2 3][1 0 0 0 1 0 0 0 1][-1 0 0]",  // negative button word
             "6d 99999999999 [0 1.000][1 2 3][1 0 0 0 1 0 0 0 1]",
         }) {
        EXPECT_EQ(faultOf(packetWithLine(line)), PacketFault::Malformed) << line;
    }
}

TEST(DTrackParser, UntrackedTargetsMayCarryZeros) {
    const std::optional<DTrackFrame> frame = parse(packetWithLine("6d 1 [4 -1.000][0 0 0][0 0 0 0 0 0 0 0 0]"));
    ASSERT_TRUE(frame);
    EXPECT_FALSE(frame->bodies[0].tracked());
}

TEST(DTrackParser, BrokenBlocksAreMalformed) {
    for (const std::string_view line : {
             "6d 1 [0 1.000[1 2 3][1 0 0 0 1 0 0 0 1]",     // '[' inside a block
             "6d 1 0 1.000][1 2 3][1 0 0 0 1 0 0 0 1]",     // no '['
             "6d 1 [0 1.000]][1 2 3][1 0 0 0 1 0 0 0 1]",   // a stray ']'
             "6d 1 [0 1.000] x [1 2 3][1 0 0 0 1 0 0 0 1]",  // text between blocks
             "6d 1 [0 1.000][1 2 3",                         // unclosed, but the line ends properly
         }) {
        EXPECT_EQ(faultOf(packetWithLine(line) + "3d 0\r\n"), PacketFault::Malformed) << line;
    }
}

TEST(DTrackParser, CountsThatDoNotMatchAreMalformed) {
    for (const std::string_view line : {
             "6d 2 [0 1.000][1 2 3][1 0 0 0 1 0 0 0 1]",                                    // one short
             "6d 1 [0 1.000][1 2 3][1 0 0 0 1 0 0 0 1] [1 1.000][1 2 3][1 0 0 0 1 0 0 0 1]",  // one over
             "6d 1 [0 1.000 0][1 2 3][1 0 0 0 1 0 0 0 1]",                                  // [id qu] of 3
             "6d 1 [0 1.000][1 2 3 4][1 0 0 0 1 0 0 0 1]",                                  // position of 4
             "6d 1 [0 1.000][1 2 3][1 0 0 0 1 0 0 0]",                                      // rotation of 8
             "6d 2 [0 1.000][1 2 3][1 0 0 0 1 0 0 0 1] [0 1.000][1 2 3][1 0 0 0 1 0 0 0 1]",  // id twice
             "6df2 1 2 [0 1.000 6 2][1 2 3][1 0 0 0 1 0 0 0 1][0 0 0] [1 1.000 6 2][1 2 3][1 0 0 0 1 0 0 0 1][0 0 0]",
             "6df2 1 1 [0 1.000 6 2][1 2 3][1 0 0 0 1 0 0 0 1][0 0]",     // one controller short
             "6df2 1 1 [0 1.000 40 0][1 2 3][1 0 0 0 1 0 0 0 1][0]",      // 40 buttons need 2 words
             "3d 1 [5 1.000][1 2 3 4 5 6]",                               // markers have no angles
             "6d 1 [0 1.000][1 2 3][1 0 0 0 1 0 0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0]",
         }) {
        EXPECT_EQ(faultOf(packetWithLine(line)), PacketFault::Malformed) << line;
    }
    EXPECT_EQ(faultOf("fr 1\r\n6d 0\r\n6d 0\r\n"), PacketFault::Malformed);
}

TEST(DTrackParser, PacketCutMidBlockIsTruncated) {
    EXPECT_EQ(faultOf("fr 1\r\n6d 1 [0 1.000][326.848 -187.2"), PacketFault::Truncated);
    EXPECT_EQ(faultOf("fr 1\r\n6d 1 [0 1.000][326.848 -187.216 109.503]"), PacketFault::Truncated);
    EXPECT_EQ(faultOf("fr 1\r\n6df2 2"), PacketFault::Truncated);
    EXPECT_EQ(faultOf("fr 1\r\nts"), PacketFault::Truncated);
}

TEST(DTrackParser, EveryCutAfterTheFrameCounterIsTruncatedOrComplete) {
    // A cut that leaves complete lines is undetectable; any other cut must read as truncated,
    // never as garbage.
    const std::string_view packet = kManualPacket;
    const std::size_t afterFr = packet.find('\n') + 1;
    std::size_t truncated = 0;
    for (std::size_t cut = afterFr; cut < packet.size(); ++cut) {
        PacketError error;
        if (!parseDTrackPacket(packet.substr(0, cut), error)) {
            EXPECT_EQ(error.fault, PacketFault::Truncated) << "cut at " << cut << ": " << error.message;
            ++truncated;
        }
    }
    EXPECT_GT(truncated, packet.size() / 2);
    // Inside the last line's blocks every cut is caught.
    const std::size_t lastLine = packet.rfind("3d ");
    for (std::size_t cut = lastLine + 2; cut + 2 < packet.size(); ++cut) {
        PacketError error;
        EXPECT_FALSE(parseDTrackPacket(packet.substr(0, cut), error)) << "cut at " << cut;
    }
}

// ---- the device over loopback UDP ---------------------------------------------------------

/// Records what a device hands over, as the Tracker would receive it.
using cw::test::RecordingSink;

using cw::test::pollFor;

std::string packetWithFrame(std::uint32_t frame) {
    DTrackPacketRecord record;
    record.frame = frame;
    record.timestamp_s = frame / 100.0;
    record.bodies.push_back({.id = 1, .position_m = {0.0, 1.0, 0.0}});
    return formatDTrackPacket(record);
}

TEST(DTrackDevice, PublishesEveryTargetOverLoopback) {
    DTrackDevice device({.host = "127.0.0.1", .port = 0});
    device.open();
    ASSERT_GT(device.boundPort(), 0);

    DTrackPacketRecord record;
    record.frame = 4242;
    record.timestamp_s = 100.25;
    record.calibratedBodies = 2;
    const glm::dquat turned = glm::angleAxis(glm::radians(30.0), glm::dvec3(0, 0, 1));
    record.bodies.push_back({.id = 0, .quality = 0.9, .position_m = {0.5, -0.25, 1.75}, .R_room_body = glm::mat3_cast(turned)});
    record.flysticks.push_back({.id = 0, .position_m = {1, 2, 3}, .buttons = 0b101, .controllers = {0.25, -1.0}});
    record.flysticks.push_back({.id = 1, .quality = -1.0, .buttons = 0b10, .controllers = {0.0, 0.5}});
    record.extraLines = "3d 1 [17 1.000][100.000 200.000 300.000]\r\n6dmt 1 [0 1.000 0][1 2 3][1 0 0 0 1 0 0 0 1]\r\n";
    UdpSender sender(device.boundPort());
    ASSERT_TRUE(sender.send(formatDTrackPacket(record)));

    RecordingSink sink;
    pollFor(device, sink, 1);
    EXPECT_EQ(sink.packets, 1);
    ASSERT_EQ(sink.published.size(), 5u);

    const RecordingSink::Published* body = sink.find("body0");
    ASSERT_TRUE(body);
    EXPECT_EQ(body->sample.frame, 4242u);
    EXPECT_DOUBLE_EQ(body->sample.deviceTime_s, 100.25);
    EXPECT_GT(body->sample.time_s, 0.0);
    EXPECT_TRUE(body->sample.hasPose);
    EXPECT_FLOAT_EQ(body->sample.quality, 0.9f);
    expectNear(body->sample.pose.position_m, {0.5, -0.25, 1.75}, 1e-6);
    EXPECT_NEAR(std::abs(glm::dot(body->sample.pose.orientation, turned)), 1.0, 1e-9);

    const RecordingSink::Published* held = sink.find("flystick0");
    ASSERT_TRUE(held);
    EXPECT_TRUE(held->sample.hasPose);
    EXPECT_EQ(held->sample.buttons, 0b101u);
    ASSERT_EQ(held->sample.axisCount, 2);
    EXPECT_FLOAT_EQ(held->sample.axes[0], 0.25f);
    EXPECT_FLOAT_EQ(held->sample.axes[1], -1.0f);

    const RecordingSink::Published* away = sink.find("flystick1");
    ASSERT_TRUE(away);
    EXPECT_FALSE(away->sample.hasPose);  // untracked: no pose, but its inputs
    EXPECT_EQ(away->sample.buttons, 0b10u);
    EXPECT_FLOAT_EQ(away->sample.axes[1], 0.5f);

    const RecordingSink::Published* marker = sink.find("marker17");
    ASSERT_TRUE(marker);
    expectNear(marker->sample.pose.position_m, {0.1, 0.2, 0.3}, 1e-12);
    EXPECT_DOUBLE_EQ(marker->sample.pose.orientation.w, 1.0);
    EXPECT_TRUE(sink.find("tool0"));
}

TEST(DTrackDevice, SkipsReorderedPacketsAndFollowsARestart) {
    DTrackDevice device({.host = "127.0.0.1", .port = 0});
    device.open();
    UdpSender sender(device.boundPort());
    // 9999 arrives late and 10001 twice; then DTrack restarts from 3, far behind: a new sequence.
    const std::vector<std::uint32_t> sent{10000, 10001, 9999, 10001, 3, 4};
    for (std::uint32_t frame : sent) ASSERT_TRUE(sender.send(packetWithFrame(frame)));

    RecordingSink sink;
    pollFor(device, sink, static_cast<int>(sent.size()));
    EXPECT_EQ(sink.packets, 6);
    EXPECT_EQ(sink.reordered, 2);
    std::vector<std::uint64_t> used;
    for (const RecordingSink::Published& entry : sink.published) used.push_back(entry.sample.frame);
    EXPECT_EQ(used, (std::vector<std::uint64_t>{10000, 10001, 3, 4}));
}

TEST(DTrackDevice, CountsGarbageAndCutPacketsAndKeepsGoing) {
    DTrackDevice device({.host = "127.0.0.1", .port = 0});
    device.open();
    UdpSender sender(device.boundPort());
    const std::string good = packetWithFrame(50);
    ASSERT_TRUE(sender.send("\x01\x02garbage\xff"));
    ASSERT_TRUE(sender.send(std::string_view(good).substr(0, good.size() - 20)));  // cut mid-block
    // Longer than the device reads: the kernel drops its tail (MSG_TRUNC).
    ASSERT_TRUE(sender.send(std::string(kDTrackMaxPacketBytes + 1000, ' ')));
    ASSERT_TRUE(sender.send(good));

    RecordingSink sink;
    pollFor(device, sink, 4);
    EXPECT_EQ(sink.malformed, 1);
    EXPECT_EQ(sink.truncated, 2);
    EXPECT_EQ(sink.packets, 1);
    ASSERT_EQ(sink.published.size(), 1u);
    EXPECT_EQ(sink.published[0].sample.frame, 50u);
    for (const std::string& message : sink.messages) {
        EXPECT_NE(message.find("udp://127.0.0.1:"), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(DTrackDevice, ClosedDeviceReportsLostAndReopens) {
    DTrackDevice device({.host = "127.0.0.1", .port = 0});
    RecordingSink sink;
    EXPECT_EQ(device.poll(1ms, sink), PollStatus::Lost);
    EXPECT_EQ(device.boundPort(), 0);
    device.open();
    EXPECT_EQ(device.poll(1ms, sink), PollStatus::Ok);  // nothing arrived: still fine
    device.close();
    EXPECT_EQ(device.boundPort(), 0);
    EXPECT_EQ(device.poll(1ms, sink), PollStatus::Lost);
    device.open();
    EXPECT_GT(device.boundPort(), 0);
}

TEST(DTrackDevice, BusyPortFailsWithOneLineNamingIt) {
    DTrackDevice first({.host = "127.0.0.1", .port = 0});
    first.open();
    DTrackDevice second({.host = "127.0.0.1", .port = first.boundPort()});
    std::string error = thrownMessage([&] { second.open(); });
    const std::string endpoint = "udp://127.0.0.1:" + std::to_string(first.boundPort());
    EXPECT_TRUE(error.starts_with("dtrack " + endpoint + ": bind: ")) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos);

    DTrackDevice nowhere({.host = "not-an-address", .port = 0});
    EXPECT_EQ(thrownMessage([&] { nowhere.open(); }),
              "dtrack udp://not-an-address:0: 'not-an-address' is not an IPv4 address");
}

TEST(DTrackDevice, MadeFromASpec) {
    std::unique_ptr<TrackerDevice> device = makeDTrackDevice(parseTrackerSpec("dtrack:udp://127.0.0.1:0"));
    ASSERT_TRUE(device);
    EXPECT_NO_THROW(device->open());

    const TrackerSpec withOption = parseTrackerSpec("dtrack:udp://:5000?rate=60");
    EXPECT_EQ(thrownMessage([&] { makeDTrackDevice(withOption); }),
              "dtrack:udp://:5000?rate=60: dtrack takes no options, got 'rate'");

    const TrackerSpec tcp = parseTrackerSpec("dtrack:tcp://:5000");
    EXPECT_EQ(thrownMessage([&] { makeDTrackDevice(tcp); }),
              "dtrack:tcp://:5000: 'tcp://:5000' is not udp://[HOST]:PORT");
}

}  // namespace
}  // namespace cw::tracking
