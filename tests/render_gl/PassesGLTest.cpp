// The renderer's private screen passes (render/src/passes) on small synthetic inputs: SSAO on a
// ray-cast floor-and-wall G-buffer, FXAA on a hard edge, the exaggeration legend on a cleared target,
// bloom on a single bright pixel.

#include "passes/BloomPass.h"
#include "passes/FxaaPass.h"
#include "passes/LegendOverlay.h"
#include "passes/SsaoPass.h"

#include <cw/render/StereoViews.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "GlTestContext.h"

namespace {

using namespace cw::render;

// ---------------------------------------------------------------------------------------------
// A tiny ray caster that writes the G-buffer the renderer would: reversed-Z depth near / -z_view
// and octahedral view-space normals.

/// A parallelogram origin + a * edgeA + b * edgeB, a, b in [0, 1], in the world; it faces
/// cross(edgeA, edgeB).
struct Quad {
    glm::vec3 origin;
    glm::vec3 edgeA;
    glm::vec3 edgeB;
};

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Hit {
    int quad = -1;  // -1: sky
    glm::vec3 p_world{0.0f};
};

struct GBuffer {
    int width_px = 0;
    int height_px = 0;
    glm::mat4 projection{1.0f};
    std::vector<float> depth;
    std::vector<glm::vec2> normal;
    std::vector<Hit> hits;
    const Hit& hit(int x, int y) const { return hits[static_cast<std::size_t>(y * width_px + x)]; }
};

glm::vec2 octEncode(glm::vec3 n) {
    n /= std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
    if (n.z >= 0.0f) return {n.x, n.y};
    return {(1.0f - std::abs(n.y)) * (n.x >= 0.0f ? 1.0f : -1.0f), (1.0f - std::abs(n.x)) * (n.y >= 0.0f ? 1.0f : -1.0f)};
}

/// Ray casts `scene` through each pixel centre of `frustum` seen with T_view_world.
GBuffer rayCast(const Frustum& frustum, const glm::mat4& T_view_world, int width_px, int height_px,
                const std::vector<Quad>& scene) {
    GBuffer g;
    g.width_px = width_px;
    g.height_px = height_px;
    g.projection = glm::mat4(reversedZProjection(frustum));
    const auto n = static_cast<float>(frustum.near_m);
    for (int y = 0; y < height_px; ++y) {
        for (int x = 0; x < width_px; ++x) {
            const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(width_px);
            const float v = (static_cast<float>(y) + 0.5f) / static_cast<float>(height_px);
            // In view space, with z = -1, so the ray parameter is the distance -z_view.
            const glm::vec3 direction(static_cast<float>(frustum.left_m + u * (frustum.right_m - frustum.left_m)) / n,
                                      static_cast<float>(frustum.bottom_m + v * (frustum.top_m - frustum.bottom_m)) / n,
                                      -1.0f);
            float nearest = kInf;
            Hit hit;
            glm::vec3 normal_view(0.0f);
            for (std::size_t i = 0; i < scene.size(); ++i) {
                const glm::vec3 o = glm::vec3(T_view_world * glm::vec4(scene[i].origin, 1.0f));
                const glm::vec3 a = glm::mat3(T_view_world) * scene[i].edgeA;
                const glm::vec3 b = glm::mat3(T_view_world) * scene[i].edgeB;
                const glm::vec3 facing = glm::cross(a, b);
                const float denominator = glm::dot(direction, facing);
                if (denominator >= 0.0f) continue;  // parallel or seen from behind
                const float t = glm::dot(o, facing) / denominator;
                if (t <= 0.0f || t >= nearest) continue;
                // Barycentric-style coordinates of the hit in the parallelogram.
                const glm::vec3 q = direction * t - o;
                const float aa = glm::dot(a, a), ab = glm::dot(a, b), bb = glm::dot(b, b);
                const float qa = glm::dot(q, a), qb = glm::dot(q, b);
                const float det = aa * bb - ab * ab;
                const float sa = (qa * bb - qb * ab) / det;
                const float sb = (qb * aa - qa * ab) / det;
                if (sa < 0.0f || sa > 1.0f || sb < 0.0f || sb > 1.0f) continue;
                nearest = t;
                hit.quad = static_cast<int>(i);
                hit.p_world = scene[i].origin + sa * scene[i].edgeA + sb * scene[i].edgeB;
                normal_view = glm::normalize(facing);
            }
            g.hits.push_back(hit);
            g.depth.push_back(hit.quad < 0 ? 0.0f : n / nearest);
            g.normal.push_back(hit.quad < 0 ? glm::vec2(0.0f) : octEncode(normal_view));
        }
    }
    return g;
}

struct GBufferTextures {
    gl::Texture depth;
    gl::Texture normal;
};

GBufferTextures upload(const GBuffer& g) {
    GBufferTextures t{gl::createTexture2D(GL_DEPTH_COMPONENT32F, g.width_px, g.height_px, GL_NEAREST),
                      gl::createTexture2D(GL_RG16_SNORM, g.width_px, g.height_px, GL_NEAREST)};
    glTextureSubImage2D(t.depth.id(), 0, 0, 0, g.width_px, g.height_px, GL_DEPTH_COMPONENT, GL_FLOAT, g.depth.data());
    glTextureSubImage2D(t.normal.id(), 0, 0, 0, g.width_px, g.height_px, GL_RG, GL_FLOAT, g.normal.data());
    return t;
}

std::vector<float> readRed(GLuint texture, int width_px, int height_px) {
    std::vector<float> values(static_cast<std::size_t>(width_px * height_px));
    glGetTextureImage(texture, 0, GL_RED, GL_FLOAT, static_cast<GLsizei>(values.size() * sizeof(float)), values.data());
    return values;
}

// An eye 5 m above a floor, looking 20 degrees down at a wall 12 m ahead, through a wall-style
// off-axis frustum (eye below the screen centre: P21 != 0, which the reconstruction must get right).
constexpr float kEyeHeight_m = 5.0f;
constexpr float kPitch_rad = 0.35f;
constexpr float kWallDistance_m = 12.0f;
constexpr float kWallHeight_m = 4.0f;
constexpr float kRadius_m = 1.0f;
constexpr float kFar_m = 1000.0f;
constexpr int kWidth_px = 256;
constexpr int kHeight_px = 192;

Frustum offAxis() {
    Frustum f;
    f.near_m = 0.1;
    f.left_m = -0.07;
    f.right_m = 0.09;
    f.bottom_m = -0.075;
    f.top_m = 0.045;
    f.far_m = 1000.0;
    return f;
}

glm::mat4 lookingDown() {
    return glm::rotate(glm::mat4(1.0f), kPitch_rad, glm::vec3(1.0f, 0.0f, 0.0f)) *
           glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -kEyeHeight_m, 0.0f));
}

