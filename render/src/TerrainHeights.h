#pragma once
/// \file
/// The terrain's height under a point, on the CPU: what walk and giant mode stand on and what the
/// LOA and shadow distances measure from. Built once from a scene's scene::SceneKind::Terrain triangles
/// into a uniform grid of triangle lists, so a query tests the few triangles of one cell and gives
/// the mesh's own (barycentric) height, exactly what is drawn.
///
///     const TerrainHeights terrain = TerrainHeights::build(scene);
///     const double z_m = terrain.heightAt(x_m, y_m);   // 0 outside the terrain or without one

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cw/scene/SceneFile.h>

namespace cw::render::detail {

class TerrainHeights {
public:
    /// No terrain: heightAt() is 0 everywhere.
    TerrainHeights() = default;
    /// From every terrain mesh of `scene`. About 0.3 s per million triangles (measured, 2 shared
    /// cores); memory about 48 bytes per triangle (corners copied, each triangle in about two cells).
    static TerrainHeights build(const scene::SceneFile& scene);

    bool empty() const noexcept { return m_triangles.empty(); }
    /// The highest terrain surface at city (x, y), metres; 0 where no terrain triangle covers it.
    /// A handful of point-in-triangle tests (cells hold about four triangles): about 0.2 us.
    double heightAt(double x_m, double y_m) const noexcept;

private:
    struct Triangle {
        glm::vec3 a, b, c;
    };
    std::vector<Triangle> m_triangles;
    glm::dvec2 m_origin_m{0.0};
    double m_cell_m = 1.0;
    std::uint32_t m_columns = 0, m_rows = 0;
    std::vector<std::uint32_t> m_cellStart;  // CSR: m_columns * m_rows + 1 offsets into m_cellTriangles
    std::vector<std::uint32_t> m_cellTriangles;
};

}  // namespace cw::render::detail
