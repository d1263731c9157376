#pragma once
/// \file
/// Screen-space ambient occlusion for the deferred lighting pass (seed 001 §5), at half
/// resolution and cheap enough for Mesa llvmpipe.

#include <epoxy/gl.h>

#include <glm/mat4x4.hpp>

#include <string>

#include "gl/GlObjects.h"

namespace cw::render::passes {

/// Half-resolution ambient obscurance from the G-buffer's depth and normals, blurred with a
/// depth-aware separable filter. Eight samples per pixel on a screen-space spiral, rotated per
/// pixel by a fixed 3x3 pattern that the 3x3 blur averages away (no noise texture, nothing
/// changes from frame to frame, so golden images are stable), with a falloff at `radius_view`
/// that keeps silhouettes against the sky or distant buildings free of halos. Sky pixels and
/// pixels whose kernel covers less than a pixel take no samples. Move-only; owns its GL
/// objects, so it needs the context that created it to be current from create() until it is
/// destroyed.
///
///     auto ssao = passes::SsaoPass::create();             // once, context current
///     ssao.resize(eyeWidth_px, eyeHeight_px);             // after every size change
///     GLuint ao = ssao.run(gbufferDepth, gbufferNormal, eye.projection, 1.5f * worldScale);
///     // rebind your framebuffer, viewport, program and VAO; sample `ao` in the lighting pass
class SsaoPass {
public:
    /// Compiles its programs; throws cw::Error with the compiler's log (file:line) when a shader
    /// fails (gl::buildProgram()). Needs a current GL 4.5 context.
    static SsaoPass create();

    /// Allocates the half-resolution targets for an eye image of eyeWidth_px x eyeHeight_px
    /// (both > 0): ceil(width / 2) x ceil(height / 2). Does nothing when the size is unchanged.
    void resize(int eyeWidth_px, int eyeHeight_px);

    /// Computes the occlusion of one eye image (the size given to resize()).
    /// - depthTexture: GL_TEXTURE_2D, D32F, reversed Z with an infinite far plane (near / -z_view,
    ///   0 = sky). Read through the pass's own nearest sampler, so its filter and compare mode
    ///   do not matter.
    /// - normalTexture: GL_TEXTURE_2D, RG16_SNORM octahedral view-space unit normals.
    /// - projection: that eye's reversed-Z projection (StereoViews' reversedZProjection()); any
    ///   off-axis frustum.
    /// - radius_view: the occlusion radius in view-space metres (> 0); the caller scales it with
    ///   navigation's world scale. On screen it is clamped to 1/12 of the image height.
    /// Returns the id of a GL_R8 texture of the half-resolution size, 1 = unoccluded (also on
    /// the sky), valid until the next run() or resize(); it has linear filtering and
    /// clamp-to-edge, so the lighting pass can sample it with its full-resolution uv.
    ///
    /// GL state it changes and leaves changed (restore what you need): the viewport (0, 0,
    /// aoWidth_px(), aoHeight_px()), the GL_DRAW_FRAMEBUFFER binding (one of its own
    /// framebuffers), the current program, the vertex-array binding (its own empty VAO), and the
    /// textures bound to units 0 and 1 (its intermediate on 0, normalTexture on 1). The sampler
    /// bindings of units 0 and 1 are reset to 0. It disables GL_BLEND, GL_DEPTH_TEST,
    /// GL_STENCIL_TEST, GL_SCISSOR_TEST and GL_CULL_FACE and leaves them disabled.
    GLuint run(GLuint depthTexture, GLuint normalTexture, const glm::mat4& projection, float radius_view) noexcept;

    /// The half-resolution size allocated by resize(); 0 x 0 before.
    int aoWidth_px() const noexcept { return m_aoWidth_px; }
    int aoHeight_px() const noexcept { return m_aoHeight_px; }

private:
    SsaoPass(gl::Program ssao, gl::Program blurX, gl::Program blurY, gl::VertexArray emptyVao,
             gl::Sampler nearest) noexcept;

    gl::Program m_ssaoProgram;
    gl::Program m_blurXProgram;
    gl::Program m_blurYProgram;
    gl::VertexArray m_emptyVao;
    gl::Sampler m_nearestSampler;  ///< nearest, clamp-to-edge, no depth compare: overrides the inputs' state
    gl::Texture m_rawTexture;      ///< RG32F (obscurance, distance_view; 0 = sky), with the 3x3 pattern
    gl::Texture m_blurredXTexture; ///< RG32F after the horizontal blur
    gl::Texture m_aoTexture;       ///< R8 result
    gl::Framebuffer m_rawFramebuffer;
    gl::Framebuffer m_blurredXFramebuffer;
    gl::Framebuffer m_aoFramebuffer;
    int m_eyeWidth_px = 0;
    int m_eyeHeight_px = 0;
    int m_aoWidth_px = 0;
    int m_aoHeight_px = 0;
};

}  // namespace cw::render::passes