std::vector<Quad> floorAndWall() {
    return {
        {{-kFar_m, 0.0f, 0.0f}, {2.0f * kFar_m, 0.0f, 0.0f}, {0.0f, 0.0f, -kWallDistance_m}},  // floor, up
        {{-kFar_m, 0.0f, -kWallDistance_m}, {2.0f * kFar_m, 0.0f, 0.0f}, {0.0f, kWallHeight_m, 0.0f}},  // wall, +z
    };
}

struct AoStats {
    float min = kInf;
    float max = -kInf;
    double sum = 0.0;
    int count = 0;
    void add(float v) {
        min = std::min(min, v);
        max = std::max(max, v);
        sum += v;
        ++count;
    }
    double mean() const { return count ? sum / count : 0.0; }
};

}  // namespace

TEST(SsaoPass, DarkensTheCornerOfWallAndFloorButNotOpenSurfacesOrTheSky) {
    CW_REQUIRE_GL();
    auto ssao = passes::SsaoPass::create();
    const GBuffer g = rayCast(offAxis(), lookingDown(), kWidth_px, kHeight_px, floorAndWall());
    const GBufferTextures textures = upload(g);
    ssao.resize(kWidth_px, kHeight_px);
    ASSERT_EQ(ssao.aoWidth_px(), kWidth_px / 2);
    ASSERT_EQ(ssao.aoHeight_px(), kHeight_px / 2);
    const GLuint aoTexture = ssao.run(textures.depth.id(), textures.normal.id(), g.projection, kRadius_m);
    ASSERT_NE(aoTexture, 0u);
    GLint format = 0;
    glGetTextureLevelParameteriv(aoTexture, 0, GL_TEXTURE_INTERNAL_FORMAT, &format);
    EXPECT_EQ(format, GL_R8);
    const int w = ssao.aoWidth_px();
    const int h = ssao.aoHeight_px();
    const std::vector<float> ao = readRed(aoTexture, w, h);

    // Classify each half-resolution pixel by what its full-resolution texel (2x, 2y) hit.
    AoStats corner, openFloor, openWall, wallBelowSky, sky;
    for (int y = 0; y < h; ++y) {
        for (int x = 4; x < w - 4; ++x) {  // away from the image sides, where samples are lost
            const Hit& hit = g.hit(2 * x, 2 * y);
            const float value = ao[static_cast<std::size_t>(y * w + x)];
            const glm::vec3& p = hit.p_world;
            if (hit.quad < 0) sky.add(value);
            else if (hit.quad == 0 && p.z < -kWallDistance_m + 0.25f) corner.add(value);
            else if (hit.quad == 0 && p.z > -kWallDistance_m + 3.0f * kRadius_m) openFloor.add(value);
            else if (hit.quad == 1 && p.y < 0.25f) corner.add(value);
            else if (hit.quad == 1 && p.y > kWallHeight_m - 0.5f) wallBelowSky.add(value);
            else if (hit.quad == 1 && p.y > 3.0f * kRadius_m) openWall.add(value);
        }
    }
    ASSERT_GT(corner.count, 50);
    ASSERT_GT(openFloor.count, 200);
    ASSERT_GT(openWall.count, 200);
    ASSERT_GT(wallBelowSky.count, 50);
    ASSERT_GT(sky.count, 50);
    EXPECT_LT(corner.mean(), 0.8) << "the crease is occluded";
    EXPECT_LT(corner.max, 0.9);
    EXPECT_GT(openFloor.min, 0.97) << "a plane does not occlude itself, also under an off-axis projection";
    EXPECT_GT(openWall.min, 0.97);
    EXPECT_GT(wallBelowSky.min, 0.97) << "the sky never occludes";
    EXPECT_EQ(sky.min, 1.0f);

    // Deterministic, and independent of the inputs' own sampling state: the pass's sampler
    // overrides linear filtering and a depth-compare mode.
    glTextureParameteri(textures.depth.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(textures.depth.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(textures.depth.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTextureParameteri(textures.normal.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    const std::vector<float> again = readRed(ssao.run(textures.depth.id(), textures.normal.id(), g.projection, kRadius_m), w, h);
    EXPECT_EQ(again, ao);
    for (GLuint unit : {0u, 1u}) {
        GLint sampler = -1;
        glGetIntegeri_v(GL_SAMPLER_BINDING, unit, &sampler);
        EXPECT_EQ(sampler, 0) << "no sampler left on unit " << unit;
    }
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST(SsaoPass, LeavesNoHaloBehindAForegroundSilhouette) {
    CW_REQUIRE_GL();
    auto ssao = passes::SsaoPass::create();
    // A 1 m panel 3 m ahead in front of a facade 30 m ahead: facade pixels beside the panel's
    // silhouette sample the panel, 27 m closer, which the radius must ignore.
    Frustum symmetric;
    symmetric.near_m = 0.1;
    symmetric.left_m = -0.08;
    symmetric.right_m = 0.08;
    symmetric.bottom_m = -0.06;
    symmetric.top_m = 0.06;
    const std::vector<Quad> scene{
        {{-0.5f, -0.5f, -3.0f}, {1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}},
        {{-kFar_m, -kFar_m, -30.0f}, {2.0f * kFar_m, 0.0f, 0.0f}, {0.0f, 2.0f * kFar_m, 0.0f}},
    };
    const GBuffer g = rayCast(symmetric, glm::mat4(1.0f), kWidth_px, kHeight_px, scene);
    const GBufferTextures textures = upload(g);
    ssao.resize(kWidth_px, kHeight_px);
    const GLuint aoTexture = ssao.run(textures.depth.id(), textures.normal.id(), g.projection, 2.0f);
    const int w = ssao.aoWidth_px();
    const int h = ssao.aoHeight_px();
    const std::vector<float> ao = readRed(aoTexture, w, h);
    AoStats facade, panel;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            (g.hit(2 * x, 2 * y).quad == 0 ? panel : facade).add(ao[static_cast<std::size_t>(y * w + x)]);
    ASSERT_GT(panel.count, 100);
    EXPECT_GT(facade.min, 0.97);
    EXPECT_GT(panel.min, 0.97);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST(SsaoPass, ResizeFollowsTheEyeImageRoundingUp) {
    CW_REQUIRE_GL();
    auto ssao = passes::SsaoPass::create();
    ssao.resize(31, 17);
    EXPECT_EQ(ssao.aoWidth_px(), 16);
    EXPECT_EQ(ssao.aoHeight_px(), 9);
    passes::SsaoPass moved = std::move(ssao);
    EXPECT_EQ(moved.aoWidth_px(), 16);
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

// ---------------------------------------------------------------------------------------------

namespace {

struct Target {
    gl::Texture colour;
    gl::Framebuffer framebuffer;
    int width_px;
    int height_px;
};

Target makeTarget(int width_px, int height_px) {
    Target t{gl::createTexture2D(GL_RGBA8, width_px, height_px, GL_NEAREST), gl::createFramebuffer(), width_px, height_px};
    glNamedFramebufferTexture(t.framebuffer.id(), GL_COLOR_ATTACHMENT0, t.colour.id(), 0);
    return t;
}

std::vector<std::uint8_t> readRgba(const Target& t) {
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(t.width_px * t.height_px * 4));
    glGetTextureImage(t.colour.id(), 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(pixels.size()), pixels.data());
    return pixels;
}

constexpr int kFxaaSize_px = 64;

// White above the line y = 0.37 x + 12 (a shallow staircase: runs of 2-3 pixels), black below.
bool whiteAt(float x, float y) {
    return y > 0.37f * x + 12.0f;
}

bool white(int x, int y) {
    return whiteAt(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
}

/// The fraction of pixel (x, y) above the line, from 16 x 16 samples: what an ideal
/// anti-aliased edge would show.
float whiteCoverage(int x, int y) {
    int inside = 0;
    for (int j = 0; j < 16; ++j)
        for (int i = 0; i < 16; ++i)
            inside += whiteAt(static_cast<float>(x) + (static_cast<float>(i) + 0.5f) / 16.0f,
                              static_cast<float>(y) + (static_cast<float>(j) + 0.5f) / 16.0f);
    return static_cast<float>(inside) / 256.0f;
}

}  // namespace

TEST(FxaaPass, SmoothsAHardEdgeAndLeavesFlatRegionsExact) {
    CW_REQUIRE_GL();
    auto fxaa = passes::FxaaPass::create();
    std::vector<std::uint8_t> input;
    for (int y = 0; y < kFxaaSize_px; ++y)
        for (int x = 0; x < kFxaaSize_px; ++x)
            for (int c = 0; c < 4; ++c) input.push_back(white(x, y) ? 255 : 0);  // alpha: the luma
    // Linear filters on the input: the pass must not depend on the caller's texture parameters,
    // so give it nearest ones and expect bilinear behaviour anyway.
    gl::Texture ldr = gl::createTexture2D(GL_RGBA8, kFxaaSize_px, kFxaaSize_px, GL_NEAREST);
    glTextureSubImage2D(ldr.id(), 0, 0, 0, kFxaaSize_px, kFxaaSize_px, GL_RGBA, GL_UNSIGNED_BYTE, input.data());

    // Once at the origin, once as the right eye of a side-by-side target.
    const Target single = makeTarget(kFxaaSize_px, kFxaaSize_px);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, single.framebuffer.id());
    glViewport(0, 0, kFxaaSize_px, kFxaaSize_px);
    fxaa.run(ldr.id(), kFxaaSize_px, kFxaaSize_px);
    const Target sideBySide = makeTarget(2 * kFxaaSize_px, kFxaaSize_px);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, sideBySide.framebuffer.id());
    glClearColor(0.5f, 0.5f, 0.5f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glViewport(kFxaaSize_px, 0, kFxaaSize_px, kFxaaSize_px);
    fxaa.run(ldr.id(), kFxaaSize_px, kFxaaSize_px);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    GLint sampler = -1;
    glGetIntegeri_v(GL_SAMPLER_BINDING, 0, &sampler);
    EXPECT_EQ(sampler, 0) << "no sampler left on unit 0";

    const std::vector<std::uint8_t> out = readRgba(single);
    const std::vector<std::uint8_t> outRight = readRgba(sideBySide);
    auto at = [](const std::vector<std::uint8_t>& image, int width, int x, int y) {
        return image[static_cast<std::size_t>((y * width + x) * 4)];
    };
    int flatPixels = 0;
    int flatChanged = 0;
    int edgeColumns = 0;
    int smoothedColumns = 0;
    double aliasedError = 0.0;  // |image - coverage| summed over the edge pixels
    double fxaaError = 0.0;
    for (int x = 0; x < kFxaaSize_px; ++x) {
        bool smoothed = false;
        for (int y = 0; y < kFxaaSize_px; ++y) {
            const std::uint8_t value = at(out, kFxaaSize_px, x, y);
            ASSERT_EQ(value, at(outRight, 2 * kFxaaSize_px, kFxaaSize_px + x, y)) << x << "," << y;
            ASSERT_EQ(at(outRight, 2 * kFxaaSize_px, x, y), 128) << "the left eye's viewport is untouched";
            bool flat = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    if (white(std::clamp(x + dx, 0, kFxaaSize_px - 1), std::clamp(y + dy, 0, kFxaaSize_px - 1)) != white(x, y))
                        flat = false;
            if (flat) {
                ++flatPixels;
                if (value != (white(x, y) ? 255 : 0)) ++flatChanged;
            } else {
                if (value > 2 && value < 253) smoothed = true;
                const double coverage = whiteCoverage(x, y);
                aliasedError += std::abs((white(x, y) ? 1.0 : 0.0) - coverage);
                fxaaError += std::abs(value / 255.0 - coverage);
            }
        }
        if (x >= 2 && x < kFxaaSize_px - 2) {
            ++edgeColumns;
            if (smoothed) ++smoothedColumns;
        }
    }
    EXPECT_GT(flatPixels, kFxaaSize_px * kFxaaSize_px / 2);
    EXPECT_EQ(flatChanged, 0) << "pixels with a flat neighbourhood stay exact";
    EXPECT_GE(smoothedColumns, edgeColumns * 9 / 10) << "the edge gets intermediate values along its length";
    // The console variant blurs along the edge rather than estimating coverage: about 0.78 here.
    EXPECT_LT(fxaaError, 0.85 * aliasedError) << "closer to the true pixel coverage than the staircase";
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

// ---------------------------------------------------------------------------------------------

namespace {

struct Box {
    int minX = 1 << 30, minY = 1 << 30, maxX = -1, maxY = -1;
    int changed = 0;
    int brightest = 0;
    int width() const { return maxX - minX + 1; }
    int height() const { return maxY - minY + 1; }
};

constexpr std::uint8_t kClearGrey = 128;

/// Clears `t` to opaque grey, draws the legend into the viewport, and bounds what changed.
Box drawLegend(passes::LegendOverlay& legend, const Target& t, int x, int y, int w, int h,
               std::vector<std::uint8_t>* pixelsOut = nullptr) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, t.framebuffer.id());
    glViewport(0, 0, t.width_px, t.height_px);
    glClearColor(kClearGrey / 255.0f, kClearGrey / 255.0f, kClearGrey / 255.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    legend.draw(x, y, w, h);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    const std::vector<std::uint8_t> pixels = readRgba(t);
    Box box;
    for (int py = 0; py < t.height_px; ++py) {
        for (int px = 0; px < t.width_px; ++px) {
            const std::uint8_t* p = &pixels[static_cast<std::size_t>((py * t.width_px + px) * 4)];
            if (p[0] == kClearGrey && p[1] == kClearGrey && p[2] == kClearGrey && p[3] == 255) continue;
            ++box.changed;
            box.minX = std::min(box.minX, px);
            box.minY = std::min(box.minY, py);
            box.maxX = std::max(box.maxX, px);
            box.maxY = std::max(box.maxY, py);
            box.brightest = std::max(box.brightest, static_cast<int>(p[0]));
        }
    }
    if (pixelsOut) *pixelsOut = pixels;
    return box;
}

}  // namespace

TEST(LegendOverlay, DrawsAPanelInTheLowerLeftThatGrowsWithTheText) {
    CW_REQUIRE_GL();
    auto legend = passes::LegendOverlay::create();
    const Target target = makeTarget(640, 360);

    const Box empty = drawLegend(legend, target, 0, 0, 640, 360);
    EXPECT_EQ(empty.changed, 0) << "no text, no panel";

    legend.setText("Landmarks x1.6");
    std::vector<std::uint8_t> first;
    const Box shortText = drawLegend(legend, target, 0, 0, 640, 360, &first);
    ASSERT_GT(shortText.changed, 500);
    EXPECT_EQ(legend.panelWidth_px(), shortText.width());
    EXPECT_EQ(legend.panelHeight_px(), shortText.height());
    EXPECT_GE(shortText.minX, 4);
    EXPECT_GE(shortText.minY, 4);
    EXPECT_LT(shortText.maxX, 640 / 2);
    EXPECT_LT(shortText.maxY, 360 / 6) << "text height follows the viewport height (2.5 %)";
    EXPECT_GT(shortText.brightest, 220) << "light text on the dark panel";

    std::vector<std::uint8_t> again;
    drawLegend(legend, target, 0, 0, 640, 360, &again);
    EXPECT_EQ(again, first) << "deterministic";

    legend.setText("Landmarks enlarged with distance (up to 1.6\u00d7)");
    const Box longText = drawLegend(legend, target, 0, 0, 640, 360);
    EXPECT_GT(longText.width(), shortText.width() + 100);
    EXPECT_EQ(longText.minX, shortText.minX);
    EXPECT_EQ(longText.minY, shortText.minY);
    EXPECT_EQ(longText.height(), shortText.height()) << "one line: the height does not depend on the text";

    // The right eye of a side-by-side target, twice as tall: its own corner, larger, clipped to it.
    const Target tall = makeTarget(1280, 720);
    const Box rightEye = drawLegend(legend, tall, 640, 0, 640, 720);
    EXPECT_GE(rightEye.minX, 640 + 4);
    EXPECT_GT(rightEye.height(), longText.height() * 3 / 2);
    EXPECT_LT(rightEye.maxY, 720 / 6);
    legend.setText(std::string(400, 'W'));
    const Box clipped = drawLegend(legend, tall, 0, 0, 640, 720);
    EXPECT_EQ(clipped.maxX, 639) << "a panel wider than the viewport stops at its edge";

    GLboolean blend = GL_TRUE;
    glGetBooleanv(GL_BLEND, &blend);
    EXPECT_EQ(blend, GL_FALSE);
    GLint viewport[4] = {};
    glGetIntegerv(GL_VIEWPORT, viewport);
    EXPECT_EQ(viewport[2], 640) << "the viewport is left at the one given";
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

// ---------------------------------------------------------------------------------------------
// Bloom: an RGBA16F image through its own framebuffer, as the lighting pass leaves it.

namespace {

struct HdrTarget {
    gl::Texture colour;
    gl::Framebuffer framebuffer;
    int width_px = 0;
    int height_px = 0;
};

/// An RGBA16F target holding `pixels` (rgb per pixel, row 0 at the bottom; alpha 1).
HdrTarget hdrTarget(int width_px, int height_px, const std::vector<glm::vec3>& pixels) {
    HdrTarget t{gl::createTexture2D(GL_RGBA16F, width_px, height_px, GL_NEAREST), gl::createFramebuffer(), width_px,
                height_px};
    std::vector<glm::vec4> rgba;
    for (const glm::vec3& p : pixels) rgba.emplace_back(p, 1.0f);
    glTextureSubImage2D(t.colour.id(), 0, 0, 0, width_px, height_px, GL_RGBA, GL_FLOAT, rgba.data());
    glNamedFramebufferTexture(t.framebuffer.id(), GL_COLOR_ATTACHMENT0, t.colour.id(), 0);
    return t;
}

std::vector<glm::vec4> readHdr(const HdrTarget& t) {
    std::vector<glm::vec4> pixels(static_cast<std::size_t>(t.width_px * t.height_px));
    glGetTextureImage(t.colour.id(), 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(pixels.size() * sizeof(glm::vec4)),
                      pixels.data());
    return pixels;
}

constexpr int kBloomWidth_px = 96;
constexpr int kBloomHeight_px = 80;

std::size_t bloomIndex(int x, int y) { return static_cast<std::size_t>(y * kBloomWidth_px + x); }

}  // namespace

TEST(BloomPass, ResizeBuildsAHalfSizeChainOfAtMostFiveLevels) {
    CW_REQUIRE_GL();
    auto bloom = passes::BloomPass::create();
    EXPECT_EQ(bloom.levels(), 0);
    bloom.resize(960, 1080);
    ASSERT_EQ(bloom.levels(), 5);
    EXPECT_EQ(bloom.levelWidth_px(0), 480);
    EXPECT_EQ(bloom.levelHeight_px(0), 540);
    EXPECT_EQ(bloom.levelWidth_px(4), 30);
    EXPECT_EQ(bloom.levelHeight_px(4), 34);
    bloom.resize(kBloomWidth_px, kBloomHeight_px);  // 48x40, 24x20, 12x10, 6x5, then 3x3 is too small
    EXPECT_EQ(bloom.levels(), 4);
    bloom.resize(5, 3);
    EXPECT_EQ(bloom.levels(), 1) << "a tiny image still gets its half-size level";
    EXPECT_EQ(bloom.levelWidth_px(0), 3);
    EXPECT_EQ(bloom.levelHeight_px(0), 2);
}

TEST(BloomPass, ABrightPixelGlowsIntoItsNeighboursWithBoundedEnergy) {
    CW_REQUIRE_GL();
    const passes::BloomParameters parameters;
    auto bloom = passes::BloomPass::create(parameters);
    bloom.resize(kBloomWidth_px, kBloomHeight_px);
    // One sun-disc pixel on black (on a grey ground the faint outer glow would be below half-float
    // resolution).
    const glm::vec3 ground(0.0f);
    const glm::vec3 sun(20.0f, 18.0f, 15.0f);
    const int sunX = 41, sunY = 37;
    std::vector<glm::vec3> pixels(static_cast<std::size_t>(kBloomWidth_px * kBloomHeight_px), ground);
    pixels[bloomIndex(sunX, sunY)] = sun;
    const HdrTarget off = hdrTarget(kBloomWidth_px, kBloomHeight_px, pixels);
    const HdrTarget on = hdrTarget(kBloomWidth_px, kBloomHeight_px, pixels);
    bloom.run(on.colour.id(), on.framebuffer.id());
    ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    const std::vector<glm::vec4> before = readHdr(off);
    const std::vector<glm::vec4> after = readHdr(on);
    const auto red = [](const std::vector<glm::vec4>& image, int x, int y) { return image[bloomIndex(x, y)].r; };

    // Without the pass the neighbours are black; with it they are lit, the nearer more.
    for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -2}, std::pair{3, 3}}) {
        SCOPED_TRACE(testing::Message() << "neighbour " << dx << "," << dy);
        EXPECT_EQ(red(before, sunX + dx, sunY + dy), 0.0f);
        EXPECT_GT(red(after, sunX + dx, sunY + dy), 1e-5f);
    }
    EXPECT_GT(red(after, sunX + 1, sunY), red(after, sunX + 6, sunY));
    EXPECT_GT(red(after, sunX + 6, sunY), red(before, sunX + 6, sunY)) << "the glow reaches several pixels";
    EXPECT_GE(red(after, sunX, sunY), red(before, sunX, sunY)) << "the bright pixel keeps its own light";

    // Energy: what was added is at most `intensity` times the light above the threshold, finite,
    // with alpha untouched, and nothing darkens.
    double added = 0.0;
    for (std::size_t i = 0; i < after.size(); ++i) {
        const glm::vec4 a = after[i];
        ASSERT_TRUE(std::isfinite(a.r) && std::isfinite(a.g) && std::isfinite(a.b)) << "pixel " << i;
        ASSERT_EQ(a.a, 1.0f) << "pixel " << i;
        ASSERT_GE(a.r, before[i].r) << "pixel " << i;
        added += static_cast<double>(a.r - before[i].r);
    }
    EXPECT_GT(added, 0.0);
    EXPECT_LE(added, 1.05 * parameters.intensity * (sun.r - parameters.threshold)) << "added red light";
}

TEST(BloomPass, ABrightDiscAddsAboutTheIntensityOfItsLightAboveTheThreshold) {
    CW_REQUIRE_GL();
    const passes::BloomParameters parameters;
    auto bloom = passes::BloomPass::create(parameters);
    bloom.resize(kBloomWidth_px, kBloomHeight_px);
    // A 10 x 10 patch of radiance 4 (the knee passes brightness - threshold = 3 of it): unlike a lone
    // pixel, whose light the first half-size box averages below the threshold, it blooms with nearly
    // the full intensity.
    const float radiance = 4.0f;
    std::vector<glm::vec3> pixels(static_cast<std::size_t>(kBloomWidth_px * kBloomHeight_px), glm::vec3(0.0f));
    for (int y = 35; y < 45; ++y)
        for (int x = 43; x < 53; ++x) pixels[bloomIndex(x, y)] = glm::vec3(radiance);
    const HdrTarget image = hdrTarget(kBloomWidth_px, kBloomHeight_px, pixels);
    bloom.run(image.colour.id(), image.framebuffer.id());
    double added = 0.0;
    const std::vector<glm::vec4> after = readHdr(image);
    for (std::size_t i = 0; i < after.size(); ++i) added += static_cast<double>(after[i].r - pixels[i].r);
    const double aboveThreshold = 100.0 * (radiance - parameters.threshold);
    EXPECT_GT(added, 0.6 * parameters.intensity * aboveThreshold);
    EXPECT_LT(added, 1.05 * parameters.intensity * aboveThreshold);
    EXPECT_GT(after[bloomIndex(40, 40)].r, 0.0f) << "light beyond the patch's edge";
}

TEST(BloomPass, KeepsABlackImageBlackAndContainsNaNAndInfinity) {
    CW_REQUIRE_GL();
    auto bloom = passes::BloomPass::create();
    bloom.resize(kBloomWidth_px, kBloomHeight_px);
    std::vector<glm::vec3> black(static_cast<std::size_t>(kBloomWidth_px * kBloomHeight_px), glm::vec3(0.0f));
    const HdrTarget dark = hdrTarget(kBloomWidth_px, kBloomHeight_px, black);
    bloom.run(dark.colour.id(), dark.framebuffer.id());
    for (const glm::vec4& p : readHdr(dark)) ASSERT_EQ(glm::vec3(p), glm::vec3(0.0f));
    // Sunlit walls and sky (below threshold - knee) do not bloom at all: the image stays exact.
    const std::vector<glm::vec3> dim(black.size(), glm::vec3(0.45f, 0.4f, 0.3f));
    const HdrTarget plain = hdrTarget(kBloomWidth_px, kBloomHeight_px, dim);
    const std::vector<glm::vec4> plainBefore = readHdr(plain);
    bloom.run(plain.colour.id(), plain.framebuffer.id());
    EXPECT_EQ(readHdr(plain), plainBefore);

    // A NaN pixel (a broken normal upstream) spreads nothing; an infinite one (a division by zero)
    // blooms as a bright but finite one.
    const std::size_t nan = bloomIndex(10, 10), inf = bloomIndex(70, 60);
    std::vector<glm::vec3> broken = black;
    broken[nan] = glm::vec3(std::numeric_limits<float>::quiet_NaN());
    const HdrTarget withNaN = hdrTarget(kBloomWidth_px, kBloomHeight_px, broken);
    bloom.run(withNaN.colour.id(), withNaN.framebuffer.id());
    const std::vector<glm::vec4> afterNaN = readHdr(withNaN);
    for (std::size_t i = 0; i < afterNaN.size(); ++i) {
        if (i != nan) {
            ASSERT_EQ(glm::vec3(afterNaN[i]), glm::vec3(0.0f)) << "pixel " << i;
        }
    }

    broken = black;
    broken[inf] = glm::vec3(kInf);
    const HdrTarget withInf = hdrTarget(kBloomWidth_px, kBloomHeight_px, broken);
    bloom.run(withInf.colour.id(), withInf.framebuffer.id());
    const std::vector<glm::vec4> after = readHdr(withInf);
    int litPixels = 0;
    for (std::size_t i = 0; i < after.size(); ++i) {
        if (i == inf) continue;  // it stays what it was
        const glm::vec4 p = after[i];
        ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b)) << "pixel " << i;
        ASSERT_LT(p.r, 1.0f) << "pixel " << i;
        litPixels += p.r > 0.0f;
    }
    EXPECT_GT(litPixels, 10) << "the infinite pixel blooms as a very bright one";
}
