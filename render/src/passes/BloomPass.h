#pragma once
/// \file
/// Bloom for the deferred pipeline (seed 001 §5): the brightest parts of the HDR lighting result
/// (the sun's disc, sun glints on glass and water) glow slightly into their surroundings before
/// tone mapping.

#include <epoxy/gl.h>

#include <array>

#include "gl/GlObjects.h"

namespace cw::render::passes {

/// The look of the bloom; the defaults are the renderer's. Radiance is linear, as in the HDR image.
struct BloomParameters {
    float threshold = 1.0f;   ///< radiance (max of r, g, b) above which light blooms fully, > 0
    float knee = 0.5f;        ///< half-width of the soft ramp around the threshold, in (0, threshold]
    float intensity = 0.05f;  ///< fraction of the thresholded light added back, spread out
};

/// The mip chain of Jimenez 2014 (Call of Duty: Advanced Warfare): the HDR image thresholded with a
/// soft knee into a half-size level (its 4-tap box; each input clamped, NaN to black), four
/// more 13-tap steps down to 1/32, then 3x3 tent steps (four bilinear taps) back up with additive
/// blending, and the half-size sum added onto the HDR image with intensity / levels. All RGBA16F; nothing changes
/// from frame to frame but the input, so golden images stay stable. Fewer levels on small images
/// (a level is made while both sides stay at least kMinLevelSize_px). Move-only; owns its GL
/// objects, so it needs the context that created it from create() until it is destroyed.
///
///     auto bloom = passes::BloomPass::create();        // once, context current
///     bloom.resize(eyeWidth_px, eyeHeight_px);         // after every size change
///     bloom.run(hdrTexture, hdrFramebuffer);           // after lighting, before tone mapping
///
/// The renderer runs only the chain (runChain()) and has its tone-mapping pass add glow() times
/// glowScale() as it reads the HDR image: the same sum without a blended full-size pass.
class BloomPass {
public:
    static constexpr int kMaxLevels = 5;
    static constexpr int kMinLevelSize_px = 4;

    /// Compiles its programs; throws cw::Error with the compiler's log (file:line) when a shader
    /// fails (gl::buildProgram()). Needs a current GL 4.5 context. Contract: 0 < knee <= threshold.
    static BloomPass create(const BloomParameters& parameters = {});

    /// Allocates the chain for an eye image of eyeWidth_px x eyeHeight_px (both > 0): level 0 is
    /// ceil(width / 2) x ceil(height / 2), each next one half of that, rounded up. Does nothing
    /// when the size is unchanged.
    void resize(int eyeWidth_px, int eyeHeight_px);

    /// Adds the bloom of `hdrTexture` (GL_TEXTURE_2D, RGBA16F linear colour of the size given to
    /// resize(); read through the pass's bilinear sampler, so its own filter does not matter) onto
    /// it through `hdrFramebuffer` (whose colour attachment 0 is that texture). Alpha is kept.
    ///
    /// GL state it changes and leaves changed: the viewport (0, 0, the eye size), the
    /// GL_DRAW_FRAMEBUFFER binding (hdrFramebuffer), the current program, the vertex-array binding
    /// (its own empty VAO) and the texture bound to unit 0; the sampler binding of unit 0 is reset
    /// to 0. It disables GL_DEPTH_TEST, GL_STENCIL_TEST, GL_SCISSOR_TEST and GL_CULL_FACE, uses
    /// additive blending and leaves GL_BLEND disabled.
    void run(GLuint hdrTexture, GLuint hdrFramebuffer) noexcept;

    /// run() without its last step: the chain down and up from `hdrTexture`, leaving in glow()
    /// what run() would add (times glowScale()). The same GL state changes as run(), but the draw
    /// framebuffer is the level 0 one and blending was not left on.
    void runChain(GLuint hdrTexture) noexcept;
    /// Level 0 after runChain() (RGBA16F, bilinear, clamp-to-edge, half the eye size); 0 before resize().
    GLuint glow() const noexcept { return m_chain[0].texture.id(); }
    /// What glow() is scaled by when added to the HDR image: intensity / levels (0 before resize()).
    float glowScale() const noexcept;

    /// Levels allocated by resize() (0 before), and the size of each.
    int levels() const noexcept { return m_levels; }
    int levelWidth_px(int level) const noexcept { return m_chain[static_cast<std::size_t>(level)].width_px; }
    int levelHeight_px(int level) const noexcept { return m_chain[static_cast<std::size_t>(level)].height_px; }

private:
    struct Level {
        gl::Texture texture;  ///< RGBA16F, bilinear, clamp-to-edge
        gl::Framebuffer framebuffer;
        int width_px = 0;
        int height_px = 0;
    };

    BloomPass(gl::Program prefilter, gl::Program downsample, gl::Program upsample, gl::Program composite,
              gl::VertexArray emptyVao, gl::Sampler bilinear, float compositeIntensity) noexcept;

    gl::Program m_prefilterProgram;   ///< HDR to level 0: clamp, 4-tap box, threshold
    gl::Program m_downsampleProgram;  ///< level i to i + 1
    gl::Program m_upsampleProgram;    ///< level i + 1 added onto i
    gl::Program m_compositeProgram;   ///< level 0 added onto the HDR image
    gl::VertexArray m_emptyVao;
    gl::Sampler m_bilinearSampler;    ///< for the HDR input, whose texture is nearest-filtered
    float m_intensity = 0.0f;
    std::array<Level, kMaxLevels> m_chain;
    int m_levels = 0;
    int m_eyeWidth_px = 0;
    int m_eyeHeight_px = 0;
};

}  // namespace cw::render::passes
