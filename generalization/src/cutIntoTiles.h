#pragma once
// Cutting large areas along a square grid, so that a stage that meets an area per place (a cell
// subtracting water, a point-in-polygon index) handles a tile near it rather than the whole area.

#include "ClipperConvert.h"

#include <vector>

namespace cw::generalization {

/// The pieces of `paths` (non-zero filled; Clipper units, see ClipperConvert.h) in each square tile
/// of edge `tile_m` of the grid through `gridOrigin` (metres): one Paths per non-empty tile, rows
/// from the bottom up, tiles from left to right, so the result is deterministic.
std::vector<ClipperLib::Paths> cutIntoTiles(const ClipperLib::Paths& paths, Point2 gridOrigin, double tile_m);

}  // namespace cw::generalization
