#pragma once
// Small polygon helpers shared by the generalization core: interior points, bounds of Clipper paths
// and orientation-normalized conversion to Clipper paths (boxes and predicates: src/geometry).

#include <cw/generalization/CityModel.h>
#include <cw/generalization/polygon.h>

#include "ClipperConvert.h"
#include "geometry/Box2.h"

#include <cstdint>
#include <optional>
#include <vector>

#include <polyclipping/clipper.hpp>

namespace cw::generalization::core {

using geometry::Box2;
using geometry::boundsOf;
using cw::generalization::boundsOf;  // of Clipper paths (ClipperConvert.h)

bool isFinite(Point2 point);
/// True when every vertex of the polygon is finite.
bool isFinite(const Polygon& polygon);

/// Strictly inside (holes excluded), boundary excluded.
bool containsStrictly(const Polygon& polygon, Point2 point);

/// A point guaranteed inside a polygon of positive area: the centroid where it is inside, else the
/// midpoint of the widest interior span of a horizontal scanline through the polygon (tried at a few
/// heights, so a scanline running along an edge cannot defeat it). nullopt for empty polygons.
std::optional<Point2> interiorPointOf(const Polygon& polygon);

/// Squared distance from a point to the polygon's rings (0 if on them).
double squaredDistanceToBoundary(const Polygon& polygon, Point2 point);

/// Clipper paths with the outer ring counter-clockwise (positive) and holes clockwise, whatever the
/// input's orientation: obstacles from different sources then union correctly under non-zero filling.
ClipperLib::Paths toOrientedClipperPaths(const Polygon& polygon);

/// Point-in-polygon over a polygon with holes as paths (outer positive, holes negative), for many
/// points against the same paths: their edges filed in horizontal bands of about kEdgesPerBand each, so a point visits the edges of its band, not every edge (a block of
/// a huge cell has thousands of vertices and thousands of buildings to place). The answer is the
/// paths' winding number at the point (non-zero: 1), -1 on an edge.
class PathsLocator {
public:
    static constexpr std::size_t kEdgesPerBand = 8;

    explicit PathsLocator(const ClipperLib::Paths& paths);
    int locate(const ClipperLib::IntPoint& point) const;

private:
    struct Edge {
        ClipperLib::IntPoint a, b;
    };
    ClipperLib::cInt m_minY = 0;
    double m_bandsPerUnit = 0.0;
    std::vector<std::uint32_t> m_start;  ///< per band, into m_edges (compressed rows)
    std::vector<Edge> m_edges;
};

/// The same rings, each up to the vertex it starts at (two arrangements may trace one face from
/// different vertices), the holes in the same order.
bool samePolygon(const Polygon& a, const Polygon& b);

/// Absolute area of Clipper paths with signed (orientation) semantics, m^2.
double pathsArea_m2(const ClipperLib::Paths& paths);

}  // namespace cw::generalization::core
