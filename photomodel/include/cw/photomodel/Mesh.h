#pragma once
/// \file
/// The solved model as triangles (world frame, z up, metres): every block closed, faces
/// counter-clockwise seen from outside, flat normals on planar faces and smooth ones on the sides
/// of cylinders and cones. Untextured (texturing is issue 15 §3).

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include <cw/photomodel/Project.h>

namespace cw::photomodel {

struct ModelMesh {
    std::vector<glm::vec3> positions_m;
    std::vector<glm::vec3> normals;
    std::vector<std::uint32_t> indices;
};

/// One mesh per block, at the flat parameters `params` (ModelSolution::params); cylinders and
/// cones with `roundSegments` facets around.
std::vector<ModelMesh> meshModel(const Project& project, const std::vector<double>& params, int roundSegments = 32);

}  // namespace cw::photomodel
