#include "LightingPass.h"

#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "gl/GlProgram.h"

namespace cw::render::detail {
namespace {

// Fixed sampler units of lighting.frag.glsl.
constexpr GLuint kDepthUnit = 0;
constexpr GLuint kAlbedoUnit = 1;
constexpr GLuint kNormalUnit = 2;
constexpr GLuint kAoUnit = 3;
constexpr GLuint kShadowUnit = 4;

// Its uniform locations.
constexpr GLint kRay = 0;
constexpr GLint kCityFromView = 1;
constexpr GLint kSunView = 2;
constexpr GLint kUpView = 3;
constexpr GLint kSunCity = 4;
constexpr GLint kNear = 5;
constexpr GLint kFogDensity = 6;
constexpr GLint kOrigin = 7;
constexpr GLint kShadowTexel = 8;
constexpr GLint kShadowFadeStart = 9;
constexpr GLint kShadowFadeEnd = 10;
constexpr GLint kShadowNormalOffset = 11;
constexpr GLint kShadowFromView = 16;

gl::VertexArray emptyVertexArray() {
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    return gl::VertexArray(id);
}

// The defines of tonemap.glsl for `effects`.
void addTonemapDefines(const Effects& effects, std::vector<std::string>& defines) {
    if (effects.tonemap) defines.emplace_back("CW_TONEMAP");
    if (effects.fxaa) defines.emplace_back("CW_LUMA_IN_ALPHA");
}

}  // namespace

LightingPass LightingPass::create(const Effects& effects, int cascades) {
    std::vector<std::string> defines;
    if (effects.shadows) {
        defines.emplace_back("CW_SHADOWS");
        defines.push_back("CW_CASCADES " + std::to_string(cascades));
    }
    if (effects.ssao) defines.emplace_back("CW_SSAO");
    if (effects.sky) defines.emplace_back("CW_SKY");
    if (effects.fog) defines.emplace_back("CW_FOG");
    if (!effects.bloom) {
        defines.emplace_back("CW_TONEMAP_OUTPUT");
        addTonemapDefines(effects, defines);
    }
    LightingPass pass;
    pass.m_depthTested = effects.bloom || effects.fxaa;
    if (pass.m_depthTested) {
        // Its targets are the G-buffer's own, with its depth attached: sky and geometry apart.
        defines.emplace_back("CW_ONLY_SKY");
        pass.m_skyProgram = gl::buildProgram("fullscreen.vert.glsl", "lighting.frag.glsl", defines);
        defines.back() = "CW_ONLY_GEOMETRY";
    }
    pass.m_program = gl::buildProgram("fullscreen.vert.glsl", "lighting.frag.glsl", defines);
    pass.m_emptyVertexArray = emptyVertexArray();
    pass.m_effects = effects;
    pass.m_cascades = cascades;
    return pass;
}

void LightingPass::setInputs(GLuint program, const LightingInputs& inputs, glm::ivec2 origin_px) const noexcept {
    glProgramUniform2i(program, kOrigin, origin_px.x, origin_px.y);
    glProgramUniform4fv(program, kRay, 1, glm::value_ptr(inputs.ray));
    glProgramUniformMatrix3fv(program, kCityFromView, 1, GL_FALSE, glm::value_ptr(inputs.cityFromView));
    glProgramUniform3fv(program, kSunCity, 1, glm::value_ptr(inputs.sun_city));
    if (program == m_skyProgram.id()) return;  // the sky's program has no other uniform
    glProgramUniform1f(program, kNear, inputs.near_view);
    glProgramUniform3fv(program, kSunView, 1, glm::value_ptr(inputs.sun_view));
    glProgramUniform3fv(program, kUpView, 1, glm::value_ptr(inputs.up_view));
    // exp(-density d_city) = exp2(-density log2(e) d_view / scale).
    glProgramUniform1f(program, kFogDensity, inputs.fogDensity_perCity_m * inputs.cityPerView * 1.44269504f);
    if (m_effects.shadows) {
        const float texel = 1.0f / static_cast<float>(inputs.shadowMapSize_px);
        glProgramUniform2f(program, kShadowTexel, texel, texel);
        glProgramUniform1f(program, kShadowFadeStart, inputs.shadowFadeStart_view);
        glProgramUniform1f(program, kShadowFadeEnd, inputs.shadowFadeEnd_view);
        glProgramUniform1fv(program, kShadowNormalOffset, m_cascades, inputs.shadowNormalOffset_view.data());
        glProgramUniformMatrix4fv(program, kShadowFromView, m_cascades, GL_FALSE,
                                  glm::value_ptr(inputs.shadowFromView[0]));
    }
}

void LightingPass::run(const GBuffer& gbuffer, const LightingInputs& inputs, glm::ivec2 origin_px) const noexcept {
    setInputs(m_program.id(), inputs, origin_px);
    glBindTextureUnit(kDepthUnit, gbuffer.depth());
    glBindTextureUnit(kAlbedoUnit, gbuffer.albedoSpecular());
    glBindTextureUnit(kNormalUnit, gbuffer.normal());
    if (m_effects.ssao) glBindTextureUnit(kAoUnit, inputs.aoTexture);
    if (m_effects.shadows) glBindTextureUnit(kShadowUnit, inputs.shadowTexture);
    glBindVertexArray(m_emptyVertexArray.id());
    if (!m_depthTested) {
        glUseProgram(m_program.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
        return;
    }
    // The screen triangle lies at depth 0, where the G-buffer holds 0 for the sky (reversed Z, its
    // clear value): EQUAL draws the sky, LESS the geometry. The depth is read, never written, and
    // the barrier makes the G-buffer pass's writes visible to the shaders' fetches of it.
    setInputs(m_skyProgram.id(), inputs, origin_px);
    glTextureBarrier();
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_EQUAL);
    glUseProgram(m_skyProgram.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthFunc(GL_LESS);
    glUseProgram(m_program.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    glDisable(GL_DEPTH_TEST);
}

TonemapPass TonemapPass::create(const Effects& effects) {
    std::vector<std::string> defines;
    addTonemapDefines(effects, defines);
    TonemapPass pass;
    pass.m_program = gl::buildProgram("fullscreen.vert.glsl", "tonemap.frag.glsl", defines);
    pass.m_emptyVertexArray = emptyVertexArray();
    glProgramUniform1f(pass.m_program.id(), 1, 1.0f);
    return pass;
}

void TonemapPass::run(GLuint hdrTexture, GLuint glowTexture, float glowScale, glm::ivec2 origin_px) const noexcept {
    glProgramUniform2i(m_program.id(), 0, origin_px.x, origin_px.y);
    // No glow: texture 0 reads as black (an incomplete texture), and the scale keeps it out anyway.
    glProgramUniform1f(m_program.id(), 2, glowTexture != 0 ? glowScale : 0.0f);
    glBindTextureUnit(0, hdrTexture);
    glBindTextureUnit(1, glowTexture);
    glUseProgram(m_program.id());
    glBindVertexArray(m_emptyVertexArray.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

}  // namespace cw::render::detail
