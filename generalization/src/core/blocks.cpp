#include "core/blocks.h"

#include "ClipperConvert.h"
#include "core/Stopwatch.h"
#include "geometry/UniformGrid.h"
#include "geometry/convexHull.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/ring.hpp>

namespace cw::generalization::core {

namespace {

ClipperLib::Path linePath(const std::vector<Point2>& line, std::size_t first, std::size_t last) {
    ClipperLib::Path path;
    for (std::size_t i = first; i <= last; ++i) {
        const ClipperLib::IntPoint point = toClipper(line[i]);
        if (path.empty() || path.back() != point) path.push_back(point);
    }
    return path;
}

// Clipper's offset with our arc tolerance and miter limit 2: round joins and ends buffer a road
// line, mitred joins of closed paths erode and dilate blocks keeping right-angled corners square.
ClipperLib::Paths offset(const ClipperLib::Paths& paths, ClipperLib::JoinType join, ClipperLib::EndType end, double delta_m) {
    ClipperLib::ClipperOffset clipperOffset(2.0, kArcTolerance_m * kClipperUnitsPerMetre);
    clipperOffset.AddPaths(paths, join, end);
    ClipperLib::Paths result;
    clipperOffset.Execute(result, delta_m * kClipperUnitsPerMetre);
    return result;
}

ClipperLib::Paths offsetClosed(const ClipperLib::Paths& paths, double delta_m) {
    return offset(paths, ClipperLib::jtMiter, ClipperLib::etClosedPolygon, delta_m);
}

}  // namespace

ClipperLib::Paths simplifyOutline(const ClipperLib::Paths& paths, double tolerance_m) {
    // Boost.Geometry's simplify keeps a ring's shape within the tolerance and knows rings (it does
    // not pin the arbitrary first vertex); Clipper then repairs what the independent rings cross.
    using Point = boost::geometry::model::d2::point_xy<double>;
    using Ring = boost::geometry::model::ring<Point, false, false>;  // counter-clockwise, open
    // Simplifying the outline eroded by half the tolerance, to half the tolerance, keeps the result
    // inside the input: a block never grows into the road or the landmark beside it.
    const double halfTolerance_m = 0.5 * tolerance_m;
    const ClipperLib::Paths eroded = offsetClosed(paths, -halfTolerance_m);
    ClipperLib::Paths simplified;
    simplified.reserve(eroded.size());
    Ring ring;
    Ring out;
    for (const ClipperLib::Path& path : eroded) {
        ring.clear();
        out.clear();
        for (const ClipperLib::IntPoint& point : path) ring.emplace_back(double(point.X), double(point.Y));
        boost::geometry::simplify(ring, out, halfTolerance_m * kClipperUnitsPerMetre);
        if (out.size() < 3) continue;
        ClipperLib::Path& kept = simplified.emplace_back();
        kept.reserve(out.size());
        for (const Point& point : out)
            kept.push_back({static_cast<ClipperLib::cInt>(std::llround(point.x())), static_cast<ClipperLib::cInt>(std::llround(point.y()))});
    }
    ClipperLib::SimplifyPolygons(simplified, ClipperLib::pftNonZero);
    return simplified;
}

namespace {

ClipperLib::Paths boolean(ClipperLib::ClipType type, const ClipperLib::Paths& subject, const ClipperLib::Paths& clip) {
    ClipperLib::Clipper clipper;
    clipper.AddPaths(subject, ClipperLib::ptSubject, true);
    clipper.AddPaths(clip, ClipperLib::ptClip, true);
    ClipperLib::Paths result;
    clipper.Execute(type, result, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    return result;
}

// Footprints per tile above which the closing runs tile by tile (see builtUpArea()).
constexpr std::size_t kBuildingsPerClosingTile = 300;

// The convex hull of a footprint's outer rings, counter-clockwise.
ClipperLib::Path convexHull(const ClipperLib::Paths& footprint) {
    ClipperLib::Path points;
    for (const ClipperLib::Path& ring : footprint)
        if (ClipperLib::Orientation(ring)) points.insert(points.end(), ring.begin(), ring.end());
    const auto less = [](const ClipperLib::IntPoint& a, const ClipperLib::IntPoint& b) {
        return a.X < b.X || (a.X == b.X && a.Y < b.Y);
    };
    // Differences of Clipper's integers are exact; their products in doubles are what
    // geometry::orientation() computes for points in metres.
    const auto orientation = [](const ClipperLib::IntPoint& o, const ClipperLib::IntPoint& a, const ClipperLib::IntPoint& b) {
        return static_cast<double>(a.X - o.X) * static_cast<double>(b.Y - o.Y) -
               static_cast<double>(a.Y - o.Y) * static_cast<double>(b.X - o.X);
    };
    return geometry::convexHull(std::move(points), less, orientation);
}

}  // namespace

ClipperLib::Paths builtUpArea(const std::vector<CellBuilding>& buildings, double radius_m) {
    auto close = [&](const std::vector<const ClipperLib::Paths*>& footprints) {
        // The built-up ground is coarse by design (a 30 m closing): each footprint's convex hull
        // gives the same area with a fraction of the edges, and Clipper's union of the grown shapes,
        // which dominates the run, scales with the edges that cross. The offset's union resolves
        // overlapping hulls (all counter-clockwise) itself.
        ClipperLib::Paths hulls;
        hulls.reserve(footprints.size());
        for (const ClipperLib::Paths* footprint : footprints) hulls.push_back(convexHull(*footprint));
        return offsetClosed(offsetClosed(hulls, radius_m), -0.5 * radius_m);
    };
    ClipperLib::Paths all;
    Box2 extent;
    std::vector<Box2> boxes;
    boxes.reserve(buildings.size());
    for (const CellBuilding& building : buildings) {
        boxes.push_back(building.footprint ? boundsOf(*building.footprint) : Box2{});
        extent.add(boxes.back());
    }
    if (buildings.size() <= kBuildingsPerClosingTile) {
        std::vector<const ClipperLib::Paths*> footprints;
        for (const CellBuilding& building : buildings)
            if (building.footprint) footprints.push_back(building.footprint);
        return close(footprints);
    }
    // One union of thousands of grown footprints is quadratic in Clipper's sweep (every scanbeam
    // crosses many of them). The closing is local, so tiles give the same result: a point's
    // membership depends only on footprints within 3 radii (growth by R, mitred corners reaching up
    // to 2R at the miter limit of 2, then the shrink by R/2 with corners up to R). Each tile closes
    // the footprints within that margin and keeps its own square; the squares abut exactly on the
    // integer grid, so the pieces together are the closing (callers use them under non-zero filling).
    extent = extent.expanded(2.0 * radius_m);  // the closing reaches this far beyond the footprints
    const double area_m2 = (extent.max.x - extent.min.x) * (extent.max.y - extent.min.y);
    const double tile_m = std::max(8.0 * radius_m,
                                   std::sqrt(area_m2 * kBuildingsPerClosingTile / static_cast<double>(buildings.size())));
    const double margin_m = 3.0 * radius_m;
    const geometry::UniformGrid grid(geometry::GridCells::covering(extent, tile_m), boxes);
    std::vector<std::uint32_t> near;
    const int columns = std::max(1, static_cast<int>(std::ceil((extent.max.x - extent.min.x) / tile_m)));
    const int rows = std::max(1, static_cast<int>(std::ceil((extent.max.y - extent.min.y) / tile_m)));
    for (int row = 0; row < rows; ++row)
        for (int column = 0; column < columns; ++column) {
            // Corners from the tile indices, so neighbouring tiles share their edges exactly.
            auto corner = [&](int i, int j) { return extent.min + Point2{i * tile_m, j * tile_m}; };
            const Point2 low = corner(column, row);
            const Point2 high = corner(column + 1, row + 1);
            const Box2 tile{low, high};
            grid.query(tile.expanded(margin_m), near);
            std::vector<const ClipperLib::Paths*> footprints;
            bool touchesTile = false;
            for (std::uint32_t i : near) {
                if (!buildings[i].footprint || !boxes[i].overlaps(tile.expanded(margin_m))) continue;
                touchesTile = touchesTile || boxes[i].overlaps(tile.expanded(2.0 * radius_m));
                footprints.push_back(buildings[i].footprint);
            }
            if (!touchesTile) continue;  // nothing grows into this tile
            const ClipperLib::IntPoint a = toClipper(low), c = toClipper(high);
            const ClipperLib::Paths square{{a, {c.X, a.Y}, c, {a.X, c.Y}}};
            const ClipperLib::Paths piece = boolean(ClipperLib::ctIntersection, close(footprints), square);
            all.insert(all.end(), piece.begin(), piece.end());
        }
    return all;
}

RoadBuffer bufferRoad(const std::vector<Point2>& line, double halfWidth_m) {
    RoadBuffer buffer;
    const ClipperLib::Path whole = linePath(line, 0, line.empty() ? 0 : line.size() - 1);
    if (line.empty() || whole.size() < 2 || !(halfWidth_m > 0.0)) return buffer;
    // The drawn area is the union of the very chunks that blocks subtract: buffering the whole line
    // separately approximates the round joins with other vertices, and blocks would overlap the drawn
    // road by up to the arc tolerance.
    ClipperLib::Paths all;
    for (std::size_t first = 0; first + 1 < whole.size(); first += kSegmentsPerChunk) {
        const std::size_t last = std::min(first + kSegmentsPerChunk, whole.size() - 1);
        ClipperLib::Path chunk(whole.begin() + static_cast<std::ptrdiff_t>(first),
                               whole.begin() + static_cast<std::ptrdiff_t>(last) + 1);
        buffer.chunks.push_back(offset({chunk}, ClipperLib::jtRound, ClipperLib::etOpenRound, halfWidth_m));
        all.insert(all.end(), buffer.chunks.back().begin(), buffer.chunks.back().end());
    }
    std::vector<Polygon> pieces = polygonsFromPaths(all);
    if (!pieces.empty()) {
        auto largest = std::max_element(pieces.begin(), pieces.end(),
                                        [](const Polygon& a, const Polygon& b) { return area_m2(a) < area_m2(b); });
        buffer.area = std::move(*largest);
    }
    return buffer;
}

namespace {

// Boolean operations: the cell minus its obstacles (one difference against their non-zero union).
ClipperLib::Paths subtractObstacles(const ClipperLib::Paths& cell, const std::vector<const ClipperLib::Paths*>& obstacles,
                                    CellBlocks& result) {
    const Clock::time_point start = Clock::now();
    ClipperLib::Paths clip;
    for (const ClipperLib::Paths* obstacle : obstacles) clip.insert(clip.end(), obstacle->begin(), obstacle->end());
    ClipperLib::Paths block = clip.empty() ? cell : boolean(ClipperLib::ctDifference, cell, clip);
    result.booleanOps_s += secondsSince(start);
    return block;
}

// Sparse cells (§6.2): where the footprints cover less than minCoverage of the block, the block
// becomes its built-up area.
void shrinkSparseCell(ClipperLib::Paths& block, double blockArea_m2, double footprintArea_m2,
                      const std::vector<CellBuilding>& buildings, const BlockParameters& parameters, CellBlocks& result) {
    if (!(footprintArea_m2 / blockArea_m2 < parameters.minCoverage && parameters.builtUpRadius_m > 0.0)) return;
    Clock::time_point start = Clock::now();
    const ClipperLib::Paths builtUp = builtUpArea(buildings, parameters.builtUpRadius_m);
    result.buffering_s += secondsSince(start);
    start = Clock::now();
    block = boolean(ClipperLib::ctIntersection, block, builtUp);
    result.booleanOps_s += secondsSince(start);
    result.shrunk = true;
}

// Slivers (§6.2): an opening removes what is thinner than sliverWidth_m; the removed parts of a
// sliver's area or more are counted. Returns the opened block.
ClipperLib::Paths removeSlivers(const ClipperLib::Paths& block, const BlockParameters& parameters, CellBlocks& result) {
    ClipperLib::Paths opened = block;
    const double sliverArea_m2 = parameters.sliverWidth_m * parameters.sliverWidth_m;
    if (!(parameters.sliverWidth_m > 0.0)) return opened;
    Clock::time_point start = Clock::now();
    opened = offsetClosed(offsetClosed(block, -0.5 * parameters.sliverWidth_m), 0.5 * parameters.sliverWidth_m);
    result.buffering_s += secondsSince(start);
    // Mitred growth keeps square corners square, but where the shrink split a neck it grows new
    // corners that can poke out of the block, into the road beside it: clip them back. A block the
    // opening left as it was (the same area to a square millimetre) has nothing to clip.
    if (std::abs(pathsArea_m2(opened) - pathsArea_m2(block)) > 1e-6) {
        start = Clock::now();
        opened = boolean(ClipperLib::ctIntersection, opened, block);
        result.booleanOps_s += secondsSince(start);
    }
    // The opening also trims acute corners a little; only a loss of a sliver's area or more can
    // contain a sliver, so the difference is computed only then.
    if (pathsArea_m2(block) - pathsArea_m2(opened) >= sliverArea_m2) {
        start = Clock::now();
        const ClipperLib::Paths removed = boolean(ClipperLib::ctDifference, block, opened);
        for (const Polygon& part : polygonsFromPaths(removed))
            if (area_m2(part) >= sliverArea_m2) ++result.slivers;
        result.booleanOps_s += secondsSince(start);
    }
    return opened;
}

// The pieces of the (simplified) block of at least minBlockArea_m2; smaller ones count as slivers.
void cutIntoPieces(ClipperLib::Paths opened, const BlockParameters& parameters, CellBlocks& result) {
    const Clock::time_point start = Clock::now();
    if (parameters.simplifyTolerance_m > 0.0) opened = simplifyOutline(opened, parameters.simplifyTolerance_m);
    for (Polygon& polygon : polygonsFromPaths(opened)) {
        const double area = area_m2(polygon);
        if (area < parameters.minBlockArea_m2) {
            if (area > 0.0) ++result.slivers;
            continue;
        }
        BlockPiece piece;
        piece.paths = toOrientedClipperPaths(polygon);
        piece.polygon = std::move(polygon);
        piece.area_m2 = area;
        result.pieces.push_back(std::move(piece));
    }
    result.booleanOps_s += secondsSince(start);
}

// Point-in-polygon: each building goes to the piece holding its point, else to the nearest piece;
// a piece's height is the mean of its buildings' (the cell's mean for a piece with none).
void assignBuildings(const std::vector<CellBuilding>& buildings, double cellMeanHeight_m, CellBlocks& result) {
    const Clock::time_point start = Clock::now();
    std::vector<double> heightSums(result.pieces.size(), 0.0);
    std::vector<Box2> pieceBoxes;
    Box2 extent;
    for (const BlockPiece& piece : result.pieces) {
        pieceBoxes.push_back(boundsOf(piece.polygon.outer));
        extent.add(pieceBoxes.back());
    }
    // A cell of thousands of buildings has thousands of pieces: a grid of about one piece per
    // cell makes each building test the few pieces whose boxes are near it, not all of them.
    const double cellSize_m = std::sqrt(std::max(extent.size().x * extent.size().y, 1.0) / static_cast<double>(result.pieces.size()));
    const geometry::UniformGrid grid(geometry::GridCells::covering(extent, cellSize_m), pieceBoxes);
    std::vector<std::optional<PathsLocator>> locators(result.pieces.size());  // built for the pieces asked about
    for (std::size_t b = 0; b < buildings.size(); ++b) {
        const Point2 where = buildings[b].point;
        const ClipperLib::IntPoint point = toClipper(where);
        int found = -1;
        for (const std::uint32_t p : grid.itemsAt(where)) {  // ascending: the first piece holding it wins
            if (pieceBoxes[p].squaredDistanceTo(where) != 0.0) continue;
            if (!locators[p]) locators[p].emplace(result.pieces[p].paths);
            if (locators[p]->locate(point) != 0) {
                found = static_cast<int>(p);
                break;
            }
        }
        if (found < 0) {
            // Outside every piece (its ground was cut away): the nearest piece aggregates it.
            double best = std::numeric_limits<double>::infinity();
            for (std::size_t p = 0; p < result.pieces.size(); ++p) {
                if (pieceBoxes[p].squaredDistanceTo(where) >= best) continue;  // cannot be nearer
                const double distance2 = squaredDistanceToBoundary(result.pieces[p].polygon, where);
                if (distance2 < best) {
                    best = distance2;
                    found = static_cast<int>(p);
                }
            }
        }
        result.pieceOfBuilding[b] = found;
        BlockPiece& piece = result.pieces[static_cast<std::size_t>(found)];
        ++piece.buildingCount;
        piece.footprintArea_m2 += buildings[b].area_m2;
        heightSums[static_cast<std::size_t>(found)] += buildings[b].height_m;
    }
    for (std::size_t p = 0; p < result.pieces.size(); ++p) {
        BlockPiece& piece = result.pieces[p];
        // A piece no representative point fell into still stands for buildings of this cell (split off
        // by the opening, or holding parts of footprints): it gets the cell's mean height.
        piece.height_m = piece.buildingCount > 0 ? heightSums[p] / piece.buildingCount : cellMeanHeight_m;
    }
    result.pointInPolygon_s += secondsSince(start);
}

}  // namespace

CellBlocks buildCellBlocks(const ClipperLib::Paths& cell, const std::vector<const ClipperLib::Paths*>& obstacles,
                           const std::vector<CellBuilding>& buildings, const BlockParameters& parameters) {
    CellBlocks result;
    result.pieceOfBuilding.assign(buildings.size(), -1);
    if (buildings.empty() || cell.empty()) return result;

    ClipperLib::Paths block = subtractObstacles(cell, obstacles, result);
    double footprintArea_m2 = 0.0;
    double heightSum_m = 0.0;
    for (const CellBuilding& building : buildings) {
        footprintArea_m2 += building.area_m2;
        heightSum_m += building.height_m;
    }
    const double cellMeanHeight_m = heightSum_m / static_cast<double>(buildings.size());
    const double blockArea_m2 = pathsArea_m2(block);
    if (!(blockArea_m2 > 0.0)) return result;

    shrinkSparseCell(block, blockArea_m2, footprintArea_m2, buildings, parameters, result);
    cutIntoPieces(removeSlivers(block, parameters, result), parameters, result);
    if (result.pieces.empty()) return result;
    assignBuildings(buildings, cellMeanHeight_m, result);
    return result;
}

}  // namespace cw::generalization::core
