// The deferred stereo renderer end to end on small scenes built in code: every check reads the
// composed image back and measures pixels.

#include <cw/render/Renderer.h>
#include <cw/render/StereoViews.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <epoxy/gl.h>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "GlTestContext.h"
#include "RendererTestViews.h"
#include "TestScenes.h"
#include "ThrownError.h"

namespace {

using namespace cw::render;
using cw::test::dumpImage;
using cw::test::frameOf;
using cw::test::kHeight_px;
using cw::test::kWidth_px;
using cw::test::lookingNorth;
using cw::test::makeRenderer;
namespace scene = cw::scene;

struct Rgb {
    int r = 0, g = 0, b = 0;
    int sum() const { return r + g + b; }
};

Rgb at(const Image& image, int x, int y) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) {
        ADD_FAILURE() << "pixel (" << x << ", " << y << ") outside the " << image.width << "x" << image.height
                      << " image";
        return {};
    }
    const std::uint8_t* p = image.row(y) + static_cast<std::size_t>(x) * static_cast<std::size_t>(image.channels);
    return {p[0], p[1], p[2]};
}

int difference(const Rgb& a, const Rgb& b) { return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b); }

// Material classes of an image drawn with effects "none" (see gbuffer.frag.glsl's colours).
bool isGold(const Rgb& c) { return c.r > c.g && c.g > c.b && 3 * c.g > 2 * c.r && c.r - c.b > 80; }
bool isBrick(const Rgb& c) { return 5 * c.r > 8 * c.g && 5 * c.r > 8 * c.b && c.r > 60; }
bool isSky(const Rgb& c) { return c.b > c.r + 15 && c.b > 150; }

Effects effects(const char* text) { return parseEffects(text); }

/// City to wall for an eye at eye_city looking straight down, north up on the screen.
glm::dmat4 lookingDown(const glm::dvec3& eye_city) {
    return glm::translate(glm::dmat4(1.0), desktopHead().position_wall_m) * glm::translate(glm::dmat4(1.0), -eye_city);
}

/// Where a city point lands in the composed image of `eye` (x right, y down from the top row).
glm::dvec2 pixelOf(const EyeView& eye, const glm::dmat4& T_wall_city, const glm::dvec3& p_city,
                   const Viewport& viewport, int imageHeight_px) {
    const glm::dvec4 clip = eye.projection * viewOfCity(eye, T_wall_city) * glm::dvec4(p_city, 1.0);
    const glm::dvec2 ndc = glm::dvec2(clip) / clip.w;
    const double x = viewport.x_px + (0.5 * ndc.x + 0.5) * viewport.width_px;
    const double yUp = viewport.y_px + (0.5 * ndc.y + 0.5) * viewport.height_px;
    return {x, imageHeight_px - yUp};
}

void expectNoGlError() {
    GLenum error = glGetError();
    EXPECT_EQ(error, static_cast<GLenum>(GL_NO_ERROR)) << "GL error 0x" << std::hex << error;
    while (error != GL_NO_ERROR) error = glGetError();
}

scene::SceneData oneLoa() {
    scene::SceneData data;
    data.crs = "local";
    data.loas.push_back({1, 1, 0, 0, 0, 0, 0, 0.0f});
    return data;
}

/// A block 20 m wide 40 to 60 m north of the origin, a landmark and a dynamic landmark beside it.
scene::SceneData streetScene() {
    scene::SceneData data = oneLoa();
    cw::test::addBox(data, 1, scene::SceneKind::Block, scene::loaBit(1), {-10.0f, 40.0f, 0.0f}, {10.0f, 60.0f, 20.0f});
    cw::test::addBox(data, 2, scene::SceneKind::Landmark, scene::loaBit(1), {-40.0f, 60.0f, 0.0f}, {-30.0f, 70.0f, 35.0f}, scene::kVertexLandmark);
    cw::test::addBox(data, 3, scene::SceneKind::Landmark, scene::loaBit(1), {30.0f, 60.0f, 0.0f}, {36.0f, 66.0f, 50.0f},
                     scene::kVertexLandmark | scene::kVertexDynamicLandmark);
    data.dynamicLandmarks.push_back({3, {33.0f, 63.0f, 0.0f}, 50.0f, 4.2f, 100.0f, 400.0f, 1, 0u, {}});
    return data;
}

