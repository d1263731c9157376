// A wall whose screens differ in size renders them in turn through one renderer: each size keeps
// its own composed output and eye targets, and coming back to a size draws exactly what it drew.

#include <cw/render/Renderer.h>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include "GlTestContext.h"
#include "TestScenes.h"

namespace cw::render {
namespace {

FrameView viewFor(int width_px, int height_px) {
    FrameView view;
    view.eyes = stereoViews(desktopScreen(width_px, height_px), desktopHead(), kDefaultIpd_m, StereoMode::SideBySide,
                            0.05, 1e4);
    // The camera 60 m south of a block, 10 m up, looking north (x right, z up -> wall x, y).
    view.T_wall_city = glm::dmat4(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    view.T_wall_city[3] = glm::dvec4(0.0, kDesktopEyeHeight_m - 10.0, kDesktopViewDistance_m - 60.0, 1.0);
    return view;
}

TEST(RendererSurfaces, ScreensOfDifferentSizesEachKeepTheirOwnOutput) {
    CW_REQUIRE_GL();
    scene::SceneData data;
    data.loas.push_back({1, 1, 0, 0, 0, 0, 0, 0.0f});
    test::addBox(data, 1, scene::SceneKind::Block, scene::loaBit(1), {-10.0f, 0.0f, 0.0f}, {10.0f, 20.0f, 15.0f});
    const scene::SceneFile scene = test::sceneFileOf(data);
    RendererSettings settings;
    settings.stereo = StereoMode::SideBySide;
    settings.width_px = 160;
    settings.height_px = 90;
    settings.effects = parseEffects("none");
    auto renderer = Renderer::create(scene, settings);

    const auto draw = [&](int w, int h) {
        renderer->resize(w, h);
        renderer->render(viewFor(w, h));
        return renderer->readComposed();
    };
    const Image first = draw(160, 90);
    int blockPixels = 0;  // not the sky's or the ground's colour: the block is in view
    for (int y = 0; y < first.height; ++y)
        for (int x = 0; x < first.width; ++x) {
            const std::uint8_t* p = first.row(y) + 3 * x;
            const std::uint8_t* sky = first.row(0);
            const std::uint8_t* ground = first.row(first.height - 1);
            const auto same = [&](const std::uint8_t* q) { return p[0] == q[0] && p[1] == q[1] && p[2] == q[2]; };
            blockPixels += !same(sky) && !same(ground);
        }
    ASSERT_GT(blockPixels, 100);
    const Image small = draw(96, 64);
    EXPECT_EQ(small.width, 96);
    EXPECT_EQ(small.height, 64);
    EXPECT_EQ(draw(160, 90).pixels, first.pixels) << "back to the first size";
    // More sizes than the renderer keeps: the least recently used one is reused, still exact.
    for (const auto& [w, h] : {std::pair{200, 100}, std::pair{120, 80}, std::pair{64, 48}, std::pair{180, 60}}) {
        const Image image = draw(w, h);
        EXPECT_EQ(image.width, w);
        EXPECT_EQ(image.height, h);
    }
    EXPECT_EQ(draw(96, 64).pixels, small.pixels);
    EXPECT_EQ(draw(160, 90).pixels, first.pixels);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

}  // namespace
}  // namespace cw::render
