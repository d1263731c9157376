#include "StereoComposer.h"

#include <cstring>

#include <glm/gtc/type_ptr.hpp>

#include "gl/GlProgram.h"

namespace cw::render::detail {

StereoComposer StereoComposer::create(StereoMode mode, int width_px, int height_px) {
    StereoComposer composer;
    composer.m_mode = mode;
    composer.m_width_px = width_px;
    composer.m_height_px = height_px;
    if (mode == StereoMode::Anaglyph) {
        composer.m_anaglyphProgram = gl::buildProgram("fullscreen.vert.glsl", "compose.frag.glsl", {});
        const glm::mat3 left = duboisLeftMatrix();
        const glm::mat3 right = duboisRightMatrix();
        glProgramUniformMatrix3fv(composer.m_anaglyphProgram.id(), 0, 1, GL_FALSE, glm::value_ptr(left));
        glProgramUniformMatrix3fv(composer.m_anaglyphProgram.id(), 1, 1, GL_FALSE, glm::value_ptr(right));
        GLuint vao = 0;
        glCreateVertexArrays(1, &vao);
        composer.m_emptyVertexArray = gl::VertexArray(vao);
    }
    composer.allocate();
    return composer;
}

void StereoComposer::allocate() {
    m_composed = gl::createTexture2D(GL_RGBA8, m_width_px, m_height_px, GL_LINEAR);
    m_composedFramebuffer = gl::createFramebuffer();
    glNamedFramebufferTexture(m_composedFramebuffer.id(), GL_COLOR_ATTACHMENT0, m_composed.id(), 0);
    m_eyeImages.clear();
    m_eyeFramebuffers.clear();
    const int images = m_mode == StereoMode::Anaglyph ? 2 : m_mode == StereoMode::QuadBuffer ? 1 : 0;
    for (int i = 0; i < images; ++i) {
        gl::Texture& image =
            m_eyeImages.emplace_back(gl::createTexture2D(GL_RGBA8, m_width_px, m_height_px, GL_LINEAR));
        gl::Framebuffer& framebuffer = m_eyeFramebuffers.emplace_back(gl::createFramebuffer());
        glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, image.id(), 0);
    }
}

void StereoComposer::resize(int width_px, int height_px) {
    if (width_px == m_width_px && height_px == m_height_px) return;
    m_width_px = width_px;
    m_height_px = height_px;
    allocate();
}

EyeDestination StereoComposer::destination(Eye eye) const noexcept {
    const Viewport whole{0, 0, m_width_px, m_height_px};
    if (m_mode == StereoMode::Anaglyph)
        return {m_eyeFramebuffers[eye == Eye::Right ? 1 : 0].id(), whole};
    if (m_mode == StereoMode::QuadBuffer && eye == Eye::Right) return {m_eyeFramebuffers[0].id(), whole};
    return {m_composedFramebuffer.id(), eyeViewport(m_mode, eye, m_width_px, m_height_px)};
}

void StereoComposer::compose() const noexcept {
    if (m_mode != StereoMode::Anaglyph) return;
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m_composedFramebuffer.id());
    glViewport(0, 0, m_width_px, m_height_px);
    glBindTextureUnit(0, m_eyeImages[0].id());
    glBindTextureUnit(1, m_eyeImages[1].id());
    glUseProgram(m_anaglyphProgram.id());
    glBindVertexArray(m_emptyVertexArray.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

void StereoComposer::present(const Viewport& to, bool quadBuffer) const noexcept {
    if (to.width_px <= 0 || to.height_px <= 0) return;
    const GLenum filter = to.width_px == m_width_px && to.height_px == m_height_px ? GL_NEAREST : GL_LINEAR;
    const auto blit = [&](GLuint source) {
        glBlitNamedFramebuffer(source, 0, 0, 0, m_width_px, m_height_px, to.x_px, to.y_px, to.x_px + to.width_px,
                               to.y_px + to.height_px, GL_COLOR_BUFFER_BIT, filter);
    };
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    GLboolean stereo = GL_FALSE;
    glGetBooleanv(GL_STEREO, &stereo);  // GL_BACK_LEFT / RIGHT exist only in a stereo default framebuffer
    if (!quadBuffer || stereo != GL_TRUE) {
        glNamedFramebufferDrawBuffer(0, GL_BACK);
        blit(m_composedFramebuffer.id());
        return;
    }
    const bool twoImages = m_mode == StereoMode::QuadBuffer;
    glNamedFramebufferDrawBuffer(0, GL_BACK_LEFT);
    blit(m_composedFramebuffer.id());
    glNamedFramebufferDrawBuffer(0, GL_BACK_RIGHT);
    blit(twoImages ? m_eyeFramebuffers[0].id() : m_composedFramebuffer.id());
    glNamedFramebufferDrawBuffer(0, GL_BACK);
}

Image StereoComposer::read() const {
    Image image;
    image.width = m_width_px;
    image.height = m_height_px;
    image.channels = 3;
    image.pixels.resize(static_cast<std::size_t>(m_width_px) * static_cast<std::size_t>(m_height_px) * 3u);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    glGetTextureImage(m_composed.id(), 0, GL_RGB, GL_UNSIGNED_BYTE, static_cast<GLsizei>(image.pixels.size()),
                      image.pixels.data());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    // GL's rows run bottom to top; images run top to bottom.
    const std::size_t rowBytes = image.rowBytes();
    std::vector<std::uint8_t> row(rowBytes);
    for (int y = 0; y < m_height_px / 2; ++y) {
        std::uint8_t* top = image.row(y);
        std::uint8_t* bottom = image.row(m_height_px - 1 - y);
        std::memcpy(row.data(), top, rowBytes);
        std::memcpy(top, bottom, rowBytes);
        std::memcpy(bottom, row.data(), rowBytes);
    }
    return image;
}

}  // namespace cw::render::detail