TEST(Renderer, RendersWithEveryEffectAndWithNoneWithoutGlErrors) {
    CW_REQUIRE_GL();
    expectNoGlError();
    const scene::SceneFile scene = cw::test::sceneFileOf(streetScene());
    const LandmarkInstance enlarged{{0.0f, 0.0f}, 1.5f, 6.3f, {33.0f, 63.0f}, 3u, 200.0f};
    std::vector<Image> images;
    for (const char* fx : {"all", "none"}) {
        for (const StereoMode mode : {StereoMode::Mono, StereoMode::SideBySide, StereoMode::TopBottom,
                                      StereoMode::Anaglyph, StereoMode::QuadBuffer}) {
            auto renderer = makeRenderer(scene, mode, effects(fx));
            ASSERT_TRUE(renderer);
            FrameView view = frameOf(mode, lookingNorth({0.0, -20.0, 12.0}));
            view.landmarks = std::span(&enlarged, 1);
            view.legendMaxScale = 1.5;
            FrameStats stats;
            for (int frame = 0; frame < 3; ++frame) stats = renderer->render(view);
            expectNoGlError();
            EXPECT_GT(stats.drawCalls, 0u) << fx;
            EXPECT_LT(stats.drawCalls, 20u) << fx;
            EXPECT_GT(stats.gbufferTriangles, 0u);
            EXPECT_EQ(stats.triangles, stats.gbufferTriangles + stats.shadowTriangles);
            EXPECT_EQ(stats.drawCalls, stats.gbufferDrawCalls + stats.shadowDrawCalls);
            EXPECT_EQ(stats.shadowCascades, std::string(fx) == "all" ? 2u : 0u);
            EXPECT_GT(stats.cpu_ms, 0.0);
            EXPECT_GE(stats.gpu_ms, 0.0);
            renderer->present(64, 64, false);
            renderer->present(64, 64, true);  // no stereo visual: falls back to GL_BACK
            expectNoGlError();
            const Image image = renderer->readComposed();
            EXPECT_EQ(image.width, kWidth_px) << "quad buffer: the left eye, full size";
            EXPECT_EQ(image.height, kHeight_px);
            dumpImage((std::string(fx) + "_" + std::string(toString(mode))).c_str(), image);
            if (mode == StereoMode::Mono) images.push_back(image);
        }
    }
    ASSERT_EQ(images.size(), 2u);
    long total = 0;
    for (std::size_t i = 0; i < images[0].pixels.size(); ++i)
        total += std::abs(images[0].pixels[i] - images[1].pixels[i]);
    EXPECT_GT(static_cast<double>(total) / static_cast<double>(images[0].pixels.size()), 3.0)
        << "effects all and none look the same";
}

TEST(Renderer, TheLegendNamesThePointedLandmarkWithoutAnyEnlarged) {
    CW_REQUIRE_GL();
    const scene::SceneFile scene = cw::test::sceneFileOf(streetScene());
    for (const StereoMode mode : {StereoMode::Mono, StereoMode::Anaglyph}) {
        auto renderer = makeRenderer(scene, mode, effects("none,legend"));
        ASSERT_TRUE(renderer);
        FrameView view = frameOf(mode, lookingNorth({0.0, -20.0, 12.0}));
        renderer->render(view);
        const Image plain = renderer->readComposed();
        view.pointedLandmark = "Funkturm (height 147 m)";
        renderer->render(view);
        const Image named = renderer->readComposed();
        expectNoGlError();
        // The panel sits in the lower-left corner (rows top first): the frames differ only there.
        int changed = 0, left = plain.width, right = -1, top = plain.height, bottom = -1;
        for (int y = 0; y < plain.height; ++y) {
            for (int x = 0; x < plain.width; ++x) {
                const std::size_t i = static_cast<std::size_t>(plain.channels) * (static_cast<std::size_t>(y) * plain.width + x);
                int difference = 0;
                for (std::size_t c = 0; c < 3; ++c) difference += std::abs(plain.pixels[i + c] - named.pixels[i + c]);
                if (difference <= 30) continue;
                ++changed;
                left = std::min(left, x), right = std::max(right, x), top = std::min(top, y), bottom = std::max(bottom, y);
            }
        }
        EXPECT_GT(changed, 50) << toString(mode);
        EXPECT_LT(left, plain.width / 10) << toString(mode);
        EXPECT_GT(top, plain.height / 2) << toString(mode);
        EXPECT_GT(bottom, plain.height * 9 / 10) << toString(mode);
        EXPECT_GT(right, plain.width / 4) << "a line of text: " << toString(mode);
    }
}

TEST(Renderer, AnEmptySceneRendersTheSkyWithoutGlErrors) {
    CW_REQUIRE_GL();
    expectNoGlError();
    scene::SceneData none;
    none.crs = "local";
    for (const scene::SceneData& data : {none, oneLoa()}) {
        const scene::SceneFile scene = cw::test::sceneFileOf(data);
        for (const char* fx : {"all", "none"}) {
            auto renderer = makeRenderer(scene, StereoMode::SideBySide, effects(fx));
            ASSERT_TRUE(renderer);
            const FrameStats stats = renderer->render(frameOf(StereoMode::SideBySide, lookingNorth({0.0, -20.0, 12.0})));
            expectNoGlError();
            EXPECT_LE(stats.gbufferTriangles, 4u) << fx << ": the ground plane for each eye, nothing else";
            EXPECT_EQ(renderer->readComposed().width, kWidth_px);
        }
    }
}

