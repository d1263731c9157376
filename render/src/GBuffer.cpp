#include "GBuffer.h"

namespace cw::render::detail {

GBuffer::GBuffer(int width_px, int height_px) : m_width_px(width_px), m_height_px(height_px) {
    m_depth = gl::createTexture2D(GL_DEPTH_COMPONENT32F, width_px, height_px, GL_NEAREST);
    m_albedoSpecular = gl::createTexture2D(GL_RGBA8, width_px, height_px, GL_NEAREST);
    m_normal = gl::createTexture2D(GL_RG16_SNORM, width_px, height_px, GL_NEAREST);
    m_hdr = gl::createTexture2D(GL_RGBA16F, width_px, height_px, GL_NEAREST);
    m_ldr = gl::createTexture2D(GL_RGBA8, width_px, height_px, GL_LINEAR);

    m_geometry = gl::createFramebuffer();
    glNamedFramebufferTexture(m_geometry.id(), GL_DEPTH_ATTACHMENT, m_depth.id(), 0);
    glNamedFramebufferTexture(m_geometry.id(), GL_COLOR_ATTACHMENT0, m_albedoSpecular.id(), 0);
    glNamedFramebufferTexture(m_geometry.id(), GL_COLOR_ATTACHMENT1, m_normal.id(), 0);
    const GLenum geometryBuffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glNamedFramebufferDrawBuffers(m_geometry.id(), 2, geometryBuffers);

    // The lighting pass tests against the depth (never writing it) to light only what it shows.
    m_hdrFramebuffer = gl::createFramebuffer();
    glNamedFramebufferTexture(m_hdrFramebuffer.id(), GL_COLOR_ATTACHMENT0, m_hdr.id(), 0);
    glNamedFramebufferTexture(m_hdrFramebuffer.id(), GL_DEPTH_ATTACHMENT, m_depth.id(), 0);
    m_ldrFramebuffer = gl::createFramebuffer();
    glNamedFramebufferTexture(m_ldrFramebuffer.id(), GL_COLOR_ATTACHMENT0, m_ldr.id(), 0);
    glNamedFramebufferTexture(m_ldrFramebuffer.id(), GL_DEPTH_ATTACHMENT, m_depth.id(), 0);
}

void GBuffer::bindGeometry() const noexcept {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m_geometry.id());
    glViewport(0, 0, m_width_px, m_height_px);
    const float zero = 0.0f;
    glClearNamedFramebufferfv(m_geometry.id(), GL_DEPTH, 0, &zero);
}

void GBuffer::bindHdr() const noexcept {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m_hdrFramebuffer.id());
    glViewport(0, 0, m_width_px, m_height_px);
}

void GBuffer::bindLdr() const noexcept {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m_ldrFramebuffer.id());
    glViewport(0, 0, m_width_px, m_height_px);
}

}  // namespace cw::render::detail
