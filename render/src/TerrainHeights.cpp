#include "TerrainHeights.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/vec2.hpp>

namespace cw::render::detail {
namespace {

// Cells of about this many triangles each: a query tests a few, and the lists stay small.
constexpr double kTrianglesPerCell = 4.0;
// No finer than this (a DEM's post spacing is 1 m and more), and at most this many cells.
constexpr double kMinCell_m = 1.0;
constexpr double kMaxCells = 16.0 * 1024 * 1024;
// Points on a shared edge belong to both triangles: this slack in barycentric terms keeps a
// query on an edge from falling between them in float.
constexpr double kEdgeSlack = 1e-6;

}  // namespace

TerrainHeights TerrainHeights::build(const scene::SceneFile& scene) {
    TerrainHeights heights;
    const auto vertices = scene.vertices();
    const auto indices = scene.indices();
    glm::dvec2 lower(std::numeric_limits<double>::infinity()), upper(-std::numeric_limits<double>::infinity());
    for (const scene::SceneMesh& mesh : scene.meshes()) {
        if (mesh.kind != scene::SceneKind::Terrain) continue;
        // The file is validated: ranges and indices are in bounds.
        for (std::uint32_t i = 0; i + 2 < mesh.indexCount; i += 3) {
            Triangle triangle;
            glm::vec3* corners[3] = {&triangle.a, &triangle.b, &triangle.c};
            bool finite = true;
            for (int k = 0; k < 3; ++k) {
                const scene::SceneVertex& vertex = vertices[indices[mesh.firstIndex + i + k]];
                *corners[k] = {vertex.position_m[0], vertex.position_m[1], vertex.position_m[2]};
                finite = finite && std::isfinite(vertex.position_m[0] + vertex.position_m[1] + vertex.position_m[2]);
            }
            if (!finite) continue;
            for (const glm::vec3* corner : corners) {
                lower = glm::min(lower, glm::dvec2(corner->x, corner->y));
                upper = glm::max(upper, glm::dvec2(corner->x, corner->y));
            }
            heights.m_triangles.push_back(triangle);
        }
    }
    if (heights.m_triangles.empty()) return heights;

    const glm::dvec2 extent = glm::max(upper - lower, glm::dvec2(kMinCell_m));
    const double area = extent.x * extent.y;
    double cell = std::sqrt(area * kTrianglesPerCell / static_cast<double>(heights.m_triangles.size()));
    cell = std::max({cell, kMinCell_m, std::sqrt(area / kMaxCells)});
    heights.m_origin_m = lower;
    heights.m_cell_m = cell;
    heights.m_columns = static_cast<std::uint32_t>(std::ceil(extent.x / cell)) + 1;
    heights.m_rows = static_cast<std::uint32_t>(std::ceil(extent.y / cell)) + 1;

    // Two passes over the triangles' cell boxes: count, then fill (CSR, no per-cell vectors).
    const auto cellRange = [&](const Triangle& t, std::uint32_t& c0, std::uint32_t& c1, std::uint32_t& r0,
                               std::uint32_t& r1) {
        const auto column = [&](double x) {
            return static_cast<std::uint32_t>(std::clamp((x - lower.x) / cell, 0.0, double(heights.m_columns - 1)));
        };
        const auto row = [&](double y) {
            return static_cast<std::uint32_t>(std::clamp((y - lower.y) / cell, 0.0, double(heights.m_rows - 1)));
        };
        c0 = column(std::min({t.a.x, t.b.x, t.c.x}));
        c1 = column(std::max({t.a.x, t.b.x, t.c.x}));
        r0 = row(std::min({t.a.y, t.b.y, t.c.y}));
        r1 = row(std::max({t.a.y, t.b.y, t.c.y}));
    };
    const std::size_t cells = std::size_t{heights.m_columns} * heights.m_rows;
    heights.m_cellStart.assign(cells + 1, 0);
    for (const Triangle& t : heights.m_triangles) {
        std::uint32_t c0, c1, r0, r1;
        cellRange(t, c0, c1, r0, r1);
        for (std::uint32_t r = r0; r <= r1; ++r)
            for (std::uint32_t c = c0; c <= c1; ++c) ++heights.m_cellStart[std::size_t{r} * heights.m_columns + c + 1];
    }
    for (std::size_t i = 0; i < cells; ++i) heights.m_cellStart[i + 1] += heights.m_cellStart[i];
    heights.m_cellTriangles.resize(heights.m_cellStart.back());
    std::vector<std::uint32_t> fill(heights.m_cellStart.begin(), heights.m_cellStart.end() - 1);
    for (std::uint32_t i = 0; i < heights.m_triangles.size(); ++i) {
        std::uint32_t c0, c1, r0, r1;
        cellRange(heights.m_triangles[i], c0, c1, r0, r1);
        for (std::uint32_t r = r0; r <= r1; ++r)
            for (std::uint32_t c = c0; c <= c1; ++c) heights.m_cellTriangles[fill[std::size_t{r} * heights.m_columns + c]++] = i;
    }
    return heights;
}

double TerrainHeights::heightAt(double x_m, double y_m) const noexcept {
    if (m_triangles.empty() || !std::isfinite(x_m) || !std::isfinite(y_m)) return 0.0;
    const double u = (x_m - m_origin_m.x) / m_cell_m;
    const double v = (y_m - m_origin_m.y) / m_cell_m;
    if (u < 0.0 || v < 0.0 || u >= m_columns || v >= m_rows) return 0.0;
    const std::size_t cell = static_cast<std::size_t>(v) * m_columns + static_cast<std::size_t>(u);
    bool found = false;
    double height_m = 0.0;
    for (std::uint32_t i = m_cellStart[cell]; i < m_cellStart[cell + 1]; ++i) {
        const Triangle& t = m_triangles[m_cellTriangles[i]];
        // Barycentric coordinates in double: city coordinates reach kilometres, float would lose
        // centimetres in the differences.
        const glm::dvec2 a(t.a.x, t.a.y), b(t.b.x, t.b.y), c(t.c.x, t.c.y), p(x_m, y_m);
        const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
        if (!(std::abs(det) > 0.0)) continue;  // vertical or degenerate: no height of its own
        const double wb = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / det;
        const double wc = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / det;
        const double wa = 1.0 - wb - wc;
        if (wa < -kEdgeSlack || wb < -kEdgeSlack || wc < -kEdgeSlack) continue;
        const double z_m = wa * t.a.z + wb * t.b.z + wc * t.c.z;
        height_m = found ? std::max(height_m, z_m) : z_m;
        found = true;
    }
    return height_m;
}

}  // namespace cw::render::detail
