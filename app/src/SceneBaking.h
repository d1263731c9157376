#pragma once
// From the generalization's plain results to the render module's scene-file layout: the one place
// that knows both, so neither module depends on the other.

#include <cw/generalization/bake.h>
#include <cw/generalization/facades.h>
#include <cw/scene/SceneFile.h>

#include <vector>

namespace cw::app {

/// What the scene file holds of the materials (SceneMaterials.h makes it): one facade per source
/// building (index = building index = feature id), the library's materials and texture layers.
struct SceneMaterials {
    std::vector<scene::SceneFacade> facades;
    std::vector<scene::SceneMaterial> materials;
    scene::SceneTextureInfo textures{0, 0, 0, 0};
    std::vector<std::uint8_t> albedoTexels;
    std::vector<std::uint8_t> normalTexels;
    std::vector<std::uint8_t> ormTexels;
};

/// The scene of a generalized city; with `cityAsItIs`, LOA 0 too. Meshes with facade surfaces take
/// their facade from `materials` by their feature id; meshes with per-vertex materials (CAD models)
/// are Textured surfaces of those scene materials.
scene::SceneData toSceneData(const generalization::CityModel& city,
                              const generalization::GeneralizedCity& generalized,
                              const std::vector<generalization::FeatureMesh>& meshes,
                              const generalization::CityAsItIs* cityAsItIs = nullptr, SceneMaterials materials = {});

}  // namespace cw::app
