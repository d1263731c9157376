// ViewSession without GL: what the frame view hands the renderer at LOA 0 and at an abstract LOA.

#include "ViewSession.h"

#include <cw/scene/SceneFile.h>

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

}  // namespace
}  // namespace cw::app
