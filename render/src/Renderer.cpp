#include <cw/render/Renderer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <span>

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <cw/core/Error.h>
#include <cw/render/FrustumCulling.h>

#include "DepthProbe.h"
#include "GBuffer.h"
#include "GpuScene.h"
#include "GpuTimer.h"
#include "LightingPass.h"
#include "ShadowCascades.h"
#include "ShadowMaps.h"
#include "TerrainHeights.h"
#include "StereoComposer.h"
#include "gl/GlProgram.h"
#include "passes/BloomPass.h"
#include "passes/FxaaPass.h"
#include "passes/LegendOverlay.h"
#include "passes/SsaoPass.h"

namespace cw::render {
namespace {

using detail::DrawRange;
using detail::GBuffer;
using detail::GpuScene;

// G-buffer program uniform locations (gbuffer.vert.glsl / gbuffer.frag.glsl).
constexpr GLint kClipFromCity = 0;
constexpr GLint kViewFromCityNormal = 1;
constexpr GLint kDitherMode = 2;
constexpr GLint kLoaBlend = 3;
constexpr GLint kClip = 4;

// The sun's shadow reaches three times the camera height (see shadowDistance_m); the first split
// starts at a fifth of the height, nearer than which a view rarely shows ground.
constexpr double kShadowNearPerHeight = 0.2;
// Cascade split blend between logarithmic (1) and uniform (0).
constexpr double kShadowSplitLambda = 0.7;
// Normal offset of shadow lookups, in texels of the cascade.
constexpr double kShadowNormalOffset_texels = 1.5;
// The SSAO radius in city metres: a storey.
constexpr double kSsaoRadius_m = 3.0;
// Fog: 1 - exp(-0.3) = 26 % at one scene radius, 45 % at two (the far edge of a default view).
constexpr double kFogOpticalDepthPerRadius = 0.3;
// The legend shows while a landmark is enlarged by more than this, or names the one pointed at.
constexpr double kLegendMinScale = 1.005;

/// RendererSettings::timePasses: the wall time from one mark to the next, the GL having finished
/// everything before each mark. Off, it does nothing.
class PassClock {
public:
    void start(bool enabled) noexcept {
        m_enabled = enabled;
        if (!m_enabled) return;
        glFinish();
        m_last = std::chrono::steady_clock::now();
    }
    void mark(FrameStats& stats, Pass pass) noexcept {
        if (!m_enabled) return;
        glFinish();
        const auto now = std::chrono::steady_clock::now();
        stats.pass_ms[static_cast<std::size_t>(pass)] += std::chrono::duration<double, std::milli>(now - m_last).count();
        m_last = now;
    }

private:
    bool m_enabled = false;
    std::chrono::steady_clock::time_point m_last;
};

bool showsLegend(const FrameView& view) { return view.legendMaxScale > kLegendMinScale || !view.pointedLandmark.empty(); }

/// One eye's targets; eyes of one size share them (drawn one after the other).
struct EyeTargets {
    GBuffer gbuffer;
    std::optional<passes::SsaoPass> ssao;
    std::optional<passes::BloomPass> bloom;
};

/// A composed output of one size and its eyes' targets. A wall whose screens differ in size keeps
/// one per size (up to kMaxOutputSurfaces), so rendering its screens in turn reallocates nothing.
struct OutputSurface {
    detail::StereoComposer composer;
    std::vector<std::unique_ptr<EyeTargets>> targets;
};
constexpr std::size_t kMaxOutputSurfaces = 4;

/// What one set of shadow maps (detail::ShadowMaps::addSet()) holds: it is drawn again only when
/// the light volumes, the LOA or the landmark instances of a frame differ from all sets'. A wall
/// draws each screen in turn with cascades fitted to that screen's eyes, so each screen keeps a
/// set (up to kMaxShadowSets): a still view redraws no shadow, and screens whose cascades are the
/// same share one.
struct ShadowSet {
    bool valid = false;
    std::uint32_t level = 0;
    std::vector<glm::dmat4> clips;
    std::vector<LandmarkInstance> landmarks;
    std::uint64_t lastUsed = 0;  // the frame counter when it was last drawn or read
};
constexpr std::size_t kMaxShadowSets = 4;

/// What one LOA contributes to the G-buffer pass of a frame.
struct LoaPass {
    std::uint32_t level = 1;
    int ditherMode = 0;       // gbuffer.frag.glsl uDitherMode
    DrawRange singleSided;    // back faces culled, no clip zone reached
    DrawRange abstract;       // as singleSided, clusters with no textured surface: the untextured program
    DrawRange farField;       // as singleSided, beyond farFieldFrom_m(): the far-field program
    DrawRange doubleSided;    // clusters of clipped materials reaching into a clip zone
};

struct EyeFrame {
    Eye eye = Eye::Mono;
    const EyeView* view = nullptr;
    glm::dmat4 T_eye_city{1.0};
    glm::dmat4 projection{1.0};
    glm::dmat4 clip_city{1.0};
    double scale = 1.0;  // wall metres per city metre
};

glm::mat3 rotationOf(const glm::dmat4& T, double scale) { return glm::mat3(glm::dmat3(T) / scale); }

// Where a metre of facade covers fewer pixels than this, a window column (2.5 m) is two or three:
// a tile's mean colour is then what its mipmap would show, and the far-field program (facades.glsl
// CW_FAR_FIELD) saves the tile's fetch and the detail maps. The overview of LOA 0 at 1920x1080
// costs 1.18x the untextured frame with it, 1.52x without (synthetic:berlin, llvmpipe).
constexpr double kFarFieldPixelsPerMetre = 1.0;

// The distance from the head (city metres) where the far field starts for all `eyes`: set by the
// sharpest eye (the most pixels per radian). A metre at distance d subtends 1/d radians whatever
// the wall's scale.
double farFieldFrom_m(std::span<const EyeFrame> eyes, const RendererSettings& settings) {
    double pixelsPerRadian = 0.0;
    for (const EyeFrame& eye : eyes) {
        const Frustum& frustum = eye.view->frustum;
        const double height_m = frustum.top_m - frustum.bottom_m;
        const Viewport viewport = eyeViewport(settings.stereo, eye.eye, settings.width_px, settings.height_px);
        if (height_m > 0.0 && frustum.near_m > 0.0)
            pixelsPerRadian = std::max(pixelsPerRadian, viewport.height_px * frustum.near_m / height_m);
    }
    return pixelsPerRadian > 0.0 ? pixelsPerRadian / kFarFieldPixelsPerMetre : std::numeric_limits<double>::infinity();
}

// `settings` checked (throws cw::Error naming what is wrong), with the cascades clamped to 2..max.
RendererSettings checkedSettings(RendererSettings settings) {
    if (settings.width_px <= 0 || settings.height_px <= 0) {
        throw Error("renderer", "output size " + std::to_string(settings.width_px) + "x" +
                                    std::to_string(settings.height_px) + " is not positive");
    }
    if ((settings.stereo == StereoMode::SideBySide && settings.width_px < 2) ||
        (settings.stereo == StereoMode::TopBottom && settings.height_px < 2)) {
        throw Error("renderer", "output size " + std::to_string(settings.width_px) + "x" +
                                    std::to_string(settings.height_px) + " is too small to split between two eyes");
    }
    if (settings.shadowMapSize_px < 256 || settings.shadowMapSize_px > 8192) {
        throw Error("renderer",
                    "shadow map size " + std::to_string(settings.shadowMapSize_px) + " is outside 256 to 8192");
    }
    const glm::dvec3 sun = settings.sunDirection_city;
    if (!(glm::length(sun) > 0.0) || !std::isfinite(sun.x + sun.y + sun.z)) {
        throw Error("renderer", "the sun direction is zero or not finite");
    }
    settings.shadowCascades = std::clamp(settings.shadowCascades, 2, detail::kMaxShadowCascades);
    return settings;
}

}  // namespace

struct Renderer::Impl {
    RendererSettings settings;
    GpuScene scene;
    detail::TerrainHeights terrain;  // groundHeight(): empty without terrain meshes
    detail::LightingPass lighting;
    std::optional<detail::TonemapPass> tonemap;  // when lighting does not tone map itself (bloom)
    std::vector<std::unique_ptr<OutputSurface>> surfaces;  // the current one first
    std::optional<detail::ShadowMaps> shadowMaps;
    std::optional<passes::FxaaPass> fxaa;
    std::optional<passes::LegendOverlay> legend;
    std::optional<passes::LegendOverlay> status;  // tracking faults; created on first use
    bool statusFailed = false;                    // ... and not tried again after a failure
    gl::Program gbufferProgram;
    gl::Program gbufferAbstractProgram;  // CW_NO_TEXTURES, for Cluster::textured false (with textures on)
    gl::Program gbufferDiscardProgram;
    gl::Program gbufferFarProgram;
    detail::GpuTimer timer;
    PassClock passClock;
    glm::dvec3 sun_city{0.0, 0.0, 1.0};
    double fogDensity_perCity_m = 0.0;
    std::string legendText;
    std::string legendScratch;  // this frame's legend, compared with legendText
    std::optional<detail::DepthProbe> depthProbe;  // comfort stereo's focus; made at the first request
    bool probing = false;
    // Per-frame scratch, kept so that a frame allocates nothing once warm.
    std::vector<DrawCommand> culled;
    std::vector<EyeFrame> eyes;
    std::vector<glm::dmat4> clips;
    std::vector<LoaPass> loaPasses;
    std::vector<DrawRange> shadowRanges;         // per cascade: without clip zones
    std::vector<DrawRange> shadowClippedRanges;  // per cascade: clusters reaching into a clip zone
    std::vector<glm::dmat4> shadowClips;
    std::vector<detail::ShadowCascade> cascades;
    std::vector<detail::CascadeEye> cascadeEyes;
    // What each set of shadow maps holds, and the set this frame reads.
    std::vector<ShadowSet> shadowSets;
    std::size_t shadowSet = 0;
    bool shadowsReused = false;
    std::uint64_t frameCounter = 0;