TEST(Renderer, ABlockInFrontOfTheCameraAppearsAgainstTheSky) {
    CW_REQUIRE_GL();
    const scene::SceneFile scene = cw::test::sceneFileOf(streetScene());
    auto renderer = makeRenderer(scene, StereoMode::Mono, effects("none"));
    ASSERT_TRUE(renderer);
    renderer->render(frameOf(StereoMode::Mono, lookingNorth({0.0, 0.0, 10.0})));
    const Image image = renderer->readComposed();
    ASSERT_EQ(image.width, kWidth_px);
    ASSERT_EQ(image.height, kHeight_px);
    const Rgb centre = at(image, kWidth_px / 2, kHeight_px / 2 - 5);
    const Rgb top = at(image, kWidth_px / 2, 0);
    EXPECT_TRUE(isSky(top)) << top.r << "," << top.g << "," << top.b;
    EXPECT_FALSE(isSky(centre)) << centre.r << "," << centre.g << "," << centre.b;
    EXPECT_GT(difference(centre, top), 60);
    // Warm grey: no channel far from the others, red at least blue.
    EXPECT_GE(centre.r, centre.b);
    EXPECT_LT(centre.r - centre.b, 60);
    expectNoGlError();
}

TEST(Renderer, ReadComposedIsTheOutputSizeTopRowFirst) {
    CW_REQUIRE_GL();
    const scene::SceneFile scene = cw::test::sceneFileOf(streetScene());
    auto renderer = makeRenderer(scene, StereoMode::Mono, effects("none"), 96, 64);
    ASSERT_TRUE(renderer);
    // Looking level from 30 m: sky above the horizon, ground below, nothing else in view.
    renderer->render(frameOf(StereoMode::Mono, lookingNorth({0.0, -2000.0, 30.0}), 96, 64));
    const Image image = renderer->readComposed();
    EXPECT_EQ(image.width, 96);
    EXPECT_EQ(image.height, 64);
    EXPECT_EQ(image.channels, 3);
    EXPECT_EQ(image.pixels.size(), 96u * 64u * 3u);
    const Rgb top = at(image, 48, 1);
    const Rgb bottom = at(image, 48, 62);
    EXPECT_TRUE(isSky(top)) << top.r << "," << top.g << "," << top.b;
    EXPECT_FALSE(isSky(bottom)) << bottom.r << "," << bottom.g << "," << bottom.b;
    EXPECT_GT(bottom.g, bottom.b) << "green-grey ground at the bottom";

    renderer->resize(48, 40);
    renderer->render(frameOf(StereoMode::Mono, lookingNorth({0.0, -2000.0, 30.0}), 48, 40));
    const Image smaller = renderer->readComposed();
    EXPECT_EQ(smaller.width, 48);
    EXPECT_EQ(smaller.height, 40);
    EXPECT_TRUE(isSky(at(smaller, 24, 0)));
    expectNoGlError();
}

/// Rows of gold pixels in the centre column.
int goldRows(const Image& image) {
    int rows = 0;
    for (int y = 0; y < image.height; ++y) rows += isGold(at(image, image.width / 2, y)) ? 1 : 0;
    return rows;
}

TEST(Renderer, ADynamicLandmarkScaledTwiceIsTwiceAsTall) {
    CW_REQUIRE_GL();
    // Its base centre lies on the front face, which therefore stays in its plane when scaled:
    // the depicted height doubles exactly, whatever the perspective.
    scene::SceneData data = oneLoa();
    cw::test::addBox(data, 5, scene::SceneKind::Landmark, scene::loaBit(1), {-5.0f, 0.0f, 0.0f}, {5.0f, 10.0f, 48.0f},
                     scene::kVertexLandmark | scene::kVertexDynamicLandmark);
    data.dynamicLandmarks.push_back({5, {0.0f, 0.0f, 0.0f}, 48.0f, 7.0f, 50.0f, 500.0f, 1, 0u, {}});
    const scene::SceneFile scene = cw::test::sceneFileOf(data);
    constexpr int width_px = 160, height_px = 240;
    auto renderer = makeRenderer(scene, StereoMode::Mono, effects("none"), width_px, height_px);
    ASSERT_TRUE(renderer);
    // A screen whose bottom edge is just below the eye, so the whole doubled tower fits.
    Screen screen;
    screen.pa_m = {-0.3, 1.15, 0.0};
    screen.pb_m = {0.3, 1.15, 0.0};
    screen.pc_m = {-0.3, 2.05, 0.0};
    FrameView view = frameOf(StereoMode::Mono, lookingNorth({0.0, -100.0, 1.0}), width_px, height_px, &screen);
    renderer->render(view);
    const int unscaled = goldRows(renderer->readComposed());
    const LandmarkInstance doubled{{0.0f, 0.0f}, 2.0f, 14.0f, {0.0f, 0.0f}, 5u, 100.0f};
    view.landmarks = std::span(&doubled, 1);
    renderer->render(view);
    const int scaled = goldRows(renderer->readComposed());
    EXPECT_GT(unscaled, 80);
    EXPECT_NEAR(static_cast<double>(scaled), 2.0 * unscaled, 0.02 * 2.0 * unscaled) << unscaled << " -> " << scaled;
    expectNoGlError();
}

