#pragma once
// Blocks (seed §4.2 and the fixes of §6.2): a cell minus the buffered roads, water and landmark
// footprints around it, shrunk to its built-up part where it is sparse, with thin slivers removed.
//
//     RoadBuffer road = bufferRoad(line, 4.0);
//     CellBlocks blocks = buildCellBlocks(cellPaths, obstacles, buildings, BlockParameters{});

#include <cw/generalization/CityModel.h>

#include "core/geometry.h"

#include <cstdint>
#include <vector>

#include <polyclipping/clipper.hpp>

namespace cw::generalization::core {

/// Arc tolerance of round joins and ends: 0.4 m keeps a 5 m road end at about 8 vertices. Finer arcs
/// multiply the vertices of every block they cut (the synthetic Berlin's scene grew fourfold at 0.1 m)
/// with no visible gain at the scales where blocks are shown.
inline constexpr double kArcTolerance_m = 0.4;
/// Long roads are cut into pieces of this many segments for clipping, so a cell only subtracts the
/// parts of a long road that are near it, not the road's whole outline.
inline constexpr std::size_t kSegmentsPerChunk = 4;

/// A road centre line buffered to a width: whole (for drawing) and in chunks (for clipping).
struct RoadBuffer {
    Polygon area;                          ///< the buffered road, the largest piece (a line's buffer is connected)
    std::vector<ClipperLib::Paths> chunks; ///< buffers of consecutive runs of kSegmentsPerChunk segments
};

/// Buffers a polyline by halfWidth_m with round joins and round ends. The chunks' union equals the
/// area (round ends at the cuts reproduce the round join there). Empty for fewer than two distinct points.
RoadBuffer bufferRoad(const std::vector<Point2>& line, double halfWidth_m);

struct BlockParameters {
    double minCoverage = 0.3;
    double builtUpRadius_m = 40.0;  // see GeneralizationOptions
    double sliverWidth_m = 2.0;
    double minBlockArea_m2 = 30.0;
    double simplifyTolerance_m = 0.0;  // see GeneralizationOptions; 0 here keeps the tests' areas exact
};

/// The outline eroded by tolerance_m / 2 (mitred), every ring simplified by Douglas-Peucker to
/// tolerance_m / 2 (Boost.Geometry) and the self-intersections that may make resolved (Clipper,
/// non-zero): within tolerance_m of the input and inside it. Rings that collapse are dropped.
ClipperLib::Paths simplifyOutline(const ClipperLib::Paths& paths, double tolerance_m);

/// A non-landmark building of the cell as the block builder sees it.
struct CellBuilding {
    const ClipperLib::Paths* footprint = nullptr;  ///< oriented (outer positive), Clipper units
    Point2 point{0.0};                             ///< representative point, inside the footprint
    double area_m2 = 0.0;
    double height_m = 0.0;
};

struct BlockPiece {
    Polygon polygon;
    ClipperLib::Paths paths;       ///< the same, oriented, Clipper units
    double area_m2 = 0.0;
    std::uint32_t buildingCount = 0;
    double footprintArea_m2 = 0.0; ///< of the buildings assigned to it
    double height_m = 0.0;         ///< their mean height; the cell's mean for a piece with none
};

struct CellBlocks {
    std::vector<BlockPiece> pieces;
    std::vector<int> pieceOfBuilding;  ///< per input building: index into pieces, or -1 (no piece)
    bool shrunk = false;               ///< coverage was under minCoverage: cut to the built-up area
    std::size_t slivers = 0;           ///< thin parts the opening removed + fragments under minBlockArea_m2
    bool reused = false;               ///< copied from the same cell of the finer LOA (generalize())
    double buffering_s = 0.0;          ///< Clipper offsets (closing, opening)
    double booleanOps_s = 0.0;         ///< Clipper Boolean operations
    double pointInPolygon_s = 0.0;     ///< assigning buildings to pieces
};

/// The built-up area of footprints: grown by radius_m and shrunk back by radius_m / 2 (see
/// buildCellBlocks()). Large sets are closed tile by tile (same result, pieces abutting on tile
/// edges): read the paths under non-zero filling.
ClipperLib::Paths builtUpArea(const std::vector<CellBuilding>& buildings, double radius_m);

/// The blocks of one cell. `cell` is the cell polygon, `obstacles` the oriented buffered roads,
/// water and landmark footprints that may overlap it (non-zero union), `buildings` the cell's
/// non-landmark buildings. No buildings: no blocks.
///
/// Coverage: if the buildings' footprint area / the remaining area < minCoverage, the block is cut to
/// the built-up area, the union of the footprints grown by builtUpRadius_m and shrunk back by half
/// that: the growth joins footprints closer than 2 radii into one area (a closing), the partial shrink
/// leaves a margin of radius/2 around the buildings so the block reads as the built-up ground, not as
/// a footprint outline. Slivers: a morphological opening with mitred joins (square corners stay square)
/// of width sliverWidth_m removes thinner parts; each removed part of at least sliverWidth_m^2 counts.
CellBlocks buildCellBlocks(const ClipperLib::Paths& cell, const std::vector<const ClipperLib::Paths*>& obstacles,
                           const std::vector<CellBuilding>& buildings, const BlockParameters& parameters);

}  // namespace cw::generalization::core
