#pragma once
// The inputs of generalize() made ready for the pipeline (seed §4.1): buildings with an interior
// point, a centroid and oriented Clipper paths; roads as finite lines without repeated points; water
// as oriented paths; the frame around all of it. What cannot take part is left out with a warning.

#include <cw/generalization/generalize.h>

#include "core/blocks.h"
#include "core/geometry.h"

#include <cstdint>
#include <vector>

#include <polyclipping/clipper.hpp>

namespace cw::generalization::core {

/// Margin of the bounding frame around the data: every building lies in a bounded cell.
inline constexpr double kFrameMargin_m = 50.0;
/// Bucket size of the obstacle grids and tile size of large water: about a street block, so a cell
/// queries a handful of buckets.
inline constexpr double kGridCell_m = 200.0;

/// A building as the pipeline sees it; invalid ones (valid false) take part nowhere.
struct PreparedBuilding {
    bool valid = false;
    Point2 point{0.0};   // representative point, inside the footprint
    Point2 centre{0.0};  // footprint centroid (the hierarchy's vertex, the dynamic landmark's centre)
    double area_m2 = 0.0;
    ClipperLib::Paths paths;
    Box2 box;
};

/// A road with a usable line; its buffer is filled in by the buffering phase.
struct PreparedRoad {
    std::uint32_t road = 0;  // index into CityModel::roads
    int weight = 0;
    std::vector<Point2> line;  // finite, no repeated points
    RoadBuffer buffer;
};

/// A water area with an interior.
struct PreparedWater {
    std::uint32_t water = 0;  // index into CityModel::water
    ClipperLib::Paths paths;
};

/// Everything the phases read about the input.
struct PreparedInputs {
    std::vector<PreparedBuilding> buildings;  ///< one per CityModel building, valid or not
    std::vector<PreparedRoad> roads;          ///< the usable roads only
    std::vector<PreparedWater> water;         ///< the usable water areas only
    Box2 frame;                               ///< the data's box grown by kFrameMargin_m
};

/// Prepares buildings (in parallel), roads and water, and the frame; warnings name what was left
/// out and why, in input order (buildings, then roads, then water).
PreparedInputs prepareInputs(const CityModel& city, unsigned threads, std::vector<Warning>& warnings);

/// The buffer half width of a road of `weight` (the last entry for heavier roads; 0 for none).
double halfWidthFor(const GeneralizationOptions& options, int weight);

/// Appends the pieces of a water area to `tiles`: as it is when it fits a grid cell, else cut along
/// the kGridCell_m grid from the frame's corner, so that a cell subtracts only the water near it.
void tileWater(const PreparedWater& water, const Box2& frame, std::vector<ClipperLib::Paths>& tiles);

}  // namespace cw::generalization::core
