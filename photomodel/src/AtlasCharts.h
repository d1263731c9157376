#pragma once
// The atlas's layout: a chart per surface (Surfaces.h) at one texel size, shelf-packed. A chart maps
// its texels to the surface: a planar face's rectangle in the face's plane (u to the right and v up
// as seen from outside, v along the world's up where the face is not horizontal), a round side
// unrolled (u the angle about the axis, v the way up the side). Each chart has a gutter of
// kGutter_px texels around it, filled from its inside, so that bilinear sampling and mipmaps at
// a chart's edge never reach a neighbour.

#include <vector>

#include <glm/glm.hpp>

#include "Surfaces.h"

namespace cw::photomodel::detail {

constexpr int kGutter_px = 2;

struct Chart {
    int block = 0;
    int surface = -1;            ///< index into BlockSurfaces::planar; -1: the block's round side
    glm::ivec2 interior_px{0};   ///< the texels that stand for the surface (the gutter excluded)
    glm::ivec2 origin_px{0};     ///< where the chart (gutter included) starts in the atlas
    // Planar: the plane's frame and the rectangle's upper-left corner in it.
    glm::dvec3 origin_m{0.0}, axisU{1.0, 0.0, 0.0}, axisV{0.0, 0.0, 1.0};
    double uMin_m = 0.0, vMax_m = 0.0, texel_m = 0.0;
    std::vector<glm::dvec2> polygon_uv_m;  ///< the face's corners in (u, v)

    glm::ivec2 size_px() const { return interior_px + 2 * kGutter_px; }
};

struct AtlasLayout {
    std::vector<Chart> charts;
    int width_px = 0, height_px = 0;
    double texel_m = 0.0;
};

/// The layout at `texel_m`, coarsened (by 10 % a step) until neither side exceeds `maxAtlas_px`.
AtlasLayout layoutAtlas(const std::vector<BlockSurfaces>& surfaces, double texel_m, int maxAtlas_px);

/// Where texel (x, y) of `chart` (chart coordinates, the gutter included, centres at + 0.5) lies.
struct SurfacePoint {
    glm::dvec3 point_m{0.0};
    glm::dvec3 normal{0.0, 0.0, 1.0};
    bool onSurface = false;  ///< false in the gutter and outside a planar face's polygon
    bool hidden = false;     ///< on a surface no photo can see (PlanarSurface::onParent)
};
SurfacePoint surfacePoint(const Chart& chart, const BlockSurfaces& block, double x, double y);

/// The atlas coordinates (0..1, v down) of a planar chart's world point on its plane.
glm::vec2 planarUv(const Chart& chart, const AtlasLayout& atlas, const glm::dvec3& point_m);
/// The atlas coordinates of a round chart's (angle, t), angle 0 .. 2 pi, t 0 (bottom) .. 1 (top).
glm::vec2 roundUv(const Chart& chart, const AtlasLayout& atlas, double angle_rad, double t);

}  // namespace cw::photomodel::detail
