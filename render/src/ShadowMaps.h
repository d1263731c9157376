#pragma once
/// \file
/// The GL side of the cascaded sun shadows: sets of maps, each a D32F 2D array texture with one
/// layer per cascade (compare mode on, so the lighting pass samples it as sampler2DArrayShadow
/// with hardware PCF), and the depth-only pass that fills one from the scene's indirect draws. The cascade fitting is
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
    /// One set of maps of size_px x size_px, `cascades` layers; compiles the shadow programs (throws
    /// cw::Error when one does not build, gl::buildProgram()).
    static ShadowMaps create(int size_px, int cascades);

    /// Another set of maps, of the same size and layers (a wall's screens each keep theirs, so
    /// none is drawn again while its light volumes stay); returns its index.
    std::size_t addSet();
    std::size_t sets() const noexcept { return m_sets.size(); }

    /// Draws each cascade c of map set `set` with its light clip matrix (`clip_city[c]`, zero-to-one
    /// depth): its `plain[c]` range depth only, its `clipped[c]` range (clusters reaching into a
    /// landmark clip zone, GpuScene::addCommands()) with the program that leaves out what the zones
    /// clear, so a cleared block casts nothing. Front faces are culled (the maps hold the far sides
    /// of closed prisms, so lit faces cannot shadow themselves), with a small constant offset on
    /// top. Returns the number of draw calls.
    std::uint32_t render(std::size_t set, const GpuScene& scene, std::span<const glm::dmat4> clip_city,
                         std::span<const DrawRange> plain, std::span<const DrawRange> clipped) const noexcept;

    GLuint texture(std::size_t set) const noexcept { return set < m_sets.size() ? m_sets[set].texture.id() : 0; }
    int size_px() const noexcept { return m_size_px; }
    int cascades() const noexcept { return m_cascades; }

private:
    ShadowMaps() = default;

    struct Set {
        gl::Texture texture;                 ///< D32F array, a layer per cascade
        std::vector<gl::Framebuffer> layers;
    };
    int m_size_px = 0;
    int m_cascades = 0;
    std::vector<Set> m_sets;
    gl::Program m_program;      // depth only
    gl::Program m_clipProgram;  // with the landmark clip zones
};

}  // namespace cw::render::detail
