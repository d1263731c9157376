#pragma once
/// \file
/// The deferred stereo renderer (seed 001 §5): a baked scene uploaded once as one vertex and one
/// index buffer, culled per frame into a few glMultiDrawElementsIndirect calls, drawn per eye into a
/// G-buffer (depth, albedo + specular level, normal), lit in one screen pass (sun with
/// cascaded shadow maps, hemisphere ambient with SSAO, sky, fog), tone mapped, anti-aliased and
/// composed for the stereo mode. Dynamic landmarks are scaled and displaced in the vertex shaders
/// and the blocks around them clipped (seed 000 §5).
///
///     auto renderer = Renderer::create(scene, {.stereo = StereoMode::SideBySide, .width_px = 1920,
///                                              .height_px = 1080});  // throws cw::Error
///     FrameView view{.eyes = stereoViews(screen, head, ipd_m, StereoMode::SideBySide, 0.05, 1e4),
///                    .T_wall_city = navigator.T_wall_city(head), .landmarks = layout.instances()};
///     const FrameStats stats = renderer->render(view);
///     renderer->present(window->framebufferSize().x, window->framebufferSize().y, false);
///
/// Every member needs the GL 4.5 core context that was current at create() to be current on the
/// calling thread, and the renderer must be destroyed before that context. Not thread-safe.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include <cw/render/DepthImage.h>
#include <cw/render/DynamicLandmarks.h>
#include <cw/render/ImageFile.h>
#include <cw/scene/SceneFile.h>
#include <cw/render/StereoViews.h>

namespace cw::render {

/// The switchable parts of the image; everything on is the full look, everything off is flat
/// albedo lit by the sun and a hemisphere ambient (what golden-image tests compare).
struct Effects {
    bool shadows = true;  ///< cascaded sun shadow maps
    bool ssao = true;     ///< screen-space ambient occlusion on the ambient term
    bool sky = true;      ///< sky gradient with sun disc (off: one flat sky colour)
    bool fog = true;      ///< exponential distance fog toward the sky colour
    bool bloom = true;    ///< the brightest light (sun disc, glints) glows slightly before tone mapping
    bool tonemap = true;  ///< ACES-fitted tone curve (off: clamp)
    bool fxaa = true;     ///< FXAA 3.11 on the tone-mapped image
    bool legend = true;   ///< "landmarks exaggerated" note per eye while a landmark is enlarged
    /// Material textures on textured surfaces (LOA 0 facades, roofs, CAD models); off: every surface
    /// takes its abstract colour (a G-buffer shader variant, no per-pixel branch), for comparisons.
    bool textures = true;
    /// Far-field shading: clusters so far that a metre of facade is below a pixel draw their window
    /// and door tiles as the tiles' mean colours and skip the normal and ORM maps (a G-buffer
    /// variant, one more draw per eye); off: every pixel fetches its tiles, for comparisons.
    bool farField = true;