    Impl(RendererSettings settings_, GpuScene scene_, detail::LightingPass lighting_, detail::StereoComposer composer_)
        : settings(std::move(settings_)), scene(std::move(scene_)), lighting(std::move(lighting_)) {
        surfaces.push_back(std::make_unique<OutputSurface>(OutputSurface{std::move(composer_), {}}));
    }

    OutputSurface& surface() noexcept { return *surfaces.front(); }
    const OutputSurface& surface() const noexcept { return *surfaces.front(); }
    detail::StereoComposer& composer() noexcept { return surface().composer; }
    const detail::StereoComposer& composer() const noexcept { return surface().composer; }

    void allocateTargets();
    double prepareShadows(const FrameView& view, const glm::dvec3& head_city, std::uint32_t level);
    std::size_t chooseShadowSet();
    EyeTargets& targetsFor(const Viewport& viewport);
    void drawGeometry(const EyeFrame& eye, FrameStats& stats);
    void finishEye(const EyeFrame& eye, EyeTargets& targets, std::span<const detail::ShadowCascade> cascades,
                   double shadowFar_m, const FrameView& view, FrameStats& stats);
};

// Throws cw::Error when the SSAO or bloom programs do not build.
void Renderer::Impl::allocateTargets() {
    std::vector<Viewport> sizes;
    for (const Eye eye : eyesOf(settings.stereo)) {
        const Viewport viewport = eyeViewport(settings.stereo, eye, settings.width_px, settings.height_px);
        const bool known = std::any_of(sizes.begin(), sizes.end(), [&](const Viewport& size) {
            return size.width_px == viewport.width_px && size.height_px == viewport.height_px;
        });
        if (!known) sizes.push_back(viewport);
    }
    std::vector<std::unique_ptr<EyeTargets>>& targets = surface().targets;
    targets.clear();
    for (const Viewport& size : sizes) {
        auto eyeTargets =
            std::make_unique<EyeTargets>(EyeTargets{GBuffer(size.width_px, size.height_px), std::nullopt, std::nullopt});
        if (settings.effects.ssao) {
            eyeTargets->ssao = passes::SsaoPass::create();
            eyeTargets->ssao->resize(size.width_px, size.height_px);
        }
        if (settings.effects.bloom) {
            eyeTargets->bloom = passes::BloomPass::create();
            eyeTargets->bloom->resize(size.width_px, size.height_px);
        }
        targets.push_back(std::move(eyeTargets));
    }
}

EyeTargets& Renderer::Impl::targetsFor(const Viewport& viewport) {
    const std::vector<std::unique_ptr<EyeTargets>>& targets = surface().targets;
    for (const auto& eyeTargets : targets)
        if (eyeTargets->gbuffer.width_px() == viewport.width_px &&
            eyeTargets->gbuffer.height_px() == viewport.height_px)
            return *eyeTargets;
    return *targets.front();  // unreachable: allocateTargets() made one per eye size
}

std::unique_ptr<Renderer> Renderer::create(const scene::SceneFile& scene, const RendererSettings& settingsIn) {
    const RendererSettings settings = checkedSettings(settingsIn);
    GpuScene gpuScene = GpuScene::create(scene);
    detail::LightingPass lighting = detail::LightingPass::create(settings.effects, settings.shadowCascades);
    detail::StereoComposer composer =
        detail::StereoComposer::create(settings.stereo, settings.width_px, settings.height_px);
    auto impl = std::make_unique<Impl>(settings, std::move(gpuScene), std::move(lighting), std::move(composer));
    if (!impl->lighting.tonemaps()) impl->tonemap = detail::TonemapPass::create(settings.effects);

    // Without textures a variant of its own, not a uniform: the textured path costs nothing then.
    std::vector<std::string> defines;
    if (!settings.effects.textures) defines.emplace_back("CW_NO_TEXTURES");
    impl->gbufferProgram = gl::buildProgram("gbuffer.vert.glsl", "gbuffer.frag.glsl", defines);
    // A software rasterizer runs every branch of a shader, so the textured program costs its
    // texture fetches on abstract surfaces too (LOA 1 of synthetic:small: 93 against 38 ms of
    // G-buffer per stereo frame): clusters without a textured surface get the untextured one.
    if (settings.effects.textures)
        impl->gbufferAbstractProgram =
            gl::buildProgram("gbuffer.vert.glsl", "gbuffer.frag.glsl", std::vector<std::string>{"CW_NO_TEXTURES"});
    defines.emplace_back("CW_FAR_FIELD");
    impl->gbufferFarProgram = gl::buildProgram("gbuffer.vert.glsl", "gbuffer.frag.glsl", defines);
    defines.back() = "CW_DISCARD";
    impl->gbufferDiscardProgram = gl::buildProgram("gbuffer.vert.glsl", "gbuffer.frag.glsl", defines);

    if (settings.effects.shadows) {
        impl->shadowMaps = detail::ShadowMaps::create(settings.shadowMapSize_px, settings.shadowCascades);
        impl->shadowSets.resize(1);
    }
    if (settings.effects.fxaa) impl->fxaa = passes::FxaaPass::create();
    if (settings.effects.legend) impl->legend = passes::LegendOverlay::create();
    impl->allocateTargets();

    impl->terrain = detail::TerrainHeights::build(scene);
    impl->sun_city = glm::normalize(settings.sunDirection_city);
    std::unique_ptr<Renderer> renderer(new Renderer(std::move(impl)));
    renderer->m_impl->fogDensity_perCity_m = kFogOpticalDepthPerRadius / std::max(200.0, renderer->sceneRadius_m());
    return renderer;
}

Renderer::Renderer(std::unique_ptr<Impl> impl) noexcept : m_impl(std::move(impl)) {}
Renderer::~Renderer() = default;

const RendererSettings& Renderer::settings() const noexcept { return m_impl->settings; }

Renderer::TextureStats Renderer::textureStats() const noexcept {
    const detail::SceneTextures& textures = m_impl->scene.textures();
    return {textures.materials(), textures.layers(), static_cast<double>(textures.bytes()) / (1024.0 * 1024.0)};
}

double Renderer::groundHeight(double x_m, double y_m) const noexcept { return m_impl->terrain.heightAt(x_m, y_m); }

glm::dvec3 Renderer::sceneCentre_m() const noexcept {
    const Aabb& bounds = m_impl->scene.bounds();
    if (bounds.empty()) return glm::dvec3(0.0);
    return 0.5 * (glm::dvec3(bounds.min_m) + glm::dvec3(bounds.max_m));
}

double Renderer::sceneRadius_m() const noexcept {
    const Aabb& bounds = m_impl->scene.bounds();
    if (bounds.empty()) return 100.0;
    return std::max(0.5 * glm::distance(glm::dvec3(bounds.min_m), glm::dvec3(bounds.max_m)), 1.0);
}

void Renderer::resize(int width_px, int height_px) {
    if (width_px <= 0 || height_px <= 0) return;
    Impl& d = *m_impl;
    if (width_px == d.settings.width_px && height_px == d.settings.height_px) return;
    d.settings.width_px = width_px;
    d.settings.height_px = height_px;
    const auto cached = std::find_if(d.surfaces.begin(), d.surfaces.end(), [&](const auto& surface) {
        return surface->composer.width_px() == width_px && surface->composer.height_px() == height_px;
    });
    if (cached != d.surfaces.end()) {
        std::rotate(d.surfaces.begin(), cached, cached + 1);  // make it current, keep the others' order
        return;
    }
    std::optional<detail::StereoComposer> composer;
    if (d.surfaces.size() < kMaxOutputSurfaces) {
        try {
            composer = detail::StereoComposer::create(d.settings.stereo, width_px, height_px);
        } catch (const Error&) {
            // The anaglyph program compiled at create(); should it fail now, reuse a surface below.
        }
    }
    if (composer) {
        d.surfaces.insert(d.surfaces.begin(), std::make_unique<OutputSurface>(OutputSurface{std::move(*composer), {}}));
    } else {
        // Full (or the program would not build again): the least recently used surface is resized.
        std::rotate(d.surfaces.begin(), d.surfaces.end() - 1, d.surfaces.end());
        d.composer().resize(width_px, height_px);
    }
    try {
        d.allocateTargets();
    } catch (const Error& failure) {
        // The SSAO and bloom programs compiled at create(); should they fail now, draw without them.
        std::fprintf(stderr, "citywall: renderer: %s; SSAO and bloom off\n", failure.what());
        d.settings.effects.ssao = false;
        d.settings.effects.bloom = false;
        d.allocateTargets();  // builds no program without SSAO and bloom, so it does not throw
    }
}

/// Fits this frame's cascades and, unless the maps already hold them (same light volumes, LOA and
/// landmark instances as when they were drawn), culls each cascade into the frame's commands.
/// Returns the shadowed view distance, city metres (0 without shadows).
double Renderer::Impl::prepareShadows(const FrameView& view, const glm::dvec3& head_city, std::uint32_t level) {
    cascades.clear();
    shadowRanges.clear();
    shadowClippedRanges.clear();
    shadowClips.clear();
    shadowsReused = false;
    if (!shadowMaps) return 0.0;
    // Above the ground under the head: over a hill the cascades fit what is near, not sea level.
    const double height_m = head_city.z - terrain.heightAt(head_city.x, head_city.y);
    const double shadowFar_m = detail::shadowDistance_m(height_m);
    const double viewNear_m = eyes.front().view->frustum.near_m / eyes.front().scale;
    Aabb casters = scene.casterBounds(level);
    if (casters.empty()) casters = Aabb{glm::vec3(0.0f), glm::vec3(0.0f)};
    detail::CascadeSettings cascadeSettings;
    cascadeSettings.cascades = shadowMaps->cascades();
    cascadeSettings.lambda = kShadowSplitLambda;
    cascadeSettings.mapSize_px = shadowMaps->size_px();
    cascadeSettings.towardSun_city = sun_city;
    cascadeSettings.far_m = shadowFar_m;
    cascadeSettings.near_m =
        std::min(std::max(viewNear_m, kShadowNearPerHeight * std::abs(height_m)), 0.5 * shadowFar_m);
    cascadeSettings.casterMin_m = glm::dvec3(casters.min_m);
    cascadeSettings.casterMax_m = glm::dvec3(casters.max_m);
    cascadeEyes.clear();
    for (const EyeFrame& eye : eyes) cascadeEyes.push_back({eye.T_eye_city, eye.view->frustum});
    detail::fitCascades(cascadeEyes, cascadeSettings, cascades);
    for (const detail::ShadowCascade& cascade : cascades) shadowClips.push_back(cascade.clip_city);

    const std::size_t landmarkCount = std::min(view.landmarks.size(), kMaxDynamicLandmarks);
    const auto holdsThisFrame = [&](const ShadowSet& set) {
        return set.valid && set.level == level && set.clips == shadowClips && set.landmarks.size() == landmarkCount &&
               (landmarkCount == 0 ||
                std::memcmp(view.landmarks.data(), set.landmarks.data(), landmarkCount * sizeof(LandmarkInstance)) == 0);
    };
    const auto held = std::find_if(shadowSets.begin(), shadowSets.end(), holdsThisFrame);
    if (held != shadowSets.end()) {
        shadowsReused = true;
        shadowSet = static_cast<std::size_t>(held - shadowSets.begin());
        held->lastUsed = frameCounter;
        return shadowFar_m;
    }
    shadowSet = chooseShadowSet();

    const SceneLayout& layout = scene.layout();
    for (const glm::dmat4& clip : shadowClips) {
        cullLoa(layout, level, std::span(&clip, 1), culled, ClipDepth::ZeroToOne);
        DrawRange plain, clipped;
        scene.addCommands(culled, detail::kAllMaterials & ~detail::kFlatMaterials, nullptr, plain, clipped);
        shadowRanges.push_back(plain);
        shadowClippedRanges.push_back(clipped);
    }
    ShadowSet& drawn = shadowSets[shadowSet];
    drawn.valid = true;
    drawn.level = level;
    drawn.clips = shadowClips;
    drawn.landmarks.assign(view.landmarks.begin(), view.landmarks.begin() + static_cast<std::ptrdiff_t>(landmarkCount));
    drawn.lastUsed = frameCounter;
    return shadowFar_m;
}

/// The set to draw this frame's shadows into: an empty one, a new one while there are fewer than
/// kMaxShadowSets, else the one least recently used.
std::size_t Renderer::Impl::chooseShadowSet() {
    for (std::size_t i = 0; i < shadowSets.size(); ++i)
        if (!shadowSets[i].valid) return i;
    if (shadowSets.size() < kMaxShadowSets) {
        shadowSets.emplace_back();
        return shadowMaps->addSet();
    }
    const auto oldest = std::min_element(shadowSets.begin(), shadowSets.end(),
                                         [](const ShadowSet& a, const ShadowSet& b) { return a.lastUsed < b.lastUsed; });
    return static_cast<std::size_t>(oldest - shadowSets.begin());
}

void Renderer::Impl::drawGeometry(const EyeFrame& eye, FrameStats& stats) {
    const glm::mat4 clip(eye.clip_city);
    const glm::mat3 normalMatrix = rotationOf(eye.T_eye_city, eye.scale);
    for (const gl::Program* program : {&gbufferProgram, &gbufferAbstractProgram, &gbufferDiscardProgram, &gbufferFarProgram}) {
        if (program->id() == 0) continue;
        glProgramUniformMatrix4fv(program->id(), kClipFromCity, 1, GL_FALSE, glm::value_ptr(clip));
        glProgramUniformMatrix3fv(program->id(), kViewFromCityNormal, 1, GL_FALSE, glm::value_ptr(normalMatrix));
    }
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);  // reversed Z
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    scene.bind();

