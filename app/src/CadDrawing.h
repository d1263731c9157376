#pragma once
// The CAD models of a city as the scene draws them (README "CAD landmarks"): each model's own
// textured mesh in place of its footprint prism, and its materials appended to the library's, so
// that they go through the same texture layers and material table as every facade.

#include <cw/generalization/CityModel.h>
#include <cw/generalization/bake.h>
#include <cw/materials/MaterialLibrary.h>

#include <cstddef>
#include <optional>
#include <vector>

namespace cw::app {

struct CadDrawing {
    /// Per CityModel::cadModels entry: its mesh, whose `materials` index the scene's material table
    /// (the library's materials first, then `materials`); nullopt: it keeps its prism.
    std::vector<std::optional<generalization::TriangleMesh>> meshes;
    /// Scene materials firstMaterial, firstMaterial + 1, ...: category wall, size 1 x 1 m (the
    /// coordinates are in repeats), the texture decoded in memory (a white one when there is none,
    /// tinted by the model's colour). Models and materials sharing a texture file share its image.
    std::vector<materials::Material> materials;
};

/// Loads every CAD model of `city` (generalization::loadCadMesh) and decodes its textures. A model
/// or texture that cannot be read adds a warning to `warnings` and is left out (the prism, a white
/// texture); never throws for bad input.
CadDrawing loadCadDrawing(const generalization::CityModel& city, std::size_t firstMaterial,
                          std::vector<generalization::Warning>& warnings);

/// Gives every feature with a CAD model that `drawing` has a mesh for that mesh instead of its own.
void drawCadModels(std::vector<generalization::FeatureMesh>& features, const CadDrawing& drawing);

}  // namespace cw::app