    friend bool operator==(const Effects&, const Effects&) = default;
};

/// "all", "none", or a comma list of names ("shadows,ssao,sky,fog,bloom,tonemap,fxaa,legend,textures,farfield"). A list of
/// plain names switches on just those; a list whose words all start with "-" switches those off
/// from "all" ("-fxaa,-legend"); "all" or "none" may start a list that then adds or removes names
/// ("none,sky,fog", "all,-ssao"). Spaces around words are ignored. Throws cw::Error naming the bad
/// word and the accepted ones otherwise.
Effects parseEffects(std::string_view text);

/// The canonical text of `effects` that parseEffects() reads back: "all", "none", or the comma
/// list of the names switched on, in the order of the struct.
std::string toString(const Effects& effects);

/// Fixed at Renderer::create() (only the size changes later, through resize()).
struct RendererSettings {
    StereoMode stereo = StereoMode::Mono;
    int width_px = 1280;   ///< the composed output (whole window; both eyes in side-by-side), > 0
    int height_px = 720;
    Effects effects;
    int shadowMapSize_px = 2048;  ///< edge of each cascade's square map, 256 to 8192
    int shadowCascades = 2;       ///< 2 to 4 (values outside are clamped)
    glm::dvec3 sunDirection_city{-0.4, -0.6, 0.7};  ///< toward the sun, city frame; normalised inside
    /// Waits for each pass to finish (glFinish) and times it into FrameStats::pass_ms: what each
    /// costs, for benchmarks. The passes then run one after the other, so frames get slower.
    bool timePasses = false;
};

/// What one frame shows.
struct FrameView {
    /// From stereoViews(): one for Mono, Left then Right otherwise (Anaglyph, QuadBuffer,
    /// SideBySide, TopBottom). Each eye is drawn with reversedZProjection(eye.frustum) and
    /// viewOfCity(eye, T_wall_city) at its eyeViewport() size.
    std::vector<EyeView> eyes;
    glm::dmat4 T_wall_city{1.0};            ///< navigation (rotation, translation, uniform scale)
    std::uint32_t loaFrom = 1, loaTo = 1;   ///< LOA levels (1-based) shown; equal when not blending
    /// 0: only loaFrom, 1: only loaTo; in between a screen-door (4x4 Bayer) cross-fade in the
    /// G-buffer pass: no sorting, no pop. Shadows follow the nearer of the two.
    float loaBlend = 0.0f;
    /// This frame's LandmarkLayout::instances(), in scene.dynamicLandmarks() order; empty draws
    /// every landmark unscaled. At most kMaxDynamicLandmarks are used.
    std::span<const LandmarkInstance> landmarks;
    double legendMaxScale = 1.0;            ///< the legend shows "... up to 1.6x" while above 1
    /// The label of the dynamic landmark under the pointer (scene::SceneFile::label()): the legend
    /// names it ("Palais Princier de Monaco (wikipedia, attraction)"), before the scale note if any.
    std::string_view pointedLandmark;
    /// One line shown in the upper-left corner of each eye while not empty (a tracking fault:
    /// "Head tracking lost (1.2 s): holding the last pose"). Drawn whatever the effects.
    std::string_view statusText;
};

/// Dynamic landmarks the shaders scale (the seed limits them to ten); later ones stay unscaled.
inline constexpr std::size_t kMaxDynamicLandmarks = 64;

/// The passes of a frame, as RendererSettings::timePasses times them (all eyes summed).
enum class Pass : std::uint8_t { Shadows, GBuffer, Ssao, Lighting, Bloom, Tonemap, Fxaa, Compose };
inline constexpr std::size_t kPassCount = 8;
/// "shadows", "gbuffer", "ssao", "lighting", "bloom", "tonemap", "fxaa", "compose".
std::string_view toString(Pass pass) noexcept;

/// What render() did. Draw calls and triangles count geometry only (G-buffer and shadow passes);
/// a glMultiDrawElementsIndirect is one draw call however many commands it holds.
struct FrameStats {
    std::uint32_t drawCalls = 0;       ///< gbufferDrawCalls + shadowDrawCalls
    std::uint32_t triangles = 0;       ///< gbufferTriangles + shadowTriangles
    std::uint32_t nodesVisible = 0;    ///< layout clusters drawn in the G-buffer (summed over LOAs)
    std::uint32_t nodesCulled = 0;     ///< layout clusters of the shown LOAs culled for every eye
    double cpu_ms = 0;                 ///< wall time of render() on the calling thread
    double gpu_ms = 0;                 ///< GL_TIME_ELAPSED of a recent frame (read without waiting), 0 if none yet
    std::uint32_t gbufferDrawCalls = 0;
    std::uint32_t shadowDrawCalls = 0;
    std::uint32_t gbufferTriangles = 0;  ///< all eyes, ground plane included
    std::uint32_t shadowTriangles = 0;   ///< all cascades
    std::uint32_t shadowCascades = 0;    ///< cascades drawn (0 with shadows off)
    /// With RendererSettings::timePasses: each Pass's wall time until the GL finished it, ms (0 else).
    std::array<double, kPassCount> pass_ms{};
};

/// The deferred stereo renderer of one scene; see the file comment.
class Renderer {
public:
    /// Builds the scene's draw layout, uploads it (the scene::SceneFile may be destroyed afterwards),
    /// compiles the programs of settings.effects and allocates the targets. Needs a current GL 4.5
    /// core context. Never null: throws cw::Error for bad settings ("renderer: ..."), a scene too
    /// large for 32-bit indices, or a shader that does not compile (naming the file, then the
    /// compiler's log with file:line, its lines joined by "; ").
    static std::unique_ptr<Renderer> create(const scene::SceneFile& scene, const RendererSettings& settings);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// The scene's materials, texture array layers (all map kinds) and their GPU memory with mipmaps.
    struct TextureStats {
        std::uint32_t materials = 0;
        std::uint32_t layers = 0;
        double mib = 0.0;
    };
    TextureStats textureStats() const noexcept;

    /// Draws one frame into the renderer's own composed RGBA8 target of width_px x height_px
    /// (sRGB-encoded colour). Leaves the default framebuffer untouched; see present().
    FrameStats render(const FrameView& view) noexcept;

    /// Copies the composed image onto the default framebuffer, scaled to the window. quadBuffer:
    /// the left eye goes to GL_BACK_LEFT and the right eye to GL_BACK_RIGHT (in QuadBuffer mode;
    /// other modes put their composed image into both); otherwise to GL_BACK.
    void present(int windowWidth_px, int windowHeight_px, bool quadBuffer) noexcept;
    /// The same into `destination` of the default framebuffer (a screen's viewport of a wall
    /// window; origin at the lower left, as glViewport takes it).
    void present(const Viewport& destination, bool quadBuffer) noexcept;

    /// The composed image as RGB, 8 bits, top row first (what PNG frames are made of). QuadBuffer
    /// mode gives the left eye. Waits for the GPU.
    Image readComposed() const;

    /// From the next render() on, whether it copies the depth buffer of the last eye it draws (the
    /// right eye in stereo) for probedDepth(). The copy is queued on the GPU, not waited for; a
    /// wall's frame probes the one screen it measures.
    void setDepthProbe(bool enabled) noexcept;
    /// The depth copied by the latest render() with the probe on (later renders without it keep
    /// it): waits for the GPU (after the frame's swap it is usually done). Empty before the first.
    DepthImage probedDepth() const;

    /// A new composed size (> 0); targets are reallocated at the next render().
    void resize(int width_px, int height_px);

    const RendererSettings& settings() const noexcept;

    /// The ground height under city (x, y), metres: the scene's terrain surface (the highest where
    /// triangles overlap), exactly as drawn; 0 outside the terrain and for scenes without one.
    /// About 0.2 us (a grid of triangle lists built at create(), 0.3 s per million terrain
    /// triangles); any thread.
    double groundHeight(double x_m, double y_m) const noexcept;

    /// The centre and half diagonal of the scene's baked bounds, city frame, metres (a default
    /// camera); an empty scene gives the origin and 100 m.
    glm::dvec3 sceneCentre_m() const noexcept;
    double sceneRadius_m() const noexcept;

private:
    struct Impl;
    explicit Renderer(std::unique_ptr<Impl> impl) noexcept;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace cw::render
