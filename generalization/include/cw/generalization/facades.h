#pragma once
/// \file
/// LOA 0, the city as it is (seed 001 §2-§3): every source building extruded to its height with the
/// roof the rules give it, its walls split into a ground floor (a door on the wall that faces the
/// nearest street, ground windows) and upper floors of windows, without splitting geometry. The
/// split is in the texture coordinates each vertex carries (TriangleMesh::uvs_m, windowU,
/// surfaces); the renderer composes the wall and window materials per pixel from them.
///
/// Texture coordinates: V along the direction of greatest ascent (metres above the base on walls, up
/// the slope on roofs, north on flat roofs), U = V x N, both in metres. Seed 001 writes N x V; in the
/// right-handed city frame (x east, y north, z up) that would run U to the left of a viewer facing
/// the wall and mirror every texture, so U runs to the right. On walls U runs on around the building
/// (counter-clockwise seen from above), and windowU counts window columns: per wall a whole number of
/// window tiles, so that windows fit the wall exactly and a door column is one column of one wall.
///
///     const std::vector<double> windowWidths(city.buildings.size(), 2.5);
///     const CityAsItIs loa0 = bakeCityAsItIs(city, RoofRules{}, windowWidths);

#include <cw/generalization/bake.h>
#include <cw/generalization/roofs.h>

#include <cstdint>
#include <span>
#include <vector>

namespace cw::generalization {

inline constexpr std::uint32_t kNoDoor = 0xffffffffu;

/// Every parameter of the facade split; the defaults are what `preprocess` uses.
struct FacadeRules {
    double groundFloor_m = 4.0;      ///< ground floors are higher than the floors above (shops, entrances)
    double floorHeight_m = 3.0;      ///< each upper floor
    double minDoorHeight_m = 2.2;    ///< a lower ground floor gets no door
    /// A wall is a party wall (no windows, no door: row houses) where another building's footprint
    /// edge runs within partyWallDistance_m of it, within partyWallAngle_deg of its direction, along
    /// at least partyWallOverlap of its width.
    double partyWallDistance_m = 0.5;
    double partyWallAngle_deg = 10.0;
    double partyWallOverlap = 0.5;
    /// The door goes on the wall facing the nearest street segment within streetDistance_m of the
    /// building's centre (without one: the widest wall).
    double streetDistance_m = 80.0;
};

/// One building's floor layout, as its mesh's texture coordinates use it.
struct FacadeLayout {
    float groundFloor_m = 0.0f;
    float floorHeight_m = 0.0f;
    float wallTop_m = 0.0f;               ///< eaves above the base: no window above
    std::uint32_t doorColumn = kNoDoor;   ///< the window column of the door
    std::uint32_t windowColumns = 0;      ///< over all walls
    std::uint32_t walls = 0;
    std::uint32_t partyWalls = 0;
    std::int32_t mesh = -1;               ///< index into CityAsItIs::meshes, or -1 (no drawable footprint)
};

/// LOA 0: the meshes (kind Building, id = building index, loaMask loaBit(0), texture coordinates
/// set) and, per building of city.buildings, its layout.
struct CityAsItIs {
    std::vector<FeatureMesh> meshes;
    std::vector<FacadeLayout> facades;
};

/// Every building of `city` as it is: its own walls and roofs where it has them (CityGML LoD2,
/// Building::surfaces), else roofed by chooseRoofs(city, roofRules); with windows
/// windowWidth_m[i] wide (> 0; the upper window material's real width; missing or not positive:
/// 2.5 m) on building i. Deterministic, whatever the thread count.
CityAsItIs bakeCityAsItIs(const CityModel& city, const RoofRules& roofRules, std::span<const double> windowWidth_m,
                          const FacadeRules& rules = {});

/// Gives the landmark meshes of bakeMeshes() (kind Landmark, id = building index) the textured
/// geometry of their LOA 0 building, so a landmark looks as it is in every LOA.
void dressLandmarks(std::vector<FeatureMesh>& meshes, const CityAsItIs& cityAsItIs);

}  // namespace cw::generalization
