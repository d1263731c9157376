#pragma once
/// \file
/// Turning generalized 2.5D features into triangle meshes: extruded blocks and landmark prisms,
/// flat road and water areas. Plain data, no GL: app/ hands these to the scene file.

#include <cw/generalization/generalize.h>
#include <cw/generalization/roofs.h>

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace cw::generalization {

/// What a vertex of a textured building shows (facades.h); values match scene::SurfaceKind.
enum class FacadeSurface : std::uint8_t { Abstract = 0, Wall = 1, PartyWall = 2, Roof = 3 };

/// An indexed triangle list with one normal per vertex (flat shading: walls and roofs do not share vertices).
/// Textured buildings (facades.h) also carry per vertex texture coordinates (seed 001 §3: V up or
/// up-slope, U = N x V, metres), window columns and the surface; the others leave them empty.
/// CAD models (cadMeshes.h) carry texture coordinates in their materials' repeats and, per vertex,
/// the material instead (a Textured surface).
struct TriangleMesh {
    std::vector<glm::vec3> positions_m;   ///< city frame
    std::vector<glm::vec3> normals;
    std::vector<std::uint32_t> indices;   ///< counter-clockwise seen from outside
    std::vector<glm::vec2> uvs_m;         ///< empty, or one per vertex
    std::vector<float> windowU;           ///< empty, or one per vertex: window columns on walls
    std::vector<FacadeSurface> surfaces;  ///< empty, or one per vertex
    std::vector<std::uint32_t> materials; ///< empty, or one per vertex: its material (CAD models)
};

/// The bit of FeatureMesh::loaMask for LOA `level` (0: the city as it is, 1..31 the generalized LOAs).
constexpr std::uint32_t loaBit(int level) noexcept { return level >= 0 && level <= 31 ? 1u << level : 0u; }

/// The mesh of one feature, and the LOAs in which it is shown.
struct FeatureMesh {
    FeatureId id = kNoFeature;
    FeatureKind kind = FeatureKind::Block;
    std::uint32_t loaMask = 0;   ///< loaBit(level) set where shown
    bool isLandmark = false;
    bool isDynamicLandmark = false;
    std::int32_t cadModel = -1;  ///< the footprint stands for this CityModel::cadModels entry
    TriangleMesh mesh;
};

/// Triangulates a polygon with holes at height z (normal +z). Degenerate input gives an empty mesh.
TriangleMesh triangulatePolygon(const Polygon& polygon, double z_m);

/// Whether a prism gets its floor: closed meshes (volumes, simulations) need it, drawn cities do not.
enum class Floor : bool { Omit, Include };

/// A prism: roof (normal +z) and walls between baseZ and topZ, and with Floor::Include a floor
/// (normal -z) that makes it closed.
TriangleMesh extrudePolygon(const Polygon& polygon, double baseZ_m, double topZ_m, Floor floor = Floor::Include);

/// A building with a pitched roof (chooseRoofs() in roofs.h) on its rectangle: walls from baseZ up to
/// the eaves, gable walls or hipped ends, the roof faces and with Floor::Include a floor: 14 triangles
/// (16 closed) either way. Empty for a Flat or degenerate roof.
TriangleMesh roofedPrism(const Roof& roof, double baseZ_m, Floor floor = Floor::Include);

/// All meshes of a generalized city: one per block of each LOA, one per landmark building (shared by
/// the LOAs that show it), and flat road (z = 0.05 m) and water (z = 0.02 m) areas per LOA; the finest
/// LOA's road and water areas are also LOA 0's (whose buildings bakeCityAsItIs() in facades.h makes). Prisms have
/// no floor: it lies on the ground, never seen, and would be a sixth of the vertices and a quarter of
/// the triangles of a city. A block stands on the lowest base of the buildings it aggregates, so its
/// walls reach the ground on a slope (the roof keeps its height above that base).
///
/// With a terrain (city.terrain not empty) the flat road and water areas are left out: at a fixed z
/// they would float over valleys and sink into hills, and the terrain's Street and Water triangles
/// (bakeTerrain()) show the same ground on the surface.
///
/// Landmark buildings get the roofs of chooseRoofs(city, roofs) (roofs.h); blocks stay flat prisms.
std::vector<FeatureMesh> bakeMeshes(const CityModel& city, const GeneralizedCity& generalized,
                                    const RoofRules& roofs = {});

/// Terrain tiles are squares of this size in the city frame: small enough that culling drops most
/// of the terrain of a street-level view, large enough to be few (a 10 km city: 2500 tiles per class).
inline constexpr double kTerrainTile_m = 200.0;

/// One ground class of one terrain tile: the triangles whose centroid lies in the tile, with
/// smooth vertex normals (area-weighted over the whole terrain, so tiles and classes meet without a
/// seam in the shading).
struct TerrainTileMesh {
    GroundClass groundClass = GroundClass::Open;
    std::int32_t tileX = 0, tileY = 0;  ///< floor(centroid / tileSize_m)
    TriangleMesh mesh;
};

/// The terrain split into tiles of tileSize_m (> 0) and ground classes, in (tileY, tileX, class)
/// order; triangles with an index out of range or without a class are dropped. Empty without terrain.
std::vector<TerrainTileMesh> bakeTerrain(const TerrainMesh& terrain, double tileSize_m = kTerrainTile_m);

}  // namespace cw::generalization