TEST(Renderer, BlocksInsideAnEnlargedLandmarksClipZoneAreDiscarded) {
    CW_REQUIRE_GL();
    scene::SceneData data = oneLoa();
    cw::test::addBox(data, 1, scene::SceneKind::Block, scene::loaBit(1), {15.0f, -6.0f, 0.0f}, {35.0f, 6.0f, 12.0f});
    cw::test::addBox(data, 2, scene::SceneKind::Block, scene::loaBit(1), {-35.0f, -6.0f, 0.0f}, {-15.0f, 6.0f, 12.0f});
    cw::test::addBox(data, 3, scene::SceneKind::Landmark, scene::loaBit(1), {-2.0f, -2.0f, 0.0f}, {2.0f, 2.0f, 30.0f},
                     scene::kVertexLandmark | scene::kVertexDynamicLandmark);
    data.dynamicLandmarks.push_back({3, {0.0f, 0.0f, 0.0f}, 30.0f, 2.8f, 100.0f, 400.0f, 1, 0u, {}});
    const scene::SceneFile scene = cw::test::sceneFileOf(data);
    auto renderer = makeRenderer(scene, StereoMode::Mono, effects("none"));
    ASSERT_TRUE(renderer);
    FrameView view = frameOf(StereoMode::Mono, lookingDown({0.0, 0.0, 200.0}));
    const Viewport viewport{0, 0, kWidth_px, kHeight_px};
    const glm::dvec2 east = pixelOf(view.eyes[0], view.T_wall_city, {25.0, 0.0, 12.0}, viewport, kHeight_px);
    const glm::dvec2 west = pixelOf(view.eyes[0], view.T_wall_city, {-25.0, 0.0, 12.0}, viewport, kHeight_px);
    const glm::dvec2 ground = pixelOf(view.eyes[0], view.T_wall_city, {0.0, 30.0, 0.0}, viewport, kHeight_px);
    const auto sample = [](const Image& image, glm::dvec2 p) { return at(image, int(p.x), int(p.y)); };

    renderer->render(view);
    const Image before = renderer->readComposed();
    // The clip circle (radius 24 m about a displaced centre 10 m east) holds the east block only.
    const LandmarkInstance enlarged{{10.0f, 0.0f}, 2.0f, 24.0f, {10.0f, 0.0f}, 3u, 200.0f};
    view.landmarks = std::span(&enlarged, 1);
    renderer->render(view);
    const Image after = renderer->readComposed();

    EXPECT_GT(difference(sample(before, east), sample(before, ground)), 40) << "the block is drawn first";
    EXPECT_LT(difference(sample(after, east), sample(after, ground)), 12) << "ground shows where the block was";
    EXPECT_LT(difference(sample(after, west), sample(before, west)), 6) << "a block outside the zone stays";
    // The landmark itself moved 10 m east with its displacement and is never clipped.
    const glm::dvec2 landmark = pixelOf(view.eyes[0], view.T_wall_city, {10.0, 0.0, 60.0}, viewport, kHeight_px);
    EXPECT_TRUE(isGold(sample(after, landmark)));
    expectNoGlError();
}

/// The mean x of pixels that match in columns [x0, x1) (relative to x0); -1 when none do.
template <typename Match>
double meanColumn(const Image& image, int x0, int x1, Match match) {
    double sum = 0.0;
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = x0; x < x1; ++x)
            if (match(at(image, x, y))) {
                sum += x - x0;
                ++count;
            }
    return count > 0 ? sum / count : -1.0;
}

TEST(Renderer, SideBySideHasZeroDisparityOnTheScreenAndTheGeometricDisparityBehindIt) {
    CW_REQUIRE_GL();
    constexpr int width_px = 320, height_px = 120;
    const glm::dvec3 eye_city(0.0, 0.0, 10.0);
    // The screen plane is kDesktopViewDistance_m north of the eye: a brick-red marker there, and a
    // gold one 100 m behind the screen.
    const float screenY = static_cast<float>(kDesktopViewDistance_m);
    constexpr float kFar_m = 100.0f;
    scene::SceneData data = oneLoa();
    cw::test::addBox(data, 1, scene::SceneKind::Landmark, scene::loaBit(1), {-0.02f, screenY, 9.98f}, {0.02f, screenY + 0.01f, 10.02f},
                     scene::kVertexLandmark);
    cw::test::addBox(data, 2, scene::SceneKind::Landmark, scene::loaBit(1), {-4.0f, screenY + kFar_m, 14.0f},
                     {4.0f, screenY + kFar_m + 1.0f, 20.0f}, scene::kVertexLandmark | scene::kVertexDynamicLandmark);
    const scene::SceneFile scene = cw::test::sceneFileOf(data);
    auto renderer = makeRenderer(scene, StereoMode::SideBySide, effects("none"), width_px, height_px);
    ASSERT_TRUE(renderer);
    renderer->render(frameOf(StereoMode::SideBySide, lookingNorth(eye_city), width_px, height_px));
    const Image image = renderer->readComposed();
    dumpImage("side_by_side", image);

    const double nearLeft = meanColumn(image, 0, 160, isBrick), nearRight = meanColumn(image, 160, 320, isBrick);
    const double farLeft = meanColumn(image, 0, 160, isGold), farRight = meanColumn(image, 160, 320, isGold);
    ASSERT_GT(nearLeft, 0.0);
    ASSERT_GT(nearRight, 0.0);
    ASSERT_GT(farLeft, 0.0);
    ASSERT_GT(farRight, 0.0);
    EXPECT_NEAR(nearLeft, 80.0, 1.0) << "the screen-plane marker is in the middle of each half";
    EXPECT_NEAR(nearRight - nearLeft, 0.0, 1.0) << "zero disparity on the screen plane";
    // Uncrossed disparity of a point at distance Z from eyes d from the screen: ipd (Z - d) / Z on
    // the screen, in each half's pixels (the half spans the whole screen width).
    const double z = kDesktopViewDistance_m + kFar_m;
    const double expected_px =
        kDefaultIpd_m * (z - kDesktopViewDistance_m) / z * (width_px / 2) / kDesktopScreenWidth_m;
    EXPECT_NEAR(farRight - farLeft, expected_px, 1.0);
    expectNoGlError();
}

