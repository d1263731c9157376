// FrameState: what a cluster's ranks draw from. Its wire format round-trips every field exactly,
// refuses every malformed buffer with one line, and a view made from a decoded state is the
// session's own view.

#include "FrameState.h"
#include "ViewSession.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <cw/core/Error.h>
#include <cw/scene/SceneFile.h>

#include <gtest/gtest.h>

#include "TestScenes.h"

namespace cw::app {
namespace {

FrameState awkwardState() {
    FrameState state;
    state.frame = 0x0123456789abcdefull;
    state.time_s = 1.0 / 3.0;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) state.T_wall_city[c][r] = 0.1 * (4 * c + r) - 0.7;
    state.head.position_wall_m = {-0.1 - 0.2, 1.7, 2.0};
    state.head.R_wall_head = glm::dquat(0.5, -0.5, 0.5, 0.5);
    state.ipd_m = 0.0637;
    state.near_wall_m = 0.05;
    state.stereo = render::StereoMode::QuadBuffer;
    state.loaFrom = 2;
    state.loaTo = 3;
    state.loaBlend = 0.25f;
    state.effects = 0x2aa;
    state.pointedLandmark = 1;
    state.stop = true;
    state.status = "Head tracking lost (1.2 s): holding the last pose";
    state.landmarks = {{{1.5f, -2.25f}, 1.6f, 22.4f, {101.5f, 2997.75f}, 3012.5f}, {{0.0f, 0.0f}, 1.0f, 14.0f, {0.0f, 0.0f}, 9.0f}};
    state.comfort = true;
    state.comfortEyeSeparation_city_m = 0.1 + 0.2;
    state.comfortFocus_city_m = 1.0 / 7.0;
    return state;
}

std::string errorOf(std::span<const std::uint8_t> bytes, std::size_t landmarks) {
    try {
        decodeFrameState(bytes, landmarks);
    } catch (const Error& error) {
        return error.what();
    }
    return "";
}

TEST(FrameState, EveryFieldRoundTripsExactly) {
    const FrameState state = awkwardState();
    const std::vector<std::uint8_t> bytes = encodeFrameState(state);
    EXPECT_EQ(bytes.size(), frameStateBytes(2));
    EXPECT_EQ(decodeFrameState(bytes, 2), state);
    EXPECT_EQ(frameStateHash(decodeFrameState(bytes, 2)), frameStateHash(state));
    FrameState other = state;
    other.head.position_wall_m.z = std::nextafter(2.0, 3.0);  // one bit of one number
    EXPECT_NE(frameStateHash(other), frameStateHash(state));
    for (const auto change : {+[](FrameState& s) { s.comfort = false; },
                              +[](FrameState& s) { s.comfortEyeSeparation_city_m = std::nextafter(s.comfortEyeSeparation_city_m, 1.0); },
                              +[](FrameState& s) { s.comfortFocus_city_m = std::nextafter(s.comfortFocus_city_m, 1.0); }}) {
        FrameState changed = state;
        change(changed);
        EXPECT_NE(frameStateHash(changed), frameStateHash(state)) << "comfort stereo's rig reaches every rank";
        EXPECT_EQ(decodeFrameState(encodeFrameState(changed), 2), changed);
    }
}

TEST(FrameState, TheSeedsTenLandmarksFitInAKibibyte) { EXPECT_LT(frameStateBytes(10), 1024u); }

TEST(FrameState, ALongStatusIsCutNotOverrun) {
    FrameState state = awkwardState();
    state.status = std::string(500, 'x');
    const FrameState decoded = decodeFrameState(encodeFrameState(state), 2);
    EXPECT_EQ(decoded.status, std::string(FrameState::kStatusBytes - 1, 'x'));
}

TEST(FrameState, MalformedBuffersAreOneLineErrors) {
    const std::vector<std::uint8_t> good = encodeFrameState(awkwardState());
    const auto withByte = [&](std::size_t at, std::uint8_t value) {
        std::vector<std::uint8_t> bytes = good;
        bytes[at] = value;
        return bytes;
    };
    std::vector<std::uint8_t> nan = good;
    const double quiet = std::numeric_limits<double>::quiet_NaN();
    std::memcpy(nan.data() + 12, &quiet, 8);  // time_s
    std::vector<std::uint8_t> noFocus = good;
    std::memset(noFocus.data() + 383, 0, 8);  // the comfort focus
    std::vector<std::uint8_t> unterminated = good;
    std::memset(unterminated.data() + 246, 'x', FrameState::kStatusBytes);
    const std::vector<std::pair<std::vector<std::uint8_t>, std::string>> cases = {
        {std::vector<std::uint8_t>(good.begin(), good.end() - 1), "frame state: 446 bytes, expected 391 or 447 (2 dynamic landmarks)"},
        {withByte(0, 'X'), "frame state: not a citywall frame state (bad magic)"},
        {nan, "frame state: a non-finite number at byte 12"},
        {withByte(220, 9), "frame state: unknown stereo mode 9"},
        {withByte(221, 2), "frame state: the stop flag is 2"},
        {unterminated, "frame state: the status text has no terminator"},
        {withByte(374, 2), "frame state: the comfort flag is 2"},
        {noFocus, "frame state: comfort stereo with focus 0.000000 m and eye separation 0.300000 m"},
    };
    for (const auto& [bytes, expected] : cases) {
        const std::string message = errorOf(bytes, 2);
        EXPECT_EQ(message, expected);
    }
    EXPECT_EQ(errorOf(good, 3), "frame state: 447 bytes, expected 391 or 475 (3 dynamic landmarks)");
}

TEST(FrameState, AViewFromTheDecodedStateIsTheSessionsOwn) {
    scene::SceneData data;
    data.loas.push_back({1, 1, 0, 0, 0, 1, 0, 0.0f});
    test::addBox(data, 1, scene::SceneKind::Landmark, scene::loaBit(1), {-10, 2990, 0}, {10, 3010, 120},
                 scene::kVertexLandmark | scene::kVertexDynamicLandmark);
    data.dynamicLandmarks.push_back({1u, {0.0f, 3000.0f, 0.0f}, 120.0f, 14.0f, 500.0f, 6000.0f, 1u, 0u, {}});
    data.dynamicLandmarkLabels.push_back("Funkturm");
    const scene::SceneFile scene = scene::SceneFile::fromBytes(scene::encodeScene(data), "test");
    ViewSettings settings;
    settings.fixedLoa = 1;
    settings.stereo = render::StereoMode::SideBySide;
    ViewSession session(scene, settings, [](double, double) { return 0.0; });
    session.jumpTo({.position_city_m = {0.0, 0.0, 30.0}, .yaw_rad = 0.0, .pitch_rad = 0.0});
    session.advance({}, 0.5);

    const FrameState sent = session.frameState(7, 0.5, 0x3ff, "status");
    const FrameState received = decodeFrameState(encodeFrameState(sent), scene.dynamicLandmarks().size());
    const std::vector<render::LandmarkInstance> instances = landmarkInstancesOf(received, scene.dynamicLandmarks());
    const render::FrameView theirs = frameViewOf(received, session.screens()[0], 0, instances, session.landmarkLabels());
    const render::FrameView ours = session.frameView(0);
    ASSERT_EQ(theirs.eyes.size(), ours.eyes.size());
    for (std::size_t e = 0; e < ours.eyes.size(); ++e) {
        EXPECT_EQ(theirs.eyes[e].eye_wall_m, ours.eyes[e].eye_wall_m);
        EXPECT_EQ(theirs.eyes[e].projection, ours.eyes[e].projection);
    }
    EXPECT_EQ(theirs.T_wall_city, ours.T_wall_city);
    ASSERT_EQ(theirs.landmarks.size(), 1u);
    EXPECT_GT(theirs.landmarks[0].scale, 1.0f);
    EXPECT_EQ(std::memcmp(theirs.landmarks.data(), ours.landmarks.data(), sizeof(render::LandmarkInstance)), 0);
    EXPECT_EQ(theirs.statusText, "status");
}

TEST(FrameState, AComfortRigReachesTheViewOnlyInStereo) {
    // Comfort on: the eyes are the rig's separation apart (city metres times the navigation's
    // scale) and the screen is moved to the focus; off, the physical eyes of today, bit for bit.
    FrameState state;
    state.T_wall_city = glm::dmat4(0.5);
    state.T_wall_city[3][3] = 1.0;  // a uniform scale of 0.5
    state.head = render::desktopHead();
    state.ipd_m = 0.064;
    state.stereo = render::StereoMode::SideBySide;
    const render::Screen screen = render::desktopScreen(1280, 720);
    const auto eyesOf = [&](const FrameState& s) { return frameViewOf(s, screen, 0, {}, {}).eyes; };
    const std::vector<render::EyeView> physical = eyesOf(state);
    const std::vector<render::EyeView> today = render::stereoViews(screen, state.head, 0.064, state.stereo, 0.05, 0.05 * 1e6);
    ASSERT_EQ(physical.size(), 2u);
    for (std::size_t e = 0; e < 2; ++e) {
        EXPECT_EQ(physical[e].projection, today[e].projection);
        EXPECT_EQ(physical[e].T_eye_wall, today[e].T_eye_wall);
    }
    FrameState comfort = state;
    comfort.comfort = true;
    comfort.comfortEyeSeparation_city_m = 3.0;
    comfort.comfortFocus_city_m = 80.0;
    const std::vector<render::EyeView> converged = eyesOf(comfort);
    ASSERT_EQ(converged.size(), 2u);
    EXPECT_NEAR(glm::distance(converged[0].eye_wall_m, converged[1].eye_wall_m), 1.5, 1e-12);
    EXPECT_NEAR(converged[1].frustum.eyeToScreen_m, 40.0, 1e-9);
    comfort.stereo = render::StereoMode::Mono;
    state.stereo = render::StereoMode::Mono;
    EXPECT_EQ(eyesOf(comfort)[0].projection, eyesOf(state)[0].projection) << "one eye has no disparity to keep";
}

}  // namespace
}  // namespace cw::app
