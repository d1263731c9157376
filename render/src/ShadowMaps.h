#pragma once
/// \file
/// The GL side of the cascaded sun shadows: a D32F 2D array texture with one layer per cascade
/// (compare mode on, so the lighting pass samples it as sampler2DArrayShadow with hardware PCF),
/// and the depth-only pass that fills it from the scene's indirect draws. The cascade fitting is
/// ShadowCascades.h.

#include <span>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "GpuScene.h"
#include "gl/GlObjects.h"

namespace cw::render::detail {

class ShadowMaps {
public:
    /// Maps of size_px x size_px, `cascades` layers; compiles the shadow programs (throws
    /// cw::Error when one does not build, gl::buildProgram()).
    static ShadowMaps create(int size_px, int cascades);

    /// Draws each cascade c with its light clip matrix (`clip_city[c]`, zero-to-one depth): its
    /// `plain[c]` range depth only, its `clipped[c]` range (clusters reaching into a landmark clip
    /// zone, GpuScene::addCommands()) with the program that leaves out what the zones clear, so a
    /// cleared block casts nothing. Front faces are culled (the maps hold the far sides of closed
    /// prisms, so lit faces cannot shadow themselves), with a small constant offset on top.
    /// Returns the number of draw calls.
    std::uint32_t render(const GpuScene& scene, std::span<const glm::dmat4> clip_city, std::span<const DrawRange> plain,
                         std::span<const DrawRange> clipped) const noexcept;

    GLuint texture() const noexcept { return m_texture.id(); }
    int size_px() const noexcept { return m_size_px; }
    int cascades() const noexcept { return m_cascades; }

private:
    ShadowMaps() = default;

    int m_size_px = 0;
    int m_cascades = 0;
    gl::Texture m_texture;
    std::vector<gl::Framebuffer> m_layers;
    gl::Program m_program;      // depth only
    gl::Program m_clipProgram;  // with the landmark clip zones
};

}  // namespace cw::render::detail
