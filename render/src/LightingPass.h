#pragma once
/// \file
/// The deferred lighting of one eye (lighting.frag.glsl): G-buffer in, RGBA16F linear colour out,
/// or, without bloom, tone-mapped 8-bit colour (no pass of its own for tone mapping). One program,
/// compiled for the effects chosen at creation; and the tone-mapping pass for when bloom is on.

#include <array>
#include <string>

#include <glm/glm.hpp>

#include <cw/render/Renderer.h>

#include "GBuffer.h"
#include "gl/GlObjects.h"

namespace cw::render::detail {

inline constexpr int kMaxShadowCascades = 4;

/// Everything lighting.frag.glsl needs of one eye and frame. View space is the eye frame (wall
/// metres); the shadow matrices map it to each cascade map's [0, 1]^3.
struct LightingInputs {
    /// The reversed-Z projection's view ray: x / -z = (ndc.x + ray.z) * ray.x, y / -z = (ndc.y + ray.w) * ray.y.
    glm::vec4 ray{1.0f, 1.0f, 0.0f, 0.0f};
    float near_view = 1.0f;  ///< depth = near_view / -z_view
    glm::mat3 cityFromView{1.0f};  ///< rotation only
    glm::vec3 sun_view{0.0f, 0.0f, 1.0f};
    glm::vec3 up_view{0.0f, 1.0f, 0.0f};
    glm::vec3 sun_city{0.0f, 0.0f, 1.0f};
    float cityPerView = 1.0f;
    float fogDensity_perCity_m = 0.0f;
    GLuint aoTexture = 0;      ///< R8, 1 = unoccluded (with SSAO)
    GLuint shadowTexture = 0;  ///< the cascades (with shadows)
    int shadowMapSize_px = 1;
    std::array<glm::mat4, kMaxShadowCascades> shadowFromView{};
    std::array<float, kMaxShadowCascades> shadowNormalOffset_view{};
    float shadowFadeStart_view = 0.0f;
    float shadowFadeEnd_view = 0.0f;
};

class LightingPass {
public:
    /// `effects` picks the variant (shadows, ssao, sky, fog; without bloom it tone maps itself, as
    /// TonemapPass would for `effects`); `cascades` is the shadow layers. Throws cw::Error when the
    /// program does not build (gl::buildProgram()).
    static LightingPass create(const Effects& effects, int cascades);

    /// Whether run() writes tone-mapped colour (for an RGBA8 target) rather than HDR (RGBA16F).
    bool tonemaps() const noexcept { return !m_effects.bloom; }

    /// Whether run() needs a framebuffer with gbuffer.depth() attached (GBuffer's HDR and LDR ones
    /// have it): with bloom or FXAA, whose input is the G-buffer's own. Without both it writes into
    /// the composed image, which has no depth of the eye, in one program.
    bool depthTested() const noexcept { return m_depthTested; }

    /// Lights `gbuffer` over the current viewport of the bound draw framebuffer (the eye's size),
    /// whose lower-left corner is origin_px. Depth tested (depthTested()): the sky's program where
    /// the G-buffer saw nothing, the lighting's where it did, so neither pays for the other (a
    /// software rasterizer pays for both sides of a branch, but skips blocks the depth test rejects).
    void run(const GBuffer& gbuffer, const LightingInputs& inputs, glm::ivec2 origin_px) const noexcept;

private:
    LightingPass() = default;
    void setInputs(GLuint program, const LightingInputs& inputs, glm::ivec2 origin_px) const noexcept;
    gl::Program m_program;      ///< the geometry's when depth tested, else both
    gl::Program m_skyProgram;   ///< depth tested: the sky's
    bool m_depthTested = false;
    gl::VertexArray m_emptyVertexArray;
    Effects m_effects;
    int m_cascades = 0;
};

/// Tone mapping (tonemap.frag.glsl) after bloom: RGBA16F linear plus the bloom's glow to RGBA8
/// sRGB-encoded, into the bound framebuffer's viewport, one texel per pixel.
class TonemapPass {
public:
    /// The variant for `effects` (tone curve or clamp; the luma in alpha when FXAA follows).
    /// Throws cw::Error when the program does not build (gl::buildProgram()).
    static TonemapPass create(const Effects& effects);

    /// Draws `hdrTexture` plus `glowScale` times `glowTexture` (bilinear, any size: it spans the
    /// viewport; 0 adds nothing) over the current viewport, whose lower-left corner is origin_px.
    void run(GLuint hdrTexture, GLuint glowTexture, float glowScale, glm::ivec2 origin_px) const noexcept;

private:
    TonemapPass() = default;
    gl::Program m_program;
    gl::VertexArray m_emptyVertexArray;
};

}  // namespace cw::render::detail