TEST(Renderer, SideBySideWithAnOddWidthGivesTheRightEyeTheExtraColumn) {
    CW_REQUIRE_GL();
    scene::SceneData data = oneLoa();
    cw::test::addBox(data, 1, scene::SceneKind::Block, scene::loaBit(1), {-10.0f, 40.0f, 0.0f}, {10.0f, 60.0f, 20.0f});
    const scene::SceneFile scene = cw::test::sceneFileOf(data);
    auto renderer = makeRenderer(scene, StereoMode::SideBySide, effects("all"), 161, 60);
    ASSERT_TRUE(renderer);
    renderer->render(frameOf(StereoMode::SideBySide, lookingNorth({0.0, -20.0, 10.0}), 161, 60));
    const Image image = renderer->readComposed();
    dumpImage("side_by_side_odd", image);
    ASSERT_EQ(image.width, 161);
    // Both halves (80 and 81 columns wide) show the block in their middle and the sky at their
    // upper left and right corners.
    for (const int x0 : {0, 80}) {
        const int width = x0 == 0 ? 80 : 81;
        EXPECT_FALSE(isSky(at(image, x0 + width / 2, 28))) << x0;
        EXPECT_TRUE(isSky(at(image, x0 + 1, 1))) << x0;
        EXPECT_TRUE(isSky(at(image, x0 + width - 2, 1))) << x0;
    }
    expectNoGlError();
}

TEST(Renderer, AnaglyphPutsLeftEyeContentIntoRedOnlyAndFollowsDubois) {
    CW_REQUIRE_GL();
    const scene::SceneFile scene = cw::test::sceneFileOf(streetScene());
    const glm::dmat4 T_wall_city = lookingNorth({0.0, 0.0, 10.0});
    FrameView view = frameOf(StereoMode::Anaglyph, T_wall_city);
    // The right eye looks straight up into the (flat) sky: whatever the left eye sees alone is
    // the left eye's contribution.
    view.eyes[1].T_eye_wall = glm::rotate(glm::dmat4(1.0), -0.5 * std::numbers::pi, glm::dvec3(1.0, 0.0, 0.0)) *
                              view.eyes[1].T_eye_wall;
    auto anaglyph = makeRenderer(scene, StereoMode::Anaglyph, effects("none"));
    ASSERT_TRUE(anaglyph);
    anaglyph->render(view);
    const Image composed = anaglyph->readComposed();
    dumpImage("anaglyph", composed);
    const Rgb block = at(composed, kWidth_px / 2, kHeight_px / 2 - 5);
    const Rgb sky = at(composed, kWidth_px / 2, 0);
    EXPECT_GT(std::abs(block.r - sky.r), 20);
    EXPECT_LE(std::abs(block.g - sky.g), 8);
    EXPECT_LE(std::abs(block.b - sky.b), 8);

    // Each eye alone, then Dubois on the CPU.
    auto mono = makeRenderer(scene, StereoMode::Mono, effects("none"));
    ASSERT_TRUE(mono);
    FrameView one = view;
    one.eyes = {view.eyes[0]};
    mono->render(one);
    const Image left = mono->readComposed();
    one.eyes = {view.eyes[1]};
    mono->render(one);
    const Image right = mono->readComposed();
    const auto decode = [](int v) {
        const double c = v / 255.0;
        return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    };
    const auto encode = [](double c) {
        c = std::clamp(c, 0.0, 1.0);
        return 255.0 * (c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055);
    };
    const glm::dmat3 dl(duboisLeftMatrix()), dr(duboisRightMatrix());
    double error = 0.0;
    for (int y = 0; y < kHeight_px; ++y)
        for (int x = 0; x < kWidth_px; ++x) {
            const Rgb l = at(left, x, y), r = at(right, x, y), a = at(composed, x, y);
            const glm::dvec3 out = dl * glm::dvec3(decode(l.r), decode(l.g), decode(l.b)) +
                                   dr * glm::dvec3(decode(r.r), decode(r.g), decode(r.b));
            error += std::abs(encode(out.r) - a.r) + std::abs(encode(out.g) - a.g) + std::abs(encode(out.b) - a.b);
        }
    EXPECT_LT(error / (3.0 * kWidth_px * kHeight_px), 1.0);
    expectNoGlError();
}

