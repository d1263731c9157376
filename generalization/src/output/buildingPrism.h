#pragma once
// A building drawn as a prism: shared by the landmark meshes of bakeMeshes() (bake.cpp) and LOA 0's
// buildings without their own surfaces (facades.cpp), so both draw a building alike.

#include <cw/generalization/bake.h>
#include <cw/generalization/roofs.h>

#include <algorithm>

namespace cw::generalization {

// A block or building without a usable height still stands for built-up area; a low prism keeps it
// visible and closed instead of dropping it.
inline constexpr double kMinimumPrismHeight_m = 0.5;

/// The roofed prism where `roof` is pitched, else the footprint extruded to its height (at least
/// kMinimumPrismHeight_m); without a floor. wallTop_m: the walls' height above the base (the eaves).
inline TriangleMesh buildingPrism(const Building& building, const Roof& roof, double& wallTop_m) {
    if (roof.kind != RoofKind::Flat) {
        TriangleMesh roofed = roofedPrism(roof, building.baseZ_m, Floor::Omit);
        if (!roofed.indices.empty()) {
            wallTop_m = roof.eavesZ_m - building.baseZ_m;
            return roofed;
        }
    }
    wallTop_m = std::max(building.height_m, kMinimumPrismHeight_m);
    return extrudePolygon(building.footprint, building.baseZ_m, building.baseZ_m + wallTop_m, Floor::Omit);
}

}  // namespace cw::generalization
