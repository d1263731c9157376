#include "CadScene.h"

#include "SourceData.h"

#include <filesystem>

#include <assimp/postprocess.h>

namespace cw::generalization::detail {

const aiScene& readCadScene(Assimp::Importer& importer, const std::string& file, CadDetail detail) {
    if (!std::filesystem::is_regular_file(file)) throwInputError(file, "CAD model not found");
    unsigned steps = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices;
    // assimp hands out OpenGL-style texture coordinates (v = 0 at the bottom row); FlipUVs turns
    // them to the top-row origin of the layers. Smooth normals only fill in what a file lacks;
    // TransformUVCoords bakes a material's texture tiling and offset (3DS) into the coordinates.
    if (detail == CadDetail::Surfaces) steps |= aiProcess_GenSmoothNormals | aiProcess_FlipUVs | aiProcess_TransformUVCoords;
    const aiScene* scene = importer.ReadFile(file, steps);
    if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || scene->mNumMeshes == 0) {
        throwInputError(file, std::string("cannot read CAD model: ") + (scene ? "no meshes" : importer.GetErrorString()));
    }
    return *scene;
}

}  // namespace cw::generalization::detail
