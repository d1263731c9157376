#include "DepthProbe.h"

#include <epoxy/gl.h>

namespace cw::render::detail {

void DepthProbe::capture(GLuint depthTexture, int width_px, int height_px, Eye eye, double near_m) noexcept {
    const std::size_t bytes = static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * sizeof(float);
    if (bytes > m_capacity_bytes) {
        m_buffer = gl::createBuffer(static_cast<GLsizeiptr>(bytes), nullptr, GL_CLIENT_STORAGE_BIT);
        m_capacity_bytes = bytes;
    }
    // Into a bound pixel-pack buffer, glGetTextureImage only queues the copy.
    glBindBuffer(GL_PIXEL_PACK_BUFFER, m_buffer.id());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTextureImage(depthTexture, 0, GL_DEPTH_COMPONENT, GL_FLOAT, static_cast<GLsizei>(bytes), nullptr);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    m_width_px = width_px;
    m_height_px = height_px;
    m_eye = eye;
    m_near_m = near_m;
}

DepthImage DepthProbe::read() const {
    DepthImage image;
    if (!m_buffer || m_width_px <= 0 || m_height_px <= 0) return image;
    image.eye = m_eye;
    image.width_px = m_width_px;
    image.height_px = m_height_px;
    image.near_m = m_near_m;
    image.depth.resize(static_cast<std::size_t>(m_width_px) * static_cast<std::size_t>(m_height_px));
    glGetNamedBufferSubData(m_buffer.id(), 0, static_cast<GLsizeiptr>(image.depth.size() * sizeof(float)), image.depth.data());
    return image;
}

}  // namespace cw::render::detail
