#include "passes/SsaoPass.h"

#include <array>
#include <cassert>
#include <string>
#include <utility>

#include "gl/GlProgram.h"

namespace cw::render::passes {
namespace {

// Uniform locations fixed in the shaders (layout(location = ...)).
constexpr GLint kSsaoTexelToView = 0;
constexpr GLint kSsaoDepthToDistance = 1;
constexpr GLint kSsaoRadius = 2;
constexpr GLint kSsaoMaxRadius = 3;
constexpr GLint kSsaoSampleCount = 4;
constexpr GLint kSsaoFullSize = 5;
constexpr GLint kSsaoPixelsPerMetreAt1m = 6;
constexpr GLint kBlurRcpSize = 0;

// Samples per pixel. With the 3x3 interleaving and the 3x3 blur each pixel's result draws on
// 72 sample positions. On llvmpipe at 480 x 540 each sample beyond the fourth costs about
// 0.35 ms; six already show banding along a street seen at a grazing angle.
constexpr int kSampleCount = 8;
// Large kernels on screen (a facade next to the eye) cost cache misses, not quality: clamp them.
constexpr float kMaxRadiusPerImageHeight = 1.0f / 12.0f;

gl::Framebuffer framebufferFor(const gl::Texture& texture) {
    gl::Framebuffer framebuffer = gl::createFramebuffer();
    glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, texture.id(), 0);
    glNamedFramebufferDrawBuffer(framebuffer.id(), GL_COLOR_ATTACHMENT0);
    return framebuffer;
}

void drawFullscreenTriangle(GLuint framebuffer) {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

}  // namespace

SsaoPass::SsaoPass(gl::Program ssao, gl::Program blurX, gl::Program blurY, gl::VertexArray emptyVao,
                   gl::Sampler nearest) noexcept
    : m_ssaoProgram(std::move(ssao)),
      m_blurXProgram(std::move(blurX)),
      m_blurYProgram(std::move(blurY)),
      m_emptyVao(std::move(emptyVao)),
      m_nearestSampler(std::move(nearest)) {}

SsaoPass SsaoPass::create() {
    gl::Program ssao = gl::buildProgram("fullscreen.vert.glsl", "ssao.frag.glsl", {});
    gl::Program blurX = gl::buildProgram("fullscreen.vert.glsl", "ssao_blur.frag.glsl", {});
    const std::array<std::string, 1> vertical{"SSAO_BLUR_VERTICAL"};
    gl::Program blurY = gl::buildProgram("fullscreen.vert.glsl", "ssao_blur.frag.glsl", vertical);
    glObjectLabel(GL_PROGRAM, ssao.id(), -1, "SsaoPass ssao");
    glObjectLabel(GL_PROGRAM, blurX.id(), -1, "SsaoPass blur x");
    glObjectLabel(GL_PROGRAM, blurY.id(), -1, "SsaoPass blur y");
    glProgramUniform1i(ssao.id(), kSsaoSampleCount, kSampleCount);

    gl::Sampler nearest = gl::createSampler();
    glSamplerParameteri(nearest.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glSamplerParameteri(nearest.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glSamplerParameteri(nearest.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(nearest.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(nearest.id(), GL_TEXTURE_COMPARE_MODE, GL_NONE);
    return SsaoPass(std::move(ssao), std::move(blurX), std::move(blurY), gl::createVertexArray(), std::move(nearest));
}

void SsaoPass::resize(int eyeWidth_px, int eyeHeight_px) {
    assert(eyeWidth_px > 0 && eyeHeight_px > 0 && "cw::render::passes::SsaoPass::resize(): size must be positive");
    if (eyeWidth_px == m_eyeWidth_px && eyeHeight_px == m_eyeHeight_px) return;
    m_eyeWidth_px = eyeWidth_px;
    m_eyeHeight_px = eyeHeight_px;
    m_aoWidth_px = (eyeWidth_px + 1) / 2;
    m_aoHeight_px = (eyeHeight_px + 1) / 2;
    // RG32F, not RG16F: llvmpipe reads 32-bit floats faster than it converts halves.
    m_rawTexture = gl::createTexture2D(GL_RG32F, m_aoWidth_px, m_aoHeight_px, GL_NEAREST);
    m_blurredXTexture = gl::createTexture2D(GL_RG32F, m_aoWidth_px, m_aoHeight_px, GL_NEAREST);
    m_aoTexture = gl::createTexture2D(GL_R8, m_aoWidth_px, m_aoHeight_px, GL_LINEAR);
    glObjectLabel(GL_TEXTURE, m_aoTexture.id(), -1, "SsaoPass ao");
    m_rawFramebuffer = framebufferFor(m_rawTexture);
    m_blurredXFramebuffer = framebufferFor(m_blurredXTexture);
    m_aoFramebuffer = framebufferFor(m_aoTexture);

    glProgramUniform2i(m_ssaoProgram.id(), kSsaoFullSize, eyeWidth_px, eyeHeight_px);
    glProgramUniform1f(m_ssaoProgram.id(), kSsaoMaxRadius, kMaxRadiusPerImageHeight * static_cast<float>(eyeHeight_px));
    const float rcpAoWidth = 1.0f / static_cast<float>(m_aoWidth_px);
    const float rcpAoHeight = 1.0f / static_cast<float>(m_aoHeight_px);
    glProgramUniform2f(m_blurXProgram.id(), kBlurRcpSize, rcpAoWidth, rcpAoHeight);
    glProgramUniform2f(m_blurYProgram.id(), kBlurRcpSize, rcpAoWidth, rcpAoHeight);
}

GLuint SsaoPass::run(GLuint depthTexture, GLuint normalTexture, const glm::mat4& projection,
                     float radius_view) noexcept {
    assert(m_aoTexture && "cw::render::passes::SsaoPass::run(): call resize() first");
    assert(radius_view > 0.0f && "cw::render::passes::SsaoPass::run(): radius must be positive");
    if (!m_aoTexture) return 0;

    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_CULL_FACE);
    glViewport(0, 0, m_aoWidth_px, m_aoHeight_px);
    glBindVertexArray(m_emptyVao.id());

    // x_ndc = (P00 x + P20 z) / -z and likewise for y, with x_ndc = (t + 0.5) * 2 / size - 1 at
    // texel t: x = d * (t * 2 / (size P00) + ((1 / size - 1) + P20) / P00) at distance d = -z.
    const float width = static_cast<float>(m_eyeWidth_px);
    const float height = static_cast<float>(m_eyeHeight_px);
    const GLuint ssao = m_ssaoProgram.id();
    glProgramUniform4f(ssao, kSsaoTexelToView, 2.0f / (width * projection[0][0]), 2.0f / (height * projection[1][1]),
                       (1.0f / width - 1.0f + projection[2][0]) / projection[0][0],
                       (1.0f / height - 1.0f + projection[2][1]) / projection[1][1]);
    glProgramUniform2f(ssao, kSsaoDepthToDistance, projection[2][2], projection[3][2]);
    glProgramUniform1f(ssao, kSsaoRadius, radius_view);
    glProgramUniform1f(ssao, kSsaoPixelsPerMetreAt1m, 0.5f * height * projection[1][1]);
    glUseProgram(ssao);
    glBindTextureUnit(0, depthTexture);
    glBindTextureUnit(1, normalTexture);
    glBindSampler(0, m_nearestSampler.id());
    glBindSampler(1, m_nearestSampler.id());
    drawFullscreenTriangle(m_rawFramebuffer.id());

    glUseProgram(m_blurXProgram.id());
    glBindTextureUnit(0, m_rawTexture.id());
    drawFullscreenTriangle(m_blurredXFramebuffer.id());
    glUseProgram(m_blurYProgram.id());
    glBindTextureUnit(0, m_blurredXTexture.id());
    drawFullscreenTriangle(m_aoFramebuffer.id());
    // Samplers left bound would silently override the caller's texture filters on these units.
    glBindSampler(0, 0);
    glBindSampler(1, 0);
    return m_aoTexture.id();
}

}  // namespace cw::render::passes
