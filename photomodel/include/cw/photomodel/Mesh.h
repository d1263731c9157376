#pragma once
/// \file
/// The solved model as triangles (world frame, z up, metres): every block closed, faces
/// counter-clockwise seen from outside, flat normals on planar faces and smooth ones on the sides
/// of cylinders and cones. meshModel() leaves it untextured; textureModel() (Texturing.h) fills
/// `uvs` with coordinates into its atlas.

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include <cw/photomodel/Project.h>

namespace cw::photomodel {

struct ModelMesh {
    std::vector<glm::vec3> positions_m;
    std::vector<glm::vec3> normals;
    std::vector<std::uint32_t> indices;
    std::vector<glm::vec2> uvs;  ///< empty, or one per vertex: atlas coordinates, 0..1, v = 0 at the atlas's top row (glTF's)
};

/// One mesh per block, at the flat parameters `params` (ModelSolution::params); cylinders and
/// cones with `roundSegments` facets around.
std::vector<ModelMesh> meshModel(const Project& project, const std::vector<double>& params, int roundSegments = 32);

}  // namespace cw::photomodel
