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
    pass.m_program = gl::buildProgram("fullscreen.vert.glsl", "lighting.frag.glsl", defines);
    pass.m_emptyVertexArray = emptyVertexArray();
    pass.m_effects = effects;
    pass.m_cascades = cascades;
    return pass;
}

void LightingPass::run(const GBuffer& gbuffer, const LightingInputs& inputs, glm::ivec2 origin_px) const noexcept {
    const GLuint program = m_program.id();
    glProgramUniform2i(program, kOrigin, origin_px.x, origin_px.y);
    glProgramUniform4fv(program, kRay, 1, glm::value_ptr(inputs.ray));
    glProgramUniform1f(program, kNear, inputs.near_view);
    glProgramUniformMatrix3fv(program, kCityFromView, 1, GL_FALSE, glm::value_ptr(inputs.cityFromView));
    glProgramUniform3fv(program, kSunView, 1, glm::value_ptr(inputs.sun_view));
    glProgramUniform3fv(program, kUpView, 1, glm::value_ptr(inputs.up_view));
    glProgramUniform3fv(program, kSunCity, 1, glm::value_ptr(inputs.sun_city));
    // exp(-density d_city) = exp2(-density log2(e) d_view / scale).
    glProgramUniform1f(program, kFogDensity, inputs.fogDensity_perCity_m * inputs.cityPerView * 1.44269504f);
    glBindTextureUnit(kDepthUnit, gbuffer.depth());
    glBindTextureUnit(kAlbedoUnit, gbuffer.albedoSpecular());
    glBindTextureUnit(kNormalUnit, gbuffer.normal());
    if (m_effects.ssao) glBindTextureUnit(kAoUnit, inputs.aoTexture);
    if (m_effects.shadows) {
        const float texel = 1.0f / static_cast<float>(inputs.shadowMapSize_px);
        glProgramUniform2f(program, kShadowTexel, texel, texel);
        glProgramUniform1f(program, kShadowFadeStart, inputs.shadowFadeStart_view);
        glProgramUniform1f(program, kShadowFadeEnd, inputs.shadowFadeEnd_view);
        glProgramUniform1fv(program, kShadowNormalOffset, m_cascades, inputs.shadowNormalOffset_view.data());
        glProgramUniformMatrix4fv(program, kShadowFromView, m_cascades, GL_FALSE,
                                  glm::value_ptr(inputs.shadowFromView[0]));
        glBindTextureUnit(kShadowUnit, inputs.shadowTexture);
    }
    glUseProgram(program);
    glBindVertexArray(m_emptyVertexArray.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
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