    for (const LoaPass& pass : loaPasses) {
        const GLuint discard = gbufferDiscardProgram.id();
        glProgramUniform1i(discard, kDitherMode, pass.ditherMode);
        if (!pass.singleSided.empty()) {
            glProgramUniform1i(discard, kClip, 0);
            glUseProgram(pass.ditherMode != 0 ? discard : gbufferProgram.id());
            scene.draw(pass.singleSided);
            ++stats.gbufferDrawCalls;
            stats.gbufferTriangles += static_cast<std::uint32_t>(pass.singleSided.triangles);
        }
        if (!pass.abstract.empty()) {
            glUseProgram(gbufferAbstractProgram.id());
            scene.draw(pass.abstract);
            ++stats.gbufferDrawCalls;
            stats.gbufferTriangles += static_cast<std::uint32_t>(pass.abstract.triangles);
        }
        if (!pass.farField.empty()) {
            glUseProgram(gbufferFarProgram.id());
            scene.draw(pass.farField);
            ++stats.gbufferDrawCalls;
            stats.gbufferTriangles += static_cast<std::uint32_t>(pass.farField.triangles);
        }
        if (!pass.doubleSided.empty()) {
            glProgramUniform1i(discard, kClip, 1);
            glUseProgram(discard);
            glDisable(GL_CULL_FACE);
            scene.draw(pass.doubleSided);
            glEnable(GL_CULL_FACE);
            ++stats.gbufferDrawCalls;
            stats.gbufferTriangles += static_cast<std::uint32_t>(pass.doubleSided.triangles);
        }
    }
    // The ground last, where the depth test rejects most of it before shading, pushed back by a
    // constant depth offset (negative: reversed Z) so roads and water a few centimetres above it win.
    // It is abstract: the untextured program, where there is one.
    glUseProgram(gbufferAbstractProgram.id() != 0 ? gbufferAbstractProgram.id() : gbufferProgram.id());
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(0.0f, -1.0f);
    scene.drawGround();
    glDisable(GL_POLYGON_OFFSET_FILL);
    ++stats.gbufferDrawCalls;
    stats.gbufferTriangles += 2;
    glDisable(GL_CULL_FACE);
    glDisable(GL_DEPTH_TEST);
}

