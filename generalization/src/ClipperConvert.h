#pragma once
// Between our double-precision polygons (metres) and Clipper's integer paths.
//
// Why Clipper (libpolyclipping 6.4, Angus Johnson's Clipper 1) for buffering and Boolean operations:
// it works on integer coordinates, so its results are exact and robust with no kernel to choose, and
// it is the fastest of the three candidates on our workload (a cell minus the buffered roads,
// landmarks and water around it; see tests/bench/BooleanOpsBench.cpp, which measures Clipper against
// GEOS). CGAL's General_polygon_set_2, used by the paper, spent 130 s of 405 s there.
// One unit is 1/1000 m, so coordinates up to +-9e12 m fit the 62-bit range Clipper guarantees.

#include <cw/generalization/CityModel.h>
#include <cw/generalization/polygon.h>

#include "geometry/Box2.h"

#include <vector>

#include <polyclipping/clipper.hpp>

namespace cw::generalization {

inline constexpr double kClipperUnitsPerMetre = 1000.0;

ClipperLib::IntPoint toClipper(Point2 point);
Point2 fromClipper(const ClipperLib::IntPoint& point);

ClipperLib::Path toClipperPath(const Ring& ring);
/// Outer ring and holes as paths; with even-odd or non-zero filling they describe the polygon.
ClipperLib::Paths toClipperPaths(const Polygon& polygon);
void appendClipperPaths(const Polygon& polygon, ClipperLib::Paths& paths);

/// Polygons with holes from a Clipper result tree (outer rings counter-clockwise, holes clockwise).
std::vector<Polygon> polygonsFromTree(const ClipperLib::PolyTree& tree);
/// The same from flat paths, resolved with the non-zero rule (runs a union).
std::vector<Polygon> polygonsFromPaths(const ClipperLib::Paths& paths);

/// The box of Clipper paths, in metres.
geometry::Box2 boundsOf(const ClipperLib::Paths& paths);


}  // namespace cw::generalization
