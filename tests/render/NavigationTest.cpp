#include <cw/render/Navigation.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <cw/render/StereoViews.h>

#include "ThrownError.h"

namespace {

using namespace cw::render;
using cw::test::thrownMessage;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

const GroundHeight kFlat = [](double, double) { return 0.0; };
const GroundHeight kSlope = [](double x_m, double y_m) { return 3.0 + 0.1 * x_m - 0.05 * y_m; };

CameraPose poseAt(const glm::dvec3& position_city_m, double yaw_deg = 0.0, double pitch_deg = 0.0) {
    CameraPose pose;
    pose.position_city_m = position_city_m;
    pose.yaw_rad = yaw_deg * kDeg;
    pose.pitch_rad = pitch_deg * kDeg;
    return pose;
}

void run(Navigator& navigator, const NavigationInput& input, double duration_s, int steps, const GroundHeight& ground) {
    for (int i = 0; i < steps; ++i) navigator.update(input, duration_s / steps, ground);
}

glm::dvec3 transformPoint(const glm::dmat4& T, const glm::dvec3& p) { return glm::dvec3(T * glm::dvec4(p, 1.0)); }

void expectNear(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

glm::dvec3 toNdc(const EyeView& view, const glm::dmat4& T_wall_city, const glm::dvec3& p_city_m) {
    const glm::dvec4 clip = view.projection * viewOfCity(view, T_wall_city) * glm::dvec4(p_city_m, 1.0);
    EXPECT_GT(clip.w, 0.0) << "point behind the eye";
    return glm::dvec3(clip) / clip.w;
}

TEST(Navigator, LevelFlightIsFrameRateIndependent) {
    NavigationInput input;
    input.forward = 1.0;
    input.right = 0.4;
    Navigator once, twice;
    once.setPose(poseAt({10.0, 20.0, 100.0}, 30.0));
    twice.setPose(poseAt({10.0, 20.0, 100.0}, 30.0));
    once.update(input, 1.0 / 30.0, kFlat);
    run(twice, input, 1.0 / 30.0, 2, kFlat);
    expectNear(once.pose().position_city_m, twice.pose().position_city_m, 1e-9);
    expectNear(once.velocity_city_mps(), twice.velocity_city_mps(), 1e-9);
    EXPECT_GT(glm::length(once.pose().position_city_m - glm::dvec3(10.0, 20.0, 100.0)), 0.1);  // it moved

    // A whole second at 30, 60 and 144 Hz, with the input released half-way.
    Navigator at30, at60, at144;
    for (Navigator* navigator : {&at30, &at60, &at144}) navigator->setPose(poseAt({0.0, 0.0, 100.0}, -60.0));
    run(at30, input, 0.5, 15, kFlat);
    run(at60, input, 0.5, 30, kFlat);
    run(at144, input, 0.5, 72, kFlat);
    run(at30, NavigationInput{}, 0.5, 15, kFlat);
    run(at60, NavigationInput{}, 0.5, 30, kFlat);
    run(at144, NavigationInput{}, 0.5, 72, kFlat);
    expectNear(at30.pose().position_city_m, at60.pose().position_city_m, 1e-8);
    expectNear(at144.pose().position_city_m, at60.pose().position_city_m, 1e-8);
    expectNear(at30.velocity_city_mps(), at144.velocity_city_mps(), 1e-8);
}

TEST(Navigator, ClimbingIsFrameRateIndependentWithinTolerance) {
    // The fly speed grows with height, so the target velocity changes within a frame: no longer
    // exact, but the error stays far below what one could see.
    NavigationInput input;
    input.up = 1.0;
    input.forward = 0.5;
    Navigator once, twice;
    once.setPose(poseAt({0.0, 0.0, 200.0}));
    twice.setPose(poseAt({0.0, 0.0, 200.0}));
    once.update(input, 1.0 / 30.0, kFlat);
    run(twice, input, 1.0 / 30.0, 2, kFlat);
    const double moved_m = glm::length(once.pose().position_city_m - glm::dvec3(0.0, 0.0, 200.0));
    EXPECT_GT(moved_m, 0.1);
    EXPECT_LT(glm::distance(once.pose().position_city_m, twice.pose().position_city_m), 0.01 * moved_m);

    Navigator at30, at60;
    at30.setPose(poseAt({0.0, 0.0, 200.0}));
    at60.setPose(poseAt({0.0, 0.0, 200.0}));
    run(at30, input, 2.0, 60, kFlat);
    run(at60, input, 2.0, 120, kFlat);
    const double climbed_m = at60.pose().position_city_m.z - 200.0;
    EXPECT_GT(climbed_m, 100.0);
    EXPECT_NEAR(at30.pose().position_city_m.z - 200.0, climbed_m, 0.01 * climbed_m);
}

TEST(Navigator, FlySpeedGrowsWithHeight) {
    NavigationInput input;
    input.forward = 1.0;
    for (const double height_m : {2.0, 10.0, 1000.0}) {
        Navigator navigator;
        navigator.setPose(poseAt({0.0, 0.0, height_m}, 45.0));
        run(navigator, input, 3.0, 180, kFlat);  // 15 time constants: at the target speed
        const double expected_mps = std::max(5.0, 0.5 * height_m);
        EXPECT_NEAR(glm::length(navigator.velocity_city_mps()), expected_mps, 1e-6 * expected_mps) << height_m;
        EXPECT_NEAR(navigator.pose().position_city_m.z, height_m, 1e-9);  // level: pitch 0
    }
    Navigator boosted;
    boosted.setPose(poseAt({0.0, 0.0, 1000.0}));
    input.boost = true;
    run(boosted, input, 3.0, 180, kFlat);
    EXPECT_NEAR(glm::length(boosted.velocity_city_mps()), 4.0 * 500.0, 1e-2);
}

TEST(Navigator, FlyForwardFollowsYawAndPitch) {
    // Yaw 90 degrees looks east, pitch -30 looks down: forward flight goes east and down.
    Navigator navigator;
    navigator.setPose(poseAt({0.0, 0.0, 500.0}, 90.0, -30.0));
    NavigationInput input;
    input.forward = 1.0;
    run(navigator, input, 0.5, 30, kFlat);
    const glm::dvec3 moved = navigator.pose().position_city_m - glm::dvec3(0.0, 0.0, 500.0);
    EXPECT_GT(moved.x, 1.0);
    EXPECT_NEAR(moved.y, 0.0, 1e-9);
    EXPECT_NEAR(moved.z / moved.x, std::tan(-30.0 * kDeg), 1e-9);  // the speed changes, the direction does not
}

TEST(Navigator, FlyStopsAboveTheGround) {
    Navigator navigator;
    navigator.setPose(poseAt({0.0, 0.0, 10.0}));
    NavigationInput input;
    input.up = -1.0;
    run(navigator, input, 5.0, 300, kSlope);
    EXPECT_NEAR(navigator.pose().position_city_m.z, kSlope(0.0, 0.0) + navigator.settings().flyMinClearance_m, 1e-9);
    EXPECT_NEAR(navigator.heightAboveGround_m(kSlope), 0.5, 1e-9);
}

TEST(Navigator, WalkKeepsEyeHeightOverSlopedGround) {
    Navigator navigator;
    navigator.setPose(poseAt({0.0, 0.0, 50.0}, 30.0, -60.0));
    navigator.setMode(NavigationMode::Walk, kSlope);
    EXPECT_NEAR(navigator.pose().position_city_m.z, kSlope(0.0, 0.0) + kWalkEyeHeight_m, 1e-12);
    NavigationInput input;
    input.forward = 1.0;
    input.right = -0.3;
    const double dts_s[] = {1.0 / 60.0, 1.0 / 30.0, 1.0 / 144.0, 0.05};
    for (int i = 0; i < 400; ++i) {
        navigator.update(input, dts_s[i % 4], kSlope);
        const glm::dvec3 p = navigator.pose().position_city_m;
        ASSERT_NEAR(p.z - kSlope(p.x, p.y), kWalkEyeHeight_m, 1e-9) << "frame " << i;
    }
    // Walking speed, horizontal, and the downward pitch neither slows nor tilts it.
    const glm::dvec3 v = navigator.velocity_city_mps();
    EXPECT_EQ(v.z, 0.0);
    EXPECT_NEAR(glm::length(glm::dvec2(v)), navigator.settings().walkSpeed_mps, 1e-6);
    EXPECT_GT(glm::length(glm::dvec2(navigator.pose().position_city_m)), 10.0);
    EXPECT_NEAR(navigator.pose().pitch_rad, -60.0 * kDeg, 1e-12);

    input.boost = true;
    run(navigator, input, 3.0, 180, kSlope);
    EXPECT_NEAR(glm::length(glm::dvec2(navigator.velocity_city_mps())), navigator.settings().jogSpeed_mps, 1e-5);
}

TEST(Navigator, WalkIgnoresUpAndPitchForMotion) {
    Navigator level, pitched;
    level.setPose(poseAt({0.0, 0.0, 0.0}, -45.0, 0.0));
    pitched.setPose(poseAt({0.0, 0.0, 0.0}, -45.0, 80.0));
    level.setMode(NavigationMode::Walk, kFlat);
    pitched.setMode(NavigationMode::Walk, kFlat);
    NavigationInput input;
    input.forward = 1.0;
    input.up = 1.0;
    run(level, input, 1.0, 60, kFlat);
    run(pitched, input, 1.0, 60, kFlat);
    expectNear(level.pose().position_city_m, pitched.pose().position_city_m, 1e-12);
    EXPECT_NEAR(level.pose().position_city_m.z, kWalkEyeHeight_m, 1e-12);
    EXPECT_LT(level.pose().position_city_m.x, -0.1);  // yaw -45: north-west
    EXPECT_GT(level.pose().position_city_m.y, 0.1);
}

TEST(Navigator, TWallCityPutsCameraOnHeadAndViewAlongMinusZ) {
    Navigator navigator;
    const CameraPose pose = poseAt({120.0, -340.0, 80.0}, 30.0, -20.0);
    navigator.setPose(pose);
    const HeadPose head = desktopHead();
    const glm::dmat4 T_wall_city = navigator.T_wall_city(head);
    EXPECT_NEAR(uniformScale(T_wall_city), 1.0, 1e-12);

    expectNear(transformPoint(T_wall_city, pose.position_city_m), head.position_wall_m, 1e-9);
    const glm::dvec3 ahead_city_m = pose.position_city_m + 100.0 * viewDirection_city(pose.yaw_rad, pose.pitch_rad);
    expectNear(transformPoint(T_wall_city, ahead_city_m), head.position_wall_m + glm::dvec3(0.0, 0.0, -100.0), 1e-9);

    const Screen screen = desktopScreen(1920, 1080);
    const EyeView mono = offAxisView(screen, head.position_wall_m, 0.05, 5000.0);
    const glm::dvec3 ndc = toNdc(mono, T_wall_city, ahead_city_m);
    EXPECT_NEAR(ndc.x, 0.0, 1e-9);
    EXPECT_NEAR(ndc.y, 0.0, 1e-9);

    // Stereo: the point lies between the eyes' images, symmetric about the centre.
    const std::vector<EyeView> eyes = stereoViews(screen, head, kDefaultIpd_m, StereoMode::SideBySide, 0.05, 5000.0);
    const glm::dvec3 left = toNdc(eyes[0], T_wall_city, ahead_city_m);
    const glm::dvec3 right = toNdc(eyes[1], T_wall_city, ahead_city_m);
    EXPECT_NEAR(left.x, -right.x, 1e-9);
    EXPECT_LT(left.x, right.x);  // a point behind the screen: uncrossed disparity, left image to the left
    EXPECT_NEAR(left.y, 0.0, 1e-9);
}

TEST(Navigator, YawNinetyLooksEastWithSouthToTheRight) {
    Navigator navigator;
    navigator.setPose(poseAt({0.0, 0.0, 10.0}, 90.0, 0.0));
    const HeadPose head = desktopHead();
    const glm::dmat4 T_wall_city = navigator.T_wall_city(head);
    // East is straight ahead (-z), south to the right (+x), city up is wall up (+y).
    expectNear(transformPoint(T_wall_city, {50.0, 0.0, 10.0}), head.position_wall_m + glm::dvec3(0.0, 0.0, -50.0), 1e-9);
    expectNear(transformPoint(T_wall_city, {0.0, -5.0, 10.0}), head.position_wall_m + glm::dvec3(5.0, 0.0, 0.0), 1e-9);
    expectNear(transformPoint(T_wall_city, {0.0, 0.0, 12.0}), head.position_wall_m + glm::dvec3(0.0, 2.0, 0.0), 1e-9);

    const EyeView mono = offAxisView(desktopScreen(1920, 1080), head.position_wall_m, 0.05, 5000.0);
    EXPECT_GT(toNdc(mono, T_wall_city, {100.0, -10.0, 10.0}).x, 0.1);  // south-east: right of centre
    EXPECT_LT(toNdc(mono, T_wall_city, {100.0, 10.0, 10.0}).x, -0.1);  // north-east: left
}

TEST(Navigator, TWallCityFollowsARotatedOrigin) {
    // A head-tracking origin facing the wall's -x (turned 90 degrees left about wall y).
    HeadPose origin;
    origin.position_wall_m = {1.0, 1.7, -2.0};
    origin.R_wall_head = glm::angleAxis(kPi / 2.0, glm::dvec3(0.0, 1.0, 0.0));
    Navigator navigator;
    const CameraPose pose = poseAt({5.0, 6.0, 7.0}, -120.0, 10.0);
    navigator.setPose(pose);
    const glm::dmat4 T_wall_city = navigator.T_wall_city(origin);
    const glm::dvec3 minusZ = origin.R_wall_head * glm::dvec3(0.0, 0.0, -1.0);
    EXPECT_NEAR(minusZ.x, -1.0, 1e-12);
    expectNear(transformPoint(T_wall_city, pose.position_city_m), origin.position_wall_m, 1e-9);
    expectNear(transformPoint(T_wall_city, pose.position_city_m + 3.0 * viewDirection_city(pose.yaw_rad, pose.pitch_rad)),
               origin.position_wall_m + 3.0 * minusZ, 1e-9);
}

TEST(Navigator, GiantScalesTheCityAndKeepsThePointUnderTheUser) {
    Navigator navigator;
    navigator.setPose(poseAt({200.0, 100.0, 30.0}, 10.0, 0.0));
    navigator.setMode(NavigationMode::Giant, kSlope);
    EXPECT_NEAR(navigator.giantFactor(), 100.0, 1e-9);
    EXPECT_NEAR(navigator.worldScale(), 0.01, 1e-12);
    EXPECT_NEAR(navigator.pose().pitch_rad, navigator.settings().giantPitch_rad, 1e-12);
    EXPECT_NEAR(navigator.pose().position_city_m.x, 200.0, 1e-12);
    EXPECT_NEAR(navigator.pose().position_city_m.y, 100.0, 1e-12);
    EXPECT_NEAR(navigator.pose().position_city_m.z, kSlope(200.0, 100.0) + 100.0 * kWalkEyeHeight_m, 1e-9);
    EXPECT_NEAR(navigator.eyeSeparation_city_m(0.064), 6.4, 1e-9);
    EXPECT_NEAR(navigator.nearPlane_city_m(0.05), 5.0, 1e-9);

    const HeadPose head = desktopHead();
    const glm::dvec3 under_city_m(200.0, 100.0, kSlope(200.0, 100.0));
    const glm::dvec3 under_wall_m = transformPoint(navigator.T_wall_city(head), under_city_m);
    EXPECT_NEAR(glm::distance(under_wall_m, head.position_wall_m), kWalkEyeHeight_m, 1e-9);  // physical eye height

    NavigationInput zoom;
    zoom.zoomInSteps = 2.0;  // G / 1.25^2 = 64
    double previousG = navigator.giantFactor();
    for (int i = 0; i < 120; ++i) {
        const glm::dmat4 before = navigator.T_wall_city(head);
        navigator.update(i == 0 ? zoom : NavigationInput{}, 1.0 / 60.0, kSlope);
        const double G = navigator.giantFactor();
        ASSERT_LE(G, previousG + 1e-12) << "zoom in shrinks G monotonically";
        const glm::dmat4 after = navigator.T_wall_city(head);
        ASSERT_NEAR(uniformScale(after), 1.0 / G, 1e-12);
        expectNear(transformPoint(after, under_city_m), under_wall_m, 1e-9);
        // The same as scaling the previous frame's transform about the point under the user.
        const glm::dmat4 expected = scaledAbout(before, under_wall_m, previousG / G);
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) ASSERT_NEAR(after[c][r], expected[c][r], 1e-9) << c << "," << r;
        previousG = G;
    }
    EXPECT_NEAR(navigator.giantFactor(), 64.0, 1e-3);  // 13 time constants later
    EXPECT_LT(navigator.giantFactor(), 100.0);

    // Zooming out a lot stops at kMaxGiantFactor; zooming in at kMinGiantFactor.
    zoom.zoomInSteps = -100.0;
    navigator.update(zoom, 1.0 / 60.0, kSlope);
    run(navigator, NavigationInput{}, 5.0, 300, kSlope);
    EXPECT_NEAR(navigator.giantFactor(), kMaxGiantFactor, 1e-6);
    zoom.zoomInSteps = 200.0;
    navigator.update(zoom, 1.0 / 60.0, kSlope);
    run(navigator, NavigationInput{}, 5.0, 300, kSlope);
    EXPECT_NEAR(navigator.giantFactor(), kMinGiantFactor, 1e-9);
}

TEST(Navigator, GiantSpeedScalesWithG) {
    Navigator navigator;
    navigator.setGiantFactor(250.0);
    navigator.setMode(NavigationMode::Giant, kFlat);
    NavigationInput input;
    input.forward = 1.0;
    run(navigator, input, 3.0, 180, kFlat);
    const glm::dvec3 v = navigator.velocity_city_mps();
    EXPECT_EQ(v.z, 0.0);
    EXPECT_NEAR(glm::length(v), 250.0 * navigator.settings().giantWalkSpeed_mps, 1e-3);
    EXPECT_NEAR(navigator.pose().position_city_m.z, 250.0 * kWalkEyeHeight_m, 1e-9);

    // A view direction in giant mode still maps to the head's -z, shortened by 1 / G.
    const CameraPose pose = navigator.pose();
    const glm::dmat4 T_wall_city = navigator.T_wall_city(desktopHead());
    expectNear(transformPoint(T_wall_city, pose.position_city_m + 100.0 * viewDirection_city(pose.yaw_rad, pose.pitch_rad)),
               desktopHead().position_wall_m + glm::dvec3(0.0, 0.0, -100.0 / 250.0), 1e-9);
}

TEST(Navigator, ModeSwitchesKeepTheViewedPlace) {
    Navigator navigator;
    navigator.setGiantFactor(50.0);
    navigator.setPose(poseAt({10.0, 20.0, 300.0}, 45.0, -10.0));
    EXPECT_EQ(navigator.worldScale(), 1.0);  // fly: G is kept for giant mode only
    navigator.setMode(NavigationMode::Giant, kFlat);
    EXPECT_NEAR(navigator.giantFactor(), 50.0, 1e-9);
    const CameraPose giant = navigator.pose();
    navigator.setMode(NavigationMode::Fly, kFlat);
    EXPECT_EQ(navigator.worldScale(), 1.0);
    expectNear(navigator.pose().position_city_m, giant.position_city_m, 0.0);
    EXPECT_EQ(navigator.pose().pitch_rad, giant.pitch_rad);
    navigator.setMode(NavigationMode::Walk, kSlope);
    expectNear(navigator.pose().position_city_m, {10.0, 20.0, kSlope(10.0, 20.0) + kWalkEyeHeight_m}, 1e-12);
    EXPECT_NEAR(navigator.pose().yaw_rad, 45.0 * kDeg, 1e-12);
    EXPECT_EQ(navigator.mode(), NavigationMode::Walk);
}

TEST(Navigator, PitchIsClamped) {
    Navigator navigator;
    NavigationInput look;
    look.pitchDelta_rad = 3.0;
    navigator.update(look, 1.0 / 60.0, kFlat);
    EXPECT_DOUBLE_EQ(navigator.pose().pitch_rad, kMaxPitch_rad);
    look.pitchDelta_rad = 0.0;
    look.pitchRate_radps = -100.0;
    navigator.update(look, 1.0, kFlat);
    EXPECT_DOUBLE_EQ(navigator.pose().pitch_rad, -kMaxPitch_rad);
    EXPECT_NEAR(kMaxPitch_rad, 89.0 * kDeg, 1e-15);

    navigator.setPose(poseAt({0.0, 0.0, 0.0}, 0.0, 120.0));
    EXPECT_DOUBLE_EQ(navigator.pose().pitch_rad, kMaxPitch_rad);

    // Yaw wraps into (-pi, pi]; mouse deltas apply even on a zero-length frame.
    NavigationInput turn;
    turn.yawDelta_rad = 200.0 * kDeg;
    navigator.update(turn, 0.0, kFlat);
    EXPECT_NEAR(navigator.pose().yaw_rad, -160.0 * kDeg, 1e-12);
}

TEST(Navigator, NonFiniteInputIsIgnored) {
    Navigator navigator;
    navigator.setPose(poseAt({1.0, 2.0, 50.0}));
    NavigationInput input;
    input.forward = std::nan("");
    input.yawDelta_rad = std::numeric_limits<double>::infinity();
    navigator.update(input, 1.0 / 60.0, kFlat);
    navigator.update(NavigationInput{}, std::nan(""), kFlat);
    expectNear(navigator.pose().position_city_m, {1.0, 2.0, 50.0}, 0.0);
    EXPECT_EQ(navigator.pose().yaw_rad, 0.0);
}

TEST(ParseCameraPose, ReadsDegreesIntoRadians) {
    const CameraPose pose = parseCameraPose("10,-20.5,30,90,-15");
    expectNear(pose.position_city_m, {10.0, -20.5, 30.0}, 0.0);
    EXPECT_NEAR(pose.yaw_rad, kPi / 2.0, 1e-15);
    EXPECT_NEAR(pose.pitch_rad, -15.0 * kDeg, 1e-15);

    const CameraPose spaced = parseCameraPose(" 1 , 2,3e2 ,270, 89");
    expectNear(spaced.position_city_m, {1.0, 2.0, 300.0}, 0.0);
    EXPECT_NEAR(spaced.yaw_rad, -kPi / 2.0, 1e-12);  // 270 = -90 degrees
    EXPECT_NEAR(spaced.pitch_rad, kMaxPitch_rad, 1e-15);
}

TEST(ParseCameraPose, RejectsBadInputNamingTheValue) {
    struct Case {
        const char* text;
        const char* expected;
    };
    const Case cases[] = {
        {"1,2,3,4", "4 values"},
        {"", "x ''"},
        {"1,2,3,4,5,6", "more than five"},
        {"1,2,abc,4,5", "z 'abc'"},
        {"1,2,3,nan,5", "yaw 'nan'"},
        {"1,2,3,4,", "pitch ''"},
        {"1,2x,3,4,5", "y '2x'"},
        {"1,2,3,4,95", "pitch 95"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const std::string error = thrownMessage([&] { parseCameraPose(c.text); });
        EXPECT_NE(error.find(c.expected), std::string::npos) << c.text << " -> " << error;
        EXPECT_EQ(error.find('\n'), std::string::npos);
    }
}

TEST(NavigationMode, ParsesAndPrintsNames) {
    for (const NavigationMode mode : {NavigationMode::Fly, NavigationMode::Walk, NavigationMode::Giant}) {
        EXPECT_EQ(parseNavigationMode(toString(mode)), mode);
    }
    EXPECT_EQ(toString(NavigationMode::Giant), "giant");
    const std::string error = thrownMessage([] { parseNavigationMode("swim"); });
    EXPECT_NE(error.find("'swim'"), std::string::npos) << error;
    EXPECT_NE(error.find("fly walk giant"), std::string::npos) << error;
}

}  // namespace
