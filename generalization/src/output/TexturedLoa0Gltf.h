#pragma once
// LOA 0 into a glTF model (writeGlb() with a TexturedLoa0): the buildings as they are, split by
// splitFacade() into roof, wall and opening tiles, with PBR materials whose textures are embedded.

#include <cw/generalization/export.h>

#include <vector>

#include <tiny_gltf.h>

namespace cw::generalization {

/// Adds LOA 0's buildings to `model`: one mesh per building with one primitive per material it uses,
/// the materials (one per library material used plainly, one per wall + opening composite used), the
/// textures and their PNG images, whose bytes go to the end of model.buffers[0] (which must exist).
/// Returns the buildings' nodes (in model.nodes, not yet anyone's children).
/// \throws cw::Error naming the map that cannot be read.
std::vector<int> addTexturedLoa0(tinygltf::Model& model, const TexturedLoa0& loa0);

}  // namespace cw::generalization
