#include <cw/photomodel/Mesh.h>

#include "Surfaces.h"

namespace cw::photomodel {

std::vector<ModelMesh> meshModel(const Project& project, const std::vector<double>& params, int roundSegments) {
    std::vector<ModelMesh> meshes;
    for (const detail::BlockSurfaces& block : detail::modelSurfaces(project, params, roundSegments)) {
        ModelMesh mesh;
        for (const detail::PlanarSurface& surface : block.planar) detail::appendPlanar(mesh, surface);
        if (block.side) detail::appendRoundSide(mesh, *block.side);
        meshes.push_back(std::move(mesh));
    }
    return meshes;
}

}  // namespace cw::photomodel
