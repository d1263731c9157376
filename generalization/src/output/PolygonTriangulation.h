#pragma once
// Constrained Delaunay triangulation of a polygon with holes, shared by the flat and extruded meshes.

#include <cw/generalization/CityModel.h>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace cw::generalization {

/// The inside of a polygon as triangles over its (deduplicated) vertices.
struct Triangulation {
    std::vector<Point2> points;                                ///< vertices used by the triangles
    std::vector<std::array<std::uint32_t, 3>> triangles;       ///< counter-clockwise seen from +z
    /// Directed edges between the inside and the outside, inside on the left; filled on request.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;
};

/// Triangulates the polygon with the even-odd rule over all its rings, so holes (and ring parts
/// covered twice) are left out whatever their orientation. Duplicate, collinear and non-finite
/// points, crossing and touching rings never throw: they give fewer or no triangles.
Triangulation triangulateDomain(const Polygon& polygon, bool withBoundary);

}  // namespace cw::generalization
