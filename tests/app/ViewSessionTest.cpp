// ViewSession without GL: what the frame view hands the renderer at LOA 0 and at an abstract LOA.

#include "ViewSession.h"

#include <cw/scene/SceneFile.h>

#include <cmath>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "TestScenes.h"

namespace cw::app {
namespace {

// LOA 0 and LOA 1, and one dynamic landmark 3 km north of the camera: far enough to be enlarged.
scene::SceneData sceneWithALandmark() {
    scene::SceneData data;
    data.loas.push_back({0, 0, 0, 0, 0, 0, 0, 0.0f});
    data.loas.push_back({1, 1, 0, 0, 0, 1, 0, 0.0f});
    test::addBox(data, 1, scene::SceneKind::Building, scene::loaBit(0), {-10, 2990, 0}, {10, 3010, 120});
    test::addBox(data, 1, scene::SceneKind::Landmark, scene::loaBit(1), {-10, 2990, 0}, {10, 3010, 120},
                 scene::kVertexLandmark | scene::kVertexDynamicLandmark);
    data.dynamicLandmarks.push_back({1u, {0.0f, 3000.0f, 0.0f}, 120.0f, 14.0f, 500.0f, 6000.0f, 1u, 0u, {}});
    data.dynamicLandmarkLabels.push_back("Funkturm (height 120 m)");
    return data;
}

std::size_t enlarged(const render::FrameView& view) {
    std::size_t count = 0;
    for (const render::LandmarkInstance& landmark : view.landmarks) count += landmark.scale > 1.0f;
    return count;
}

// At a fixed LOA, 30 m above the origin, looking north at the landmark.
ViewSession sessionAtTheOrigin(const scene::SceneFile& scene, std::uint32_t level) {
    ViewSettings settings;
    settings.fixedLoa = level;
    ViewSession session(scene, settings, [](double, double) { return 0.0; });
    session.jumpTo({.position_city_m = {0.0, 0.0, 30.0}, .yaw_rad = 0.0, .pitch_rad = 0.0});
    return session;
}

TEST(ViewSession, NothingIsExaggeratedInTheCityAsItIs) {
    const scene::SceneFile scene = test::sceneFileOf(sceneWithALandmark());
    for (const std::uint32_t level : {0u, 1u}) {
        ViewSession session = sessionAtTheOrigin(scene, level);
        const render::FrameView view = session.advance(render::NavigationInput{}, 1.0 / 60.0);
        EXPECT_EQ(view.loaTo, level);
        if (level == 0) {
            EXPECT_TRUE(view.landmarks.empty());  // no scale, no clip zone cutting LOA 0's buildings
            EXPECT_EQ(view.legendMaxScale, 1.0);
        } else {
            EXPECT_EQ(enlarged(view), 1u);
            EXPECT_GT(view.legendMaxScale, 1.0);
        }
    }
}

TEST(ViewSession, TheLegendNamesTheDynamicLandmarkUnderThePointer) {
    const scene::SceneFile scene = test::sceneFileOf(sceneWithALandmark());
    for (const std::uint32_t level : {0u, 1u}) {
        ViewSession session = sessionAtTheOrigin(scene, level);
        EXPECT_TRUE(session.advance(render::NavigationInput{}, 1.0 / 60.0).pointedLandmark.empty()) << "no pointer";
        // The screen's centre looks straight north, at the landmark 3 km ahead.
        session.setPointer(glm::dvec2(0.5, 0.5));
        EXPECT_EQ(session.landmarkAt({0.5, 0.5}), std::optional<std::size_t>(0));
        EXPECT_EQ(session.advance(render::NavigationInput{}, 1.0 / 60.0).pointedLandmark, "Funkturm (height 120 m)") << level;
        // The sky above it, and the ground beside it.
        session.setPointer(glm::dvec2(0.5, 0.95));
        EXPECT_TRUE(session.advance(render::NavigationInput{}, 1.0 / 60.0).pointedLandmark.empty()) << level;
        session.setPointer(glm::dvec2(0.1, 0.5));
        EXPECT_TRUE(session.advance(render::NavigationInput{}, 1.0 / 60.0).pointedLandmark.empty()) << level;
        session.setPointer(std::nullopt);
        EXPECT_TRUE(session.advance(render::NavigationInput{}, 1.0 / 60.0).pointedLandmark.empty()) << level;
    }
}

/// A depth image `distance_wall_m` away everywhere but a band of sky along the top, drawn with a
/// 5 cm near plane (the viewer's).
render::DepthImage flatDepth(double distance_wall_m, double nearest_wall_m) {
    render::DepthImage depth;
    depth.eye = render::Eye::Right;
    depth.width_px = 60;
    depth.height_px = 30;
    depth.near_m = 0.05;
    depth.depth.assign(60 * 30, static_cast<float>(0.05 / distance_wall_m));
    for (int x = 0; x < 60; ++x) depth.depth[static_cast<std::size_t>(29 * 60 + x)] = 0.0f;  // the sky
    depth.depth[0] = static_cast<float>(0.05 / nearest_wall_m);                               // a lamp post, lower left
    return depth;
}

TEST(ViewSession, AWallWithoutComfortGetsThePhysicalEyesBitForBit) {
    // What head-tracked walls draw today: stereoViews() of each screen from the head, the eyes
    // ipd_m apart, whatever depth the frames show.
    const scene::SceneFile scene = test::sceneFileOf(sceneWithALandmark());
    ViewSettings settings;
    settings.stereo = render::StereoMode::SideBySide;
    settings.fixedLoa = 1;
    ViewSession session(scene, settings, [](double, double) { return 0.0; });
    const std::vector<render::Screen> screens = {{"front", {-1.5, 0.0, -1.5}, {1.5, 0.0, -1.5}, {-1.5, 2.4, -1.5}},
                                                 {"left", {-1.5, 0.0, 1.5}, {-1.5, 0.0, -1.5}, {-1.5, 2.4, 1.5}}};
    const render::HeadPose head{{0.2, 1.7, 0.3}, glm::angleAxis(0.3, glm::dvec3(0.0, 1.0, 0.0))};
    session.setWall(screens, {{0.0, 1.7, 0.0}, {1.0, 0.0, 0.0, 0.0}});
    session.jumpTo({.position_city_m = {0.0, 0.0, 30.0}, .yaw_rad = 0.0, .pitch_rad = -0.2});
    session.setHead(head);
    for (int frame = 0; frame < 5; ++frame) {
        session.measureDepth(flatDepth(40.0 + frame, 3.0));
        session.advance({}, 1.0 / 30.0);
        EXPECT_FALSE(session.frameState(0, 0.0).comfort);
        for (std::size_t i = 0; i < screens.size(); ++i) {
            const std::vector<render::EyeView> today = render::stereoViews(screens[i], head, settings.ipd_m, settings.stereo, 0.05, 0.05 * 1e6);
            const render::FrameView view = session.frameView(i);
            ASSERT_EQ(view.eyes.size(), today.size());
            for (std::size_t e = 0; e < today.size(); ++e) {
                EXPECT_EQ(view.eyes[e].projection, today[e].projection);
                EXPECT_EQ(view.eyes[e].T_eye_wall, today[e].T_eye_wall);
                EXPECT_EQ(view.eyes[e].eye_wall_m, today[e].eye_wall_m);
            }
        }
    }
}

TEST(ViewSession, ComfortStereoTakesItsFocusFromTheMeasuredDepthAndEasesIt) {
    const scene::SceneFile scene = test::sceneFileOf(sceneWithALandmark());
    ViewSettings settings;
    settings.stereo = render::StereoMode::SideBySide;
    settings.fixedLoa = 1;
    settings.comfort = true;
    ViewSession session(scene, settings, [](double, double) { return 0.0; });
    session.setScreen(render::desktopScreen(1280, 720), render::desktopHead());
    session.jumpTo({.position_city_m = {0.0, 0.0, 30.0}, .yaw_rad = 0.0, .pitch_rad = -0.5});
    EXPECT_FALSE(session.comfortStereo().measured()) << "a guess until a frame's depth arrives";
    EXPECT_GT(session.frameState(0, 0.0).comfortEyeSeparation_city_m, 0.0);

    session.measureDepth(flatDepth(120.0, 30.0));
    session.advance({}, 0.0);
    const FrameState first = session.frameState(1, 0.0);
    EXPECT_TRUE(first.comfort);
    EXPECT_NEAR(first.comfortFocus_city_m, 120.0, 1e-3) << "the first measurement is taken as it is";
    const double w = 0.6 / 0.7;
    EXPECT_NEAR(first.comfortEyeSeparation_city_m, render::comfortEyeSeparation(settings.disparityBudget, 120.0, 30.0, 120.0, w),
                1e-6 * first.comfortEyeSeparation_city_m);

    // The view moves on to something 10 times as far: eased, never more than 4 % a frame.
    double separation = first.comfortEyeSeparation_city_m, focus = first.comfortFocus_city_m;
    for (int frame = 0; frame < 200; ++frame) {
        session.measureDepth(flatDepth(1200.0, 300.0));
        session.advance({}, 1.0 / 30.0);
        const FrameState state = session.frameState(2, 0.0);
        EXPECT_LE(std::abs(std::log(state.comfortEyeSeparation_city_m / separation)), std::log(1.04) + 1e-12) << frame;
        EXPECT_LE(std::abs(std::log(state.comfortFocus_city_m / focus)), std::log(1.04) + 1e-12) << frame;
        separation = state.comfortEyeSeparation_city_m;
        focus = state.comfortFocus_city_m;
    }
    EXPECT_NEAR(focus, 1200.0, 1.0);
    EXPECT_NEAR(separation, render::comfortEyeSeparation(settings.disparityBudget, 1200.0, 300.0, 1200.0, w), 0.01 * separation);

    // Off: the physical eyes; on again: the next measurement is taken as it is.
    session.setComfort(false);
    EXPECT_FALSE(session.frameState(3, 0.0).comfort);
    EXPECT_EQ(session.frameState(3, 0.0).comfortEyeSeparation_city_m, 0.0);
    session.setComfort(true);
    session.measureDepth(flatDepth(60.0, 15.0));
    session.advance({}, 1.0 / 30.0);
    EXPECT_NEAR(session.frameState(4, 0.0).comfortFocus_city_m, 60.0, 1e-3);
}

}  // namespace
}  // namespace cw::app
