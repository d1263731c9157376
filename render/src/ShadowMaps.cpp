#include "ShadowMaps.h"

#include <utility>

#include <glm/gtc/type_ptr.hpp>

#include "gl/GlProgram.h"

namespace cw::render::detail {

ShadowMaps ShadowMaps::create(int size_px, int cascades) {
    ShadowMaps maps;
    maps.m_size_px = size_px;
    maps.m_cascades = cascades;
    maps.m_program = gl::buildProgram("shadow.vert.glsl", "shadow.frag.glsl", {});
    const std::string clipDefines[] = {"CW_CLIP"};
    maps.m_clipProgram = gl::buildProgram("shadow.vert.glsl", "shadow.frag.glsl", clipDefines);
    maps.addSet();
    return maps;
}

std::size_t ShadowMaps::addSet() {
    Set set;
    set.texture = gl::createTexture2D(GL_DEPTH_COMPONENT32F, m_size_px, m_size_px, GL_LINEAR, m_cascades);
    glTextureParameteri(set.texture.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTextureParameteri(set.texture.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    for (int layer = 0; layer < m_cascades; ++layer) {
        gl::Framebuffer framebuffer = gl::createFramebuffer();
        glNamedFramebufferTextureLayer(framebuffer.id(), GL_DEPTH_ATTACHMENT, set.texture.id(), 0, layer);
        glNamedFramebufferDrawBuffer(framebuffer.id(), GL_NONE);
        set.layers.push_back(std::move(framebuffer));
    }
    m_sets.push_back(std::move(set));
    return m_sets.size() - 1;
}

std::uint32_t ShadowMaps::render(std::size_t set, const GpuScene& scene, std::span<const glm::dmat4> clip_city,
                                 std::span<const DrawRange> plain, std::span<const DrawRange> clipped) const noexcept {
    if (set >= m_sets.size()) return 0;
    const std::vector<gl::Framebuffer>& layers = m_sets[set].layers;
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glEnable(GL_CULL_FACE);
    glCullFace(GL_FRONT);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glViewport(0, 0, m_size_px, m_size_px);
    scene.bind();
    std::uint32_t drawCalls = 0;
    const float one = 1.0f;
    for (std::size_t c = 0; c < layers.size() && c < clip_city.size(); ++c) {
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, layers[c].id());
        glClearNamedFramebufferfv(layers[c].id(), GL_DEPTH, 0, &one);
        const glm::mat4 clip(clip_city[c]);
        for (const auto& [program, ranges] : {std::pair{&m_program, plain}, std::pair{&m_clipProgram, clipped}}) {
            if (c >= ranges.size() || ranges[c].empty()) continue;
            glProgramUniformMatrix4fv(program->id(), 0, 1, GL_FALSE, glm::value_ptr(clip));
            glUseProgram(program->id());
            scene.draw(ranges[c]);
            ++drawCalls;
        }
    }
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glCullFace(GL_BACK);
    return drawCalls;
}

}  // namespace cw::render::detail
