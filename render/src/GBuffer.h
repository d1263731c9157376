#pragma once
/// \file
/// The targets one eye is drawn through, at that eye's viewport size: the G-buffer (D32F reversed-Z
/// depth, RGBA8 albedo + specular level, RG16_SNORM octahedral view-space normal), the RGBA16F
/// lighting result (with bloom) and the RGBA8 tone-mapped image FXAA reads. Eyes of one size share
/// one set, drawn one after the other.

#include "gl/GlObjects.h"

namespace cw::render::detail {

class GBuffer {
public:
    /// Allocates every target at width_px x height_px (> 0).
    GBuffer(int width_px, int height_px);

    int width_px() const noexcept { return m_width_px; }
    int height_px() const noexcept { return m_height_px; }

    GLuint depth() const noexcept { return m_depth.id(); }
    GLuint albedoSpecular() const noexcept { return m_albedoSpecular.id(); }
    GLuint normal() const noexcept { return m_normal.id(); }
    GLuint hdr() const noexcept { return m_hdr.id(); }
    GLuint ldr() const noexcept { return m_ldr.id(); }

    /// Binds the G-buffer framebuffer with the viewport over it and clears depth to 0 (reversed
    /// Z: the sky). Colour is not cleared: the lighting pass reads it only where depth > 0.
    void bindGeometry() const noexcept;
    /// Binds the HDR framebuffer (lighting) with the viewport over it.
    void bindHdr() const noexcept;
    /// Binds the LDR framebuffer (tone mapping before FXAA) with the viewport over it.
    void bindLdr() const noexcept;

private:
    int m_width_px = 0;
    int m_height_px = 0;
    gl::Texture m_depth;
    gl::Texture m_albedoSpecular;
    gl::Texture m_normal;
    gl::Texture m_hdr;
    gl::Texture m_ldr;
    gl::Framebuffer m_geometry;
    gl::Framebuffer m_hdrFramebuffer;
    gl::Framebuffer m_ldrFramebuffer;
};

}  // namespace cw::render::detail