void Renderer::Impl::finishEye(const EyeFrame& eye, EyeTargets& eyeTargets,
                               std::span<const detail::ShadowCascade> cascades, double shadowFar_m,
                               const FrameView& view, FrameStats& stats) {
    const GBuffer& gbuffer = eyeTargets.gbuffer;
    const Effects& effects = settings.effects;
    detail::LightingInputs inputs;
    if (effects.ssao && eyeTargets.ssao)
        inputs.aoTexture = eyeTargets.ssao->run(gbuffer.depth(), gbuffer.normal(), glm::mat4(eye.projection),
                                                static_cast<float>(kSsaoRadius_m * eye.scale));
    passClock.mark(stats, Pass::Ssao);
    const glm::dmat4 T_city_eye = glm::inverse(eye.T_eye_city);
    // reversedZProjection(): clip x = P00 x + P20 z, w = -z, so x / -z = (ndc.x + P20) / P00.
    inputs.ray = glm::vec4(1.0 / eye.projection[0][0], 1.0 / eye.projection[1][1], eye.projection[2][0],
                           eye.projection[2][1]);
    inputs.near_view = static_cast<float>(eye.projection[3][2]);
    inputs.cityFromView = rotationOf(T_city_eye, 1.0 / eye.scale);
    const glm::dmat3 R_eye_city = glm::dmat3(eye.T_eye_city) / eye.scale;
    inputs.sun_view = glm::vec3(glm::normalize(R_eye_city * sun_city));
    inputs.up_view = glm::vec3(glm::normalize(R_eye_city * glm::dvec3(0.0, 0.0, 1.0)));
    inputs.sun_city = glm::vec3(sun_city);
    inputs.cityPerView = static_cast<float>(1.0 / eye.scale);
    inputs.fogDensity_perCity_m = static_cast<float>(fogDensity_perCity_m);
    if (shadowMaps) {
        // Light clip space [-1, 1]^2 x [0, 1] to texture coordinates [0, 1]^3.
        const glm::dmat4 bias(0.5, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.5, 0.5, 0.0, 1.0);
        for (std::size_t c = 0; c < cascades.size() && c < inputs.shadowFromView.size(); ++c) {
            inputs.shadowFromView[c] = glm::mat4(bias * cascades[c].clip_city * T_city_eye);
            inputs.shadowNormalOffset_view[c] =
                static_cast<float>(kShadowNormalOffset_texels * cascades[c].texel_m * eye.scale);
        }
        inputs.shadowTexture = shadowMaps->texture(shadowSet);
        inputs.shadowMapSize_px = shadowMaps->size_px();
        inputs.shadowFadeStart_view = static_cast<float>(0.85 * shadowFar_m * eye.scale);
        inputs.shadowFadeEnd_view = static_cast<float>((cascades.empty() ? 0.0 : shadowFar_m) * eye.scale);
    }
    // Lighting, bloom and tone mapping end in the 8-bit image FXAA reads, or without FXAA straight
    // in the eye's viewport of the composed image. Without bloom the lighting pass tone maps itself.
    const detail::EyeDestination destination = composer().destination(eye.eye);
    const Viewport& viewport = destination.viewport;
    const auto bindEightBitTarget = [&]() -> glm::ivec2 {
        if (fxaa) {
            gbuffer.bindLdr();
            return {0, 0};
        }
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, destination.framebuffer);
        glViewport(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
        return {viewport.x_px, viewport.y_px};
    };
    if (lighting.tonemaps()) {
        lighting.run(gbuffer, inputs, bindEightBitTarget());
        passClock.mark(stats, Pass::Lighting);
    } else {
        gbuffer.bindHdr();
        lighting.run(gbuffer, inputs, {0, 0});
        passClock.mark(stats, Pass::Lighting);
        if (eyeTargets.bloom) eyeTargets.bloom->runChain(gbuffer.hdr());
        passClock.mark(stats, Pass::Bloom);
        const GLuint glow = eyeTargets.bloom ? eyeTargets.bloom->glow() : 0;
        const float glowScale = eyeTargets.bloom ? eyeTargets.bloom->glowScale() : 0.0f;
        tonemap->run(gbuffer.hdr(), glow, glowScale, bindEightBitTarget());
        passClock.mark(stats, Pass::Tonemap);
    }
    if (fxaa) {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, destination.framebuffer);
        glViewport(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
        fxaa->run(gbuffer.ldr(), viewport.width_px, viewport.height_px);
        passClock.mark(stats, Pass::Fxaa);
    }
    if (legend && settings.stereo != StereoMode::Anaglyph && showsLegend(view))
        legend->draw(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
    if (status && settings.stereo != StereoMode::Anaglyph && !view.statusText.empty())
        status->draw(viewport.x_px, viewport.y_px, viewport.width_px, viewport.height_px);
    passClock.mark(stats, Pass::Compose);
}

FrameStats Renderer::render(const FrameView& view) noexcept {
    const auto start = std::chrono::steady_clock::now();
    Impl& d = *m_impl;
    FrameStats stats;
    ++d.frameCounter;
    d.timer.begin();
    glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_STENCIL_TEST);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);

    // The eyes this mode draws, each with its view (a short list repeats its last eye).
    const std::span<const Eye> slots = eyesOf(d.settings.stereo);
    d.eyes.clear();
    d.clips.clear();
    for (std::size_t i = 0; i < slots.size() && !view.eyes.empty(); ++i) {
        EyeFrame eye;
        eye.eye = slots[i];
        eye.view = &view.eyes[std::min(i, view.eyes.size() - 1)];
        eye.T_eye_city = viewOfCity(*eye.view, view.T_wall_city);
        eye.projection = reversedZProjection(eye.view->frustum);
        eye.clip_city = eye.projection * eye.T_eye_city;
        eye.scale = std::max(uniformScale(view.T_wall_city), 1e-12);
        d.eyes.push_back(eye);
        d.clips.push_back(eye.clip_city);
    }
    if (d.eyes.empty()) {
        const float black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
        glClearNamedFramebufferfv(d.composer().composedFramebuffer(), GL_COLOR, 0, black);
        d.timer.end();
        glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
        return stats;
    }
    d.scene.setLandmarks(view.landmarks);
    glm::dvec3 head_city(0.0);  // between the eyes, city frame
    for (const EyeFrame& eye : d.eyes) head_city += glm::dvec3(glm::inverse(eye.T_eye_city)[3]);
    head_city /= static_cast<double>(d.eyes.size());

    // The LOAs drawn: one, or both with complementary dithers while blending.
    const float blend = std::isfinite(view.loaBlend) ? std::clamp(view.loaBlend, 0.0f, 1.0f) : 0.0f;
    d.loaPasses.clear();
    if (view.loaFrom == view.loaTo || blend <= 0.0f) d.loaPasses.push_back({.level = view.loaFrom, .ditherMode = 0});
    else if (blend >= 1.0f) d.loaPasses.push_back({.level = view.loaTo, .ditherMode = 0});
    else {
        d.loaPasses.push_back({.level = view.loaFrom, .ditherMode = 1});
        d.loaPasses.push_back({.level = view.loaTo, .ditherMode = 2});
    }
    glProgramUniform1f(d.gbufferDiscardProgram.id(), kLoaBlend, blend);

    const auto farFrom_m = d.settings.effects.farField ? static_cast<float>(farFieldFrom_m(d.eyes, d.settings))
                                                       : std::numeric_limits<float>::infinity();
    // Cull once per LOA with every eye's view: one command list draws all eyes.
    d.scene.beginCommands();
    const SceneLayout& layout = d.scene.layout();
    for (LoaPass& pass : d.loaPasses) {
        const CullStats cull = cullLoa(layout, pass.level, d.clips, d.culled, ClipDepth::ZeroToOne);
        stats.nodesVisible += cull.clustersVisible;
        stats.nodesCulled += cull.clustersCulled;
        const glm::vec3 sortFrom(head_city);
        // A cross-fade's passes dither with the discarding program: they stay whole.
        const bool whole = pass.ditherMode != 0;
        d.scene.addCommands(d.culled, detail::kAllMaterials, &sortFrom, pass.singleSided, pass.doubleSided,
                            whole ? nullptr : &pass.farField, farFrom_m,
                            whole || d.gbufferAbstractProgram.id() == 0 ? nullptr : &pass.abstract);
    }

    // Shadows: cascades fitted to the eyes' views, each culled with its light volume.
    const double shadowFar_m = d.prepareShadows(view, head_city, blend < 0.5f ? view.loaFrom : view.loaTo);
    d.scene.uploadCommands();

    d.passClock.start(d.settings.timePasses);
    if (d.shadowMaps) {
        stats.shadowCascades = static_cast<std::uint32_t>(d.cascades.size());
        if (!d.shadowsReused) {
            stats.shadowDrawCalls =
                d.shadowMaps->render(d.shadowSet, d.scene, d.shadowClips, d.shadowRanges, d.shadowClippedRanges);
            for (std::size_t c = 0; c < d.shadowRanges.size(); ++c)
                stats.shadowTriangles +=
                    static_cast<std::uint32_t>(d.shadowRanges[c].triangles + d.shadowClippedRanges[c].triangles);
        }
        d.passClock.mark(stats, Pass::Shadows);
    }
    if (d.legend) {
        // Composed in a kept buffer: a frame allocates nothing once warm.
        char scaled[96];
        std::snprintf(scaled, sizeof scaled, "Landmarks exaggerated up to %.1f\u00d7", view.legendMaxScale);
        std::string& text = d.legendScratch;
        text.assign(view.pointedLandmark);
        if (view.legendMaxScale > kLegendMinScale) {
            if (!text.empty()) text += " \u2014 ";
            text += scaled;
        }
        if (d.legendText != text) {
            d.legendText = text;
            d.legend->setText(d.legendText);
        }
    }

    if (!view.statusText.empty()) {
        if (!d.status && !d.statusFailed) {
            // render() is noexcept: without the overlay the frame is still drawn, and the failure said once.
            try {
                d.status = passes::LegendOverlay::create(passes::LegendOverlay::PanelStyle::StatusLine);
            } catch (const Error& failure) {
                d.statusFailed = true;
                std::fprintf(stderr, "citywall: renderer: status overlay: %s\n", failure.what());
            }
        }
        if (d.status) d.status->setText(view.statusText);
    }

    for (const EyeFrame& eye : d.eyes) {
        const Viewport viewport = eyeViewport(d.settings.stereo, eye.eye, d.settings.width_px, d.settings.height_px);
        EyeTargets& eyeTargets = d.targetsFor(viewport);
        eyeTargets.gbuffer.bindGeometry();
        d.drawGeometry(eye, stats);
        d.passClock.mark(stats, Pass::GBuffer);
        d.finishEye(eye, eyeTargets, d.cascades, shadowFar_m, view, stats);
        if (d.probing && &eye == &d.eyes.back())
            d.depthProbe->capture(eyeTargets.gbuffer.depth(), viewport.width_px, viewport.height_px, eye.eye, eye.view->frustum.near_m);
    }
    d.composer().compose();
    if (d.legend && d.settings.stereo == StereoMode::Anaglyph && showsLegend(view)) {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, d.composer().composedFramebuffer());
        d.legend->draw(0, 0, d.settings.width_px, d.settings.height_px);
    }
    if (d.status && d.settings.stereo == StereoMode::Anaglyph && !view.statusText.empty()) {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, d.composer().composedFramebuffer());
        d.status->draw(0, 0, d.settings.width_px, d.settings.height_px);
    }
    d.passClock.mark(stats, Pass::Compose);

    d.timer.end();
    // Leave GL as a plain context expects it.
    glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
    glDepthFunc(GL_LESS);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindVertexArray(0);
    glUseProgram(0);

    stats.drawCalls = stats.gbufferDrawCalls + stats.shadowDrawCalls;
    stats.triangles = stats.gbufferTriangles + stats.shadowTriangles;
    stats.gpu_ms = d.timer.latest_ms();
    stats.cpu_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

void Renderer::present(int windowWidth_px, int windowHeight_px, bool quadBuffer) noexcept {
    m_impl->composer().present(Viewport{0, 0, windowWidth_px, windowHeight_px}, quadBuffer);
}

void Renderer::present(const Viewport& destination, bool quadBuffer) noexcept {
    m_impl->composer().present(destination, quadBuffer);
}

Image Renderer::readComposed() const { return m_impl->composer().read(); }

void Renderer::setDepthProbe(bool enabled) noexcept {
    if (enabled && !m_impl->depthProbe) m_impl->depthProbe.emplace();
    m_impl->probing = enabled;
}

DepthImage Renderer::probedDepth() const { return m_impl->depthProbe ? m_impl->depthProbe->read() : DepthImage{}; }

}  // namespace cw::render
