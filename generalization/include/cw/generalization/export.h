#pragma once
/// \file
/// Exports of a generalized city for GIS and DCC tools. Every file is written atomically.

#include <cw/generalization/bake.h>
#include <cw/generalization/facades.h>
#include <cw/generalization/salience.h>
#include <cw/materials/Image.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

// The look of the buildings comes from cw::materials, which generalization links privately: its
// exports load and compose the maps, but no public header of ours needs more than these names.
namespace cw::materials {
struct MaterialLibrary;
struct BuildingMaterials;
}  // namespace cw::materials

namespace cw::generalization {

/// What every source building looks like: the library and, per building of CityModel::buildings, its
/// drawn (or overridden) materials. Pointers to the caller's data for the length of the call; both
/// null: no look.
struct BuildingLooks {
    const materials::MaterialLibrary* library = nullptr;
    const std::vector<materials::BuildingMaterials>* perBuilding = nullptr;
};

/// Why buildings are landmarks, for the GeoJSON: their salience and the weights that explain it.
struct SalienceNotes {
    const std::vector<BuildingSalience>* perBuilding = nullptr;  ///< per building (computeSalience())
    const SalienceWeights* weights = nullptr;
};

/// LOA 0 for writeGlb: the city as it is and its look, maps scaled to textureSize_px (a power of two
/// in 16..2048) before they are embedded.
struct TexturedLoa0 {
    const CityAsItIs* cityAsItIs = nullptr;
    BuildingLooks looks;
    std::uint32_t textureSize_px = 256;
};

/// Writes DIR/loa1.geojson, loa2.geojson, ... (RFC 7946: WGS84 longitude/latitude, counter-clockwise
/// outer rings). Each feature has properties kind (cell, block, landmark, road, water), id,
/// generalizes_to, height and, for cells, building_count, footprint_area_m2, mean_height_m,
/// height_variance_m2. With `looks`, landmarks also carry style (its name) and materials (an object
/// category name -> material name), and DIR/loa0.geojson holds every source building (kind
/// "building", id = building index, height, name, source_id, style, materials). With `salience`,
/// landmarks also carry salience (the score) and reasons (the leading ones, largest first).
/// \throws std::runtime_error naming the file on failure.
void writeGeoJson(const std::filesystem::path& directory, const CityModel& city,
                  const GeneralizedCity& generalized, const BuildingLooks& looks = {},
                  const SalienceNotes& salience = {});

/// Writes one glTF 2.0 binary with a node per LOA ("LOA1", ...) holding its meshes (a landmark
/// shown in several LOAs is one mesh instanced by several nodes). glTF is y-up: city (x, y, z) maps
/// to glTF (x, z, -y). With `loa0`, a first node "LOA0" holds every building as it is with PBR
/// materials and embedded PNG textures (writeTexturedLoa0.cpp says how the facades are split), and
/// LOA 0's roads and water. \throws std::runtime_error naming the file on failure.
void writeGlb(const std::filesystem::path& file, const std::vector<FeatureMesh>& meshes,
              const GeneralizedCity& generalized, const TexturedLoa0* loa0 = nullptr);

/// Writes one glTF 2.0 binary of `meshes` alone (a landmark modelled from photos, a CAD model):
/// a root node `rootName` with a node per mesh, in writeGlb's frame and materials.
/// \throws std::runtime_error naming the file on failure.
void writeMeshesGlb(const std::filesystem::path& file, const std::vector<FeatureMesh>& meshes, const std::string& rootName);

/// writeMeshesGlb() with every mesh textured from one image (a landmark's atlas): each mesh's
/// `uvs_m` (one per vertex) are coordinates into `atlas`, 0..1 with v = 0 at its top row as glTF
/// has them; the atlas is embedded as a PNG and drawn through one PBR material (white base colour
/// times the texture, roughness 0.9, not metallic). \throws std::runtime_error naming the file.
void writeTexturedMeshesGlb(const std::filesystem::path& file, const std::vector<FeatureMesh>& meshes,
                            const materials::Image& atlas, const std::string& rootName);

/// Writes DIR/loa1.png, ... plan views: blocks grey, landmarks coloured by hierarchy level, roads,
/// water. widthPx is the longer side. \throws std::runtime_error naming the file on failure.
void writePreviewPngs(const std::filesystem::path& directory, const CityModel& city,
                      const GeneralizedCity& generalized, int widthPx = 2048);

}  // namespace cw::generalization
