// Seed 000 §5.1 end to end: a dynamic landmark's depicted height, measured in frames rendered along
// a camera path that starts below d_start and ends beyond d_end, follows s(d) / d.

#include <cw/render/CameraPath.h>
#include <cw/render/DynamicLandmarks.h>
#include <cw/render/Navigation.h>
#include <cw/render/Renderer.h>
#include <cw/render/StereoViews.h>

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "GlTestContext.h"
#include "TestScenes.h"

namespace {

using namespace cw::render;
namespace scene = cw::scene;

constexpr float kHeight_m = 40.0f;
constexpr float kHalfWidth_m = 1.0f;
constexpr float kDStart_m = 100.0f;
constexpr float kDEnd_m = 400.0f;
constexpr double kEyeHeight_m = 1.0;
constexpr int kWidth_px = 600;
constexpr int kHeight_px = 1600;

scene::SceneData oneTowerScene() {
    scene::SceneData data;
    data.crs = "local";
    cw::test::addBox(data, 1, scene::SceneKind::Landmark, scene::loaBit(1), {-kHalfWidth_m, -kHalfWidth_m, 0.0f}, {kHalfWidth_m, kHalfWidth_m, kHeight_m},
                     scene::kVertexLandmark | scene::kVertexDynamicLandmark);
    data.features.push_back({1, 0xffffffffu, scene::SceneKind::Landmark, 1, kHeight_m, {0.0f, 0.0f}, 1});
    data.loas.push_back({1, 1, 0, 0, 0, 1, 0, 0.0f});
    data.dynamicLandmarks.push_back({1, {0.0f, 0.0f, 0.0f}, kHeight_m, kHalfWidth_m * std::sqrt(2.0f), kDStart_m, kDEnd_m, 1, 0u, {}});
    return data;
}

/// Rows from the top of the image down to the landmark's top edge in the centre column: the first
/// pixel that differs from the sky at the top of the column.
int landmarkTopRow(const Image& image) {
    const int x = image.width / 2;
    const auto pixel = [&](int y) { return image.row(y) + static_cast<std::size_t>(x) * static_cast<std::size_t>(image.channels); };
    const std::uint8_t* sky = pixel(0);
    for (int y = 1; y < image.height / 2; ++y) {
        const std::uint8_t* p = pixel(y);
        if (std::abs(p[0] - sky[0]) + std::abs(p[1] - sky[1]) + std::abs(p[2] - sky[2]) > 30) return y;
    }
    return -1;
}

TEST(LandmarkDepiction, DepictedHeightFollowsScaleOverDistanceAlongACameraPath) {
    CW_REQUIRE_GL();
    const scene::SceneFile scene = cw::test::sceneFileOf(oneTowerScene());
    RendererSettings settings;
    settings.width_px = kWidth_px;
    settings.height_px = kHeight_px;
    settings.effects = parseEffects("none");
    auto renderer = Renderer::create(scene, settings);

    // Walking backwards from 60 m (below d_start) to 450 m (beyond d_end), looking level at the tower.
    std::vector<CameraKey> keys(2);
    keys[0] = {0.0, {{0.0, -60.0, kEyeHeight_m}, 0.0, 0.0}};
    keys[1] = {1.0, {{0.0, -450.0, kEyeHeight_m}, 0.0, 0.0}};
    const CameraPath path = CameraPath::create(keys);

    const Screen screen = desktopScreen(kWidth_px, kHeight_px);
    // The desktop screen is 0.6 m wide at 0.7 m: the focal length in pixels.
    const double focal_px = kDesktopViewDistance_m / (kDesktopScreenWidth_m / kWidth_px);
    LandmarkLayout layout(scene.dynamicLandmarks());
    Navigator navigator;
    int checked = 0;
    for (int frame = 0; frame <= 12; ++frame) {
        const CameraPose pose = path.at(frame / 12.0);
        navigator.setPose(pose);
        const double distance_m = std::hypot(pose.position_city_m.y, pose.position_city_m.z);
        layout.settle(pose.position_city_m);
        const double scale = landmarkScale(distance_m, kDStart_m, kDEnd_m);
        ASSERT_NEAR(layout.instances()[0].scale, scale, 1e-6);

        FrameView view;
        view.eyes = stereoViews(screen, desktopHead(), 0.0, StereoMode::Mono, 0.05, 1e5);
        view.T_wall_city = navigator.T_wall_city(desktopHead());
        view.landmarks = layout.instances();
        renderer->render(view);
        const Image image = renderer->readComposed();
        const int top = landmarkTopRow(image);
        ASSERT_GT(top, 0) << "frame " << frame;

        // The front face's top edge, scaled about the base centre: height H s above the ground, at
        // distance d - s w from the eye, seen from eye height e: f (H s - e) / (d - s w) above the centre row.
        const double expected_px = focal_px * (kHeight_m * scale - kEyeHeight_m) / (distance_m - scale * kHalfWidth_m);
        const double measured_px = kHeight_px / 2.0 - top;
        EXPECT_NEAR(measured_px, expected_px, 0.02 * expected_px + 0.5)
            << "frame " << frame << " at " << distance_m << " m, s = " << scale;
        ++checked;
    }
    EXPECT_EQ(checked, 13);
}

}  // namespace
