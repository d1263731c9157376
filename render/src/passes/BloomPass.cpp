#include "passes/BloomPass.h"

#include <array>
#include <cassert>
#include <span>
#include <string>
#include <utility>

#include "gl/GlProgram.h"

namespace cw::render::passes {
namespace {

// Uniform locations fixed in bloom_downsample.frag.glsl and bloom_upsample.frag.glsl.
constexpr GLint kSourceTexel = 0;
constexpr GLint kThreshold = 1;  // downsample with CW_BLOOM_PREFILTER
constexpr GLint kScale = 1;      // upsample

gl::Program program(const char* fragment, const char* define, const char* label) {
    std::array<std::string, 1> defines{define};
    gl::Program built = gl::buildProgram("fullscreen.vert.glsl", fragment,
                                         std::span(defines.data(), define[0] != '\0' ? 1u : 0u));
    glObjectLabel(GL_PROGRAM, built.id(), -1, label);
    return built;
}

void draw(GLuint framebuffer, int width_px, int height_px) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
    glViewport(0, 0, width_px, height_px);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

}  // namespace

BloomPass::BloomPass(gl::Program prefilter, gl::Program downsample, gl::Program upsample, gl::Program composite,
                     gl::VertexArray emptyVao, gl::Sampler bilinear, float compositeIntensity) noexcept
    : m_prefilterProgram(std::move(prefilter)),
      m_downsampleProgram(std::move(downsample)),
      m_upsampleProgram(std::move(upsample)),
      m_compositeProgram(std::move(composite)),
      m_emptyVao(std::move(emptyVao)),
      m_bilinearSampler(std::move(bilinear)),
      m_intensity(compositeIntensity) {}

BloomPass BloomPass::create(const BloomParameters& parameters) {
    assert(parameters.knee > 0.0f && parameters.knee <= parameters.threshold &&
           "cw::render::passes::BloomPass::create(): the knee must be in (0, threshold]");
    gl::Program prefilter = program("bloom_downsample.frag.glsl", "CW_BLOOM_PREFILTER", "BloomPass prefilter");
    gl::Program downsample = program("bloom_downsample.frag.glsl", "", "BloomPass downsample");
    gl::Program upsample = program("bloom_upsample.frag.glsl", "", "BloomPass upsample");
    gl::Program composite = program("bloom_upsample.frag.glsl", "CW_BLOOM_COMPOSITE", "BloomPass composite");
    const float knee = parameters.knee;
    glProgramUniform4f(prefilter.id(), kThreshold, parameters.threshold, parameters.threshold - knee, 2.0f * knee,
                       0.25f / knee);
    glProgramUniform1f(upsample.id(), kScale, 1.0f);

    gl::Sampler bilinear = gl::createSampler();
    glSamplerParameteri(bilinear.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glSamplerParameteri(bilinear.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glSamplerParameteri(bilinear.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(bilinear.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return BloomPass(std::move(prefilter), std::move(downsample), std::move(upsample), std::move(composite),
                     gl::createVertexArray(), std::move(bilinear), parameters.intensity);
}

void BloomPass::resize(int eyeWidth_px, int eyeHeight_px) {
    assert(eyeWidth_px > 0 && eyeHeight_px > 0 && "cw::render::passes::BloomPass::resize(): size must be positive");
    if (eyeWidth_px == m_eyeWidth_px && eyeHeight_px == m_eyeHeight_px) return;
    m_eyeWidth_px = eyeWidth_px;
    m_eyeHeight_px = eyeHeight_px;
    m_levels = 0;
    int width_px = eyeWidth_px;
    int height_px = eyeHeight_px;
    for (Level& level : m_chain) {
        width_px = (width_px + 1) / 2;
        height_px = (height_px + 1) / 2;
        // Level 0 always, so that any image gets some bloom; further ones while they hold a
        // 13-tap footprint (a level of 2 texels would only smear the edge clamp).
        if (m_levels > 0 && (width_px < kMinLevelSize_px || height_px < kMinLevelSize_px)) {
            level = Level{};
            continue;
        }
        level.texture = gl::createTexture2D(GL_RGBA16F, width_px, height_px, GL_LINEAR);
        glObjectLabel(GL_TEXTURE, level.texture.id(), -1, "BloomPass level");
        level.framebuffer = gl::createFramebuffer();
        glNamedFramebufferTexture(level.framebuffer.id(), GL_COLOR_ATTACHMENT0, level.texture.id(), 0);
        glNamedFramebufferDrawBuffer(level.framebuffer.id(), GL_COLOR_ATTACHMENT0);
        level.width_px = width_px;
        level.height_px = height_px;
        ++m_levels;
    }
}

void BloomPass::runChain(GLuint hdrTexture) noexcept {
    assert(m_levels > 0 && "cw::render::passes::BloomPass::runChain(): call resize() first");
    if (m_levels == 0) return;
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    glBindVertexArray(m_emptyVao.id());
    // The chain's textures are bilinear themselves; the sampler is for the nearest-filtered input.
    glBindSampler(0, m_bilinearSampler.id());
    const auto texel = [](int width_px, int height_px) {
        return std::pair{1.0f / static_cast<float>(width_px), 1.0f / static_cast<float>(height_px)};
    };

    // Down: HDR -> 0 (thresholded) -> 1 -> ... Every texel of each level is written, so nothing
    // needs clearing.
    const auto [eyeTexelX, eyeTexelY] = texel(m_eyeWidth_px, m_eyeHeight_px);
    glProgramUniform2f(m_prefilterProgram.id(), kSourceTexel, eyeTexelX, eyeTexelY);
    glUseProgram(m_prefilterProgram.id());
    glBindTextureUnit(0, hdrTexture);
    draw(m_chain[0].framebuffer.id(), m_chain[0].width_px, m_chain[0].height_px);
    glUseProgram(m_downsampleProgram.id());
    for (int i = 1; i < m_levels; ++i) {
        const Level& source = m_chain[static_cast<std::size_t>(i - 1)];
        const Level& target = m_chain[static_cast<std::size_t>(i)];
        const auto [x, y] = texel(source.width_px, source.height_px);
        glProgramUniform2f(m_downsampleProgram.id(), kSourceTexel, x, y);
        glBindTextureUnit(0, source.texture.id());
        draw(target.framebuffer.id(), target.width_px, target.height_px);
    }

    // Up: each level added onto the next larger one.
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE, GL_ONE);
    glUseProgram(m_upsampleProgram.id());
    for (int i = m_levels - 1; i > 0; --i) {
        const Level& source = m_chain[static_cast<std::size_t>(i)];
        const Level& target = m_chain[static_cast<std::size_t>(i - 1)];
        const auto [x, y] = texel(source.width_px, source.height_px);
        glProgramUniform2f(m_upsampleProgram.id(), kSourceTexel, x, y);
        glBindTextureUnit(0, source.texture.id());
        draw(target.framebuffer.id(), target.width_px, target.height_px);
    }
    glDisable(GL_BLEND);
    // A sampler left bound would silently override the caller's texture filter on this unit.
    glBindSampler(0, 0);
}

float BloomPass::glowScale() const noexcept { return m_levels > 0 ? m_intensity / static_cast<float>(m_levels) : 0.0f; }

void BloomPass::run(GLuint hdrTexture, GLuint hdrFramebuffer) noexcept {
    if (m_levels == 0) return;
    runChain(hdrTexture);
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE, GL_ONE);
    glBindVertexArray(m_emptyVao.id());
    const float texelX = 1.0f / static_cast<float>(m_chain[0].width_px);
    const float texelY = 1.0f / static_cast<float>(m_chain[0].height_px);
    glProgramUniform2f(m_compositeProgram.id(), kSourceTexel, texelX, texelY);
    glProgramUniform1f(m_compositeProgram.id(), kScale, glowScale());
    glUseProgram(m_compositeProgram.id());
    glBindTextureUnit(0, glow());
    draw(hdrFramebuffer, m_eyeWidth_px, m_eyeHeight_px);
    glDisable(GL_BLEND);
}

}  // namespace cw::render::passes