TEST(Renderer, LoaBlendShowsOnlyLoaFromAtZeroAndOnlyLoaToAtOne) {
    CW_REQUIRE_GL();
    scene::SceneData data;
    data.crs = "local";
    data.loas.push_back({1, 1, 0, 0, 0, 0, 0, 0.0f});
    data.loas.push_back({2, 2, 0, 0, 0, 0, 0, 0.0f});
    cw::test::addBox(data, 1, scene::SceneKind::Block, scene::loaBit(1), {-14.0f, 40.0f, 0.0f}, {-4.0f, 60.0f, 14.0f});
    cw::test::addBox(data, 2, scene::SceneKind::Block, scene::loaBit(2), {4.0f, 40.0f, 0.0f}, {14.0f, 60.0f, 14.0f});
    const scene::SceneFile scene = cw::test::sceneFileOf(data);
    auto renderer = makeRenderer(scene, StereoMode::Mono, effects("none"));
    ASSERT_TRUE(renderer);
    FrameView view = frameOf(StereoMode::Mono, lookingNorth({0.0, 0.0, 10.0}));
    view.loaFrom = 1;
    view.loaTo = 2;
    const Viewport viewport{0, 0, kWidth_px, kHeight_px};
    const glm::dvec2 a = pixelOf(view.eyes[0], view.T_wall_city, {-9.0, 40.0, 12.0}, viewport, kHeight_px);
    const glm::dvec2 b = pixelOf(view.eyes[0], view.T_wall_city, {9.0, 40.0, 12.0}, viewport, kHeight_px);
    // The share of sky-coloured pixels in an 8 x 8 window around p.
    const auto skyShare = [](const Image& image, glm::dvec2 p) {
        int sky = 0;
        for (int y = int(p.y) - 4; y < int(p.y) + 4; ++y)
            for (int x = int(p.x) - 4; x < int(p.x) + 4; ++x) sky += isSky(at(image, x, y)) ? 1 : 0;
        return sky / 64.0;
    };
    for (const float blend : {0.0f, 1.0f, 0.5f}) {
        view.loaBlend = blend;
        const FrameStats stats = renderer->render(view);
        const Image image = renderer->readComposed();
        dumpImage(blend == 0.0f ? "loa_blend_0" : blend == 1.0f ? "loa_blend_1" : "loa_blend_half", image);
        if (blend == 0.0f) {
            EXPECT_EQ(skyShare(image, a), 0.0);
            EXPECT_EQ(skyShare(image, b), 1.0);
        } else if (blend == 1.0f) {
            EXPECT_EQ(skyShare(image, a), 1.0);
            EXPECT_EQ(skyShare(image, b), 0.0);
        } else {
            EXPECT_NEAR(skyShare(image, a), 0.5, 0.01);
            EXPECT_NEAR(skyShare(image, b), 0.5, 0.01);
            EXPECT_EQ(stats.gbufferDrawCalls, 3u) << "ground + one multi-draw per LOA";
        }
    }
    expectNoGlError();
}

