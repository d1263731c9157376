#include "passes/FxaaPass.h"

#include <cassert>
#include <utility>

#include "gl/GlProgram.h"

namespace cw::render::passes {
namespace {

constexpr GLint kRcpFrame = 0;  // layout(location = 0) in fxaa.frag.glsl

gl::Sampler clampedSampler(GLenum filter) {
    gl::Sampler sampler = gl::createSampler();
    glSamplerParameteri(sampler.id(), GL_TEXTURE_MIN_FILTER, static_cast<GLint>(filter));
    glSamplerParameteri(sampler.id(), GL_TEXTURE_MAG_FILTER, static_cast<GLint>(filter));
    glSamplerParameteri(sampler.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(sampler.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return sampler;
}

}  // namespace

FxaaPass::FxaaPass(gl::Program program, gl::VertexArray emptyVao, gl::Sampler nearest, gl::Sampler bilinear) noexcept
    : m_program(std::move(program)),
      m_emptyVao(std::move(emptyVao)),
      m_nearestSampler(std::move(nearest)),
      m_bilinearSampler(std::move(bilinear)) {}

FxaaPass FxaaPass::create() {
    gl::Program program = gl::buildProgram("fullscreen.vert.glsl", "fxaa.frag.glsl", {});
    glObjectLabel(GL_PROGRAM, program.id(), -1, "FxaaPass");
    // The 3x3 neighbourhood goes through the nearest sampler (exact, and cheap on llvmpipe); the
    // taps along the edge need bilinear filtering between texels.
    return FxaaPass(std::move(program), gl::createVertexArray(), clampedSampler(GL_NEAREST), clampedSampler(GL_LINEAR));
}

void FxaaPass::run(GLuint ldrTexture, int width_px, int height_px) noexcept {
    assert(width_px > 0 && height_px > 0 && "cw::render::passes::FxaaPass::run(): size must be positive");
    if (width_px <= 0 || height_px <= 0) return;
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_CULL_FACE);
    glBindVertexArray(m_emptyVao.id());
    glProgramUniform2f(m_program.id(), kRcpFrame, 1.0f / static_cast<float>(width_px),
                       1.0f / static_cast<float>(height_px));
    glUseProgram(m_program.id());
    glBindTextureUnit(0, ldrTexture);
    glBindTextureUnit(1, ldrTexture);
    glBindSampler(0, m_nearestSampler.id());
    glBindSampler(1, m_bilinearSampler.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    // Samplers left bound would silently override the caller's texture filters on these units.
    glBindSampler(0, 0);
    glBindSampler(1, 0);
}

}  // namespace cw::render::passes
