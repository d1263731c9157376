#pragma once
/// \file
/// Post-process anti-aliasing of the tone-mapped image.

#include <epoxy/gl.h>

#include <string>

#include "gl/GlObjects.h"

namespace cw::render::passes {

/// FXAA 3.11 (Lottes), the console variant, with the luma of the sRGB-encoded rgb read from alpha:
/// 9 nearest and 4 bilinear taps, no edge search (the PC quality presets cost about twice as
/// much on Mesa llvmpipe, where branches save nothing). Flat regions pass through bit-exact;
/// pixels on an edge are replaced by bilinear taps along it. Move-only; owns its GL objects (a program, an empty VAO, a nearest and a
/// bilinear clamp-to-edge sampler), so it needs the context that created it to be current from
/// create() until it is destroyed.
///
///     auto fxaa = passes::FxaaPass::create();
///     glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
///     glViewport(eyeX_px, 0, eyeWidth_px, eyeHeight_px);
///     fxaa.run(ldrTexture, eyeWidth_px, eyeHeight_px);
class FxaaPass {
public:
    /// Compiles its program; throws cw::Error with the log (file:line) when it does not build
    /// (gl::buildProgram()).
    static FxaaPass create();

    /// Draws the anti-aliased `ldrTexture` (GL_TEXTURE_2D, GL_RGBA8 holding sRGB-encoded colour,
    /// not GL_SRGB8_ALPHA8, and in alpha its luma 0.299 r + 0.587 g + 0.114 b as tonemap.glsl writes
    /// it, of width_px x height_px > 0) over the whole current viewport of the currently bound draw
    /// framebuffer (write it 1:1: viewport size = texture size). Alpha out is 1. The texture's own
    /// filter state does not matter (its samplers override it).
    ///
    /// GL state it changes and leaves changed: the current program, the vertex-array binding
    /// (its own empty VAO) and the textures bound to units 0 and 1 (both ldrTexture); the
    /// sampler bindings of units 0 and 1 are reset to 0 afterwards. It disables GL_BLEND,
    /// GL_DEPTH_TEST, GL_STENCIL_TEST and GL_CULL_FACE and leaves them disabled. Framebuffer,
    /// viewport and scissor are the caller's.
    void run(GLuint ldrTexture, int width_px, int height_px) noexcept;

private:
    FxaaPass(gl::Program program, gl::VertexArray emptyVao, gl::Sampler nearest, gl::Sampler bilinear) noexcept;

    gl::Program m_program;
    gl::VertexArray m_emptyVao;
    gl::Sampler m_nearestSampler;   ///< clamp-to-edge, for the 3x3 neighbourhood
    gl::Sampler m_bilinearSampler;  ///< clamp-to-edge, for the taps between texels
};

}  // namespace cw::render::passes