TEST(Renderer, ATallBlockCastsItsShadowAwayFromTheSun) {
    CW_REQUIRE_GL();
    scene::SceneData data = oneLoa();
    cw::test::addBox(data, 1, scene::SceneKind::Block, scene::loaBit(1), {-5.0f, -5.0f, 0.0f}, {5.0f, 5.0f, 60.0f});
    const scene::SceneFile scene = cw::test::sceneFileOf(data);
    auto renderer = makeRenderer(scene, StereoMode::Mono, effects("shadows"));
    ASSERT_TRUE(renderer);
    const FrameView view = frameOf(StereoMode::Mono, lookingDown({0.0, 0.0, 150.0}));
    const FrameStats stats = renderer->render(view);
    EXPECT_EQ(stats.shadowCascades, 2u);
    EXPECT_GT(stats.shadowTriangles, 0u);
    const Image image = renderer->readComposed();
    dumpImage("shadow", image);
    const Viewport viewport{0, 0, kWidth_px, kHeight_px};
    // The default sun is toward (-0.4, -0.6, 0.7): the block's shadow runs north-east from it, half
    // way along the roof's offset of 60 m * (0.4, 0.6) / 0.7.
    const glm::dvec2 shadowSide = pixelOf(view.eyes[0], view.T_wall_city, {17.0, 25.5, 0.0}, viewport, kHeight_px);
    const glm::dvec2 sunSide = pixelOf(view.eyes[0], view.T_wall_city, {-17.0, -25.5, 0.0}, viewport, kHeight_px);
    const Rgb dark = at(image, int(shadowSide.x), int(shadowSide.y));
    const Rgb lit = at(image, int(sunSide.x), int(sunSide.y));
    EXPECT_LT(dark.sum() * 10, lit.sum() * 7) << "shadow " << dark.sum() << " vs lit " << lit.sum();

    // The same view again: the maps still hold, nothing is drawn into them, the image is the same.
    const FrameStats again = renderer->render(view);
    EXPECT_EQ(again.shadowDrawCalls, 0u);
    EXPECT_EQ(again.shadowCascades, 2u);
    EXPECT_EQ(renderer->readComposed().pixels, image.pixels);
    // A moved camera draws them again.
    const FrameStats moved = renderer->render(frameOf(StereoMode::Mono, lookingDown({3.0, 0.0, 150.0})));
    EXPECT_EQ(moved.shadowDrawCalls, 2u);
    expectNoGlError();

    // The screens of a wall, drawn in turn every frame, each with cascades of its own: each keeps
    // its set of maps, so a still wall draws no shadow after its first frame, and each screen's
    // image stays what it was alone.
    const FrameStats back = renderer->render(view);
    EXPECT_EQ(back.shadowDrawCalls, 0u) << "the first view's maps were kept";
    EXPECT_EQ(renderer->readComposed().pixels, image.pixels);
    std::vector<FrameView> screens;
    for (int s = 0; s < 4; ++s) screens.push_back(frameOf(StereoMode::Mono, lookingDown({10.0 * s, -40.0, 150.0 + 5 * s})));
    std::vector<Image> firstImages;
    for (int frame = 0; frame < 3; ++frame) {
        for (int s = 0; s < 4; ++s) {
            const FrameStats drawn = renderer->render(screens[static_cast<std::size_t>(s)]);
            EXPECT_EQ(drawn.shadowDrawCalls, frame == 0 ? 2u : 0u) << "frame " << frame << ", screen " << s;
            if (frame == 0) firstImages.push_back(renderer->readComposed());
            else EXPECT_EQ(renderer->readComposed().pixels, firstImages[static_cast<std::size_t>(s)].pixels) << "screen " << s;
        }
    }
    // A fifth light volume takes the set used longest ago: the first screen's, drawn again next.
    EXPECT_EQ(renderer->render(frameOf(StereoMode::Mono, lookingDown({-50.0, 0.0, 170.0}))).shadowDrawCalls, 2u);
    EXPECT_EQ(renderer->render(screens[0]).shadowDrawCalls, 2u);
    EXPECT_EQ(renderer->render(screens[3]).shadowDrawCalls, 0u);
    EXPECT_EQ(renderer->readComposed().pixels, firstImages[3].pixels);
    expectNoGlError();
}

