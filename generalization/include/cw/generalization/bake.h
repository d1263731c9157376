#pragma once
/// \file
/// Turning generalized 2.5D features into triangle meshes: extruded blocks and landmark prisms,
/// flat road and water areas. Plain data, no GL: app/ hands these to the scene file.

#include <cw/generalization/generalize.h>

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace cw::generalization {

/// An indexed triangle list with one normal per vertex (flat shading: walls and roofs do not share vertices).
struct TriangleMesh {
    std::vector<glm::vec3> positions_m;   ///< city frame
    std::vector<glm::vec3> normals;
    std::vector<std::uint32_t> indices;   ///< counter-clockwise seen from outside
};

/// The mesh of one feature, and the LOAs in which it is shown.
struct FeatureMesh {
    FeatureId id = kNoFeature;
    FeatureKind kind = FeatureKind::Block;
    std::uint32_t loaMask = 0;   ///< bit (level - 1) set where shown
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

/// All meshes of a generalized city: one per block of each LOA, one per landmark building (shared by
/// the LOAs that show it), and flat road (z = 0.05 m) and water (z = 0.02 m) areas per LOA. Prisms have
/// no floor: it lies on the ground, never seen, and would be a sixth of the vertices and a quarter of
/// the triangles of a city.
std::vector<FeatureMesh> bakeMeshes(const CityModel& city, const GeneralizedCity& generalized);

}  // namespace cw::generalization