TEST(Renderer, RejectsBadSettingsWithOneLine) {
    CW_REQUIRE_GL();
    const scene::SceneFile scene = cw::test::sceneFileOf(streetScene());
    RendererSettings settings;
    settings.width_px = 0;
    std::string error = cw::test::thrownMessage([&] { Renderer::create(scene, settings); });
    EXPECT_NE(error.find("0x720"), std::string::npos) << error;
    settings.width_px = 64;
    settings.shadowMapSize_px = 7;
    error = cw::test::thrownMessage([&] { Renderer::create(scene, settings); });
    EXPECT_NE(error.find("shadow map size 7"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos);
}

TEST(Renderer, ReportsTheSceneForADefaultCamera) {
    CW_REQUIRE_GL();
    const scene::SceneFile scene = cw::test::sceneFileOf(streetScene());
    auto renderer = makeRenderer(scene, StereoMode::Mono, effects("none"));
    ASSERT_TRUE(renderer);
    EXPECT_NEAR(renderer->sceneCentre_m().x, -2.0, 1e-6);
    EXPECT_NEAR(renderer->sceneCentre_m().y, 55.0, 1e-6);
    EXPECT_GT(renderer->sceneRadius_m(), 38.0);
    EXPECT_EQ(renderer->groundHeight(10.0, 20.0), 0.0);
    EXPECT_EQ(renderer->settings().width_px, kWidth_px);
}

/// A terrain hill over [-100, 100]^2 m on a 10 m grid (two triangles per square, split along the
/// south-west to north-east diagonal), z = 20 exp(-r^2 / 60^2), one mesh per ground class: squares
/// with |x| < 10 m are a street, the rest open.
double hillZ_m(double x, double y) { return 20.0 * std::exp(-(x * x + y * y) / 3600.0); }

scene::SceneData hillScene() {
    scene::SceneData data = oneLoa();
    constexpr int kSquares = 20;
    constexpr double kStep_m = 10.0;
    for (const scene::SceneGroundClass ground : {scene::SceneGroundClass::Open, scene::SceneGroundClass::Street}) {
        const auto firstIndex = static_cast<std::uint32_t>(data.indices.size());
        float lowZ = 1e9f, highZ = -1e9f;
        for (int j = 0; j < kSquares; ++j) {
            for (int i = 0; i < kSquares; ++i) {
                const double x0 = -100.0 + i * kStep_m, y0 = -100.0 + j * kStep_m;
                const bool street = std::abs(x0 + 0.5 * kStep_m) < 10.0;
                if (street != (ground == scene::SceneGroundClass::Street)) continue;
                const auto base = static_cast<std::uint32_t>(data.vertices.size());
                const std::pair<double, double> corners[] = {{0.0, 0.0}, {kStep_m, 0.0}, {kStep_m, kStep_m}, {0.0, kStep_m}};
                for (const auto& [dx, dy] : corners) {
                    const double x = x0 + dx, y = y0 + dy, z = hillZ_m(x, y);
                    // The analytic normal: (-dz/dx, -dz/dy, 1).
                    const double k = -2.0 * z / 3600.0;
                    const glm::dvec3 n = glm::normalize(glm::dvec3(-k * x, -k * y, 1.0));
                    data.vertices.push_back({{float(x), float(y), float(z)},
                                             scene::packNormalAndFlags(float(n.x), float(n.y), float(n.z), 0u), scene::kSceneNoFeature,
                                             {0.0f, 0.0f}, 0.0f, 0u});
                    lowZ = std::min(lowZ, float(z));
                    highZ = std::max(highZ, float(z));
                }
                for (const std::uint32_t corner : {0u, 1u, 2u, 0u, 2u, 3u}) data.indices.push_back(base + corner);
            }
        }
        data.meshes.push_back({scene::kSceneNoFeature, scene::SceneKind::Terrain, scene::loaBit(1), firstIndex,
                               static_cast<std::uint32_t>(data.indices.size()) - firstIndex, -1,
                               {-100.0f, -100.0f, lowZ}, {100.0f, 100.0f, highZ}, ground});
    }
    return data;
}

/// The height of hillScene()'s mesh (not of the analytic hill) at (x, y): the plane of its triangle.
double hillMeshZ_m(double x, double y) {
    const double x0 = std::floor(x / 10.0) * 10.0, y0 = std::floor(y / 10.0) * 10.0;
    const double u = (x - x0) / 10.0, v = (y - y0) / 10.0;
    const double z00 = hillZ_m(x0, y0), z10 = hillZ_m(x0 + 10, y0), z11 = hillZ_m(x0 + 10, y0 + 10);
    const double z01 = hillZ_m(x0, y0 + 10);
    return u >= v ? z00 + u * (z10 - z00) + v * (z11 - z10) : z00 + v * (z01 - z00) + u * (z11 - z01);
}

TEST(Renderer, GroundHeightFollowsTheTerrainMesh) {
    CW_REQUIRE_GL();
    const scene::SceneFile scene = cw::test::sceneFileOf(hillScene());
    auto renderer = makeRenderer(scene, StereoMode::Mono, effects("none"));
    ASSERT_TRUE(renderer);
    const std::pair<double, double> samples[] = {{0.0, 0.0},   {3.3, -7.1}, {-45.2, 12.9}, {10.0, 10.0}, {55.5, 55.5},
                                                 {-99.0, 99.0}, {7.0, 2.0},  {2.0, 7.0},    {-0.01, 33.3}};
    for (const auto& [x, y] : samples) {
        EXPECT_NEAR(renderer->groundHeight(x, y), hillMeshZ_m(x, y), 0.01) << x << ", " << y;
    }
    EXPECT_NEAR(renderer->groundHeight(0.0, 0.0), 20.0, 0.01);
    EXPECT_EQ(renderer->groundHeight(150.0, 0.0), 0.0);  // outside the terrain
    EXPECT_EQ(renderer->groundHeight(0.0, -100.5), 0.0);
}

TEST(Renderer, TerrainShowsItsStreetsInTheStreetColour) {
    CW_REQUIRE_GL();
    const scene::SceneFile scene = cw::test::sceneFileOf(hillScene());
    auto renderer = makeRenderer(scene, StereoMode::Mono, effects("none"));
    ASSERT_TRUE(renderer);
    // Looking down from 200 m over the hill: the street runs north across the middle.
    const FrameView view = frameOf(StereoMode::Mono, lookingDown({0.0, 0.0, 200.0}));
    const FrameStats stats = renderer->render(view);
    EXPECT_GT(stats.gbufferTriangles, 700u);
    const Image image = renderer->readComposed();
    dumpImage("terrain", image);
    const Viewport viewport{0, 0, kWidth_px, kHeight_px};
    const auto pixel = [&](double x, double y) {
        const glm::dvec2 p = pixelOf(view.eyes[0], view.T_wall_city, {x, y, hillMeshZ_m(x, y)}, viewport, kHeight_px);
        return at(image, int(p.x), int(p.y));
    };
    for (const double y : {-30.0, 0.0, 30.0}) {
        const Rgb street = pixel(0.0, y);
        const Rgb open = pixel(40.0, y);
        // Asphalt: grey (no channel far from the others) and darker than the green-grey open ground.
        EXPECT_LT(std::max({street.r, street.g, street.b}) - std::min({street.r, street.g, street.b}), 12)
            << street.r << "," << street.g << "," << street.b;
        EXPECT_LT(street.sum() * 5, open.sum() * 4) << street.sum() << " vs " << open.sum();
        EXPECT_GT(open.g, open.r) << open.r << "," << open.g << "," << open.b;
        EXPECT_GT(open.g, open.b) << open.r << "," << open.g << "," << open.b;
        EXPECT_FALSE(isSky(street));
    }
    expectNoGlError();
}

}  // namespace
