#pragma once
// Reading one CAD model file with assimp: the one place that picks the importer's steps, shared by
// the footprints (CadManifestReader.cpp) and the textured meshes the renderer draws (cadMeshes.cpp),
// so that both see the same triangles.

#include <string>

#include <assimp/Importer.hpp>
#include <assimp/scene.h>

namespace cw::generalization::detail {

/// What the caller needs of a model beyond its triangles.
enum class CadDetail {
    Shape,     ///< positions only (footprint and height)
    Surfaces,  ///< also normals (smooth where the file has none) and texture coordinates
};

/// Reads `file` into `importer` (which owns the result): triangulated, node transforms applied (one
/// flat mesh list in model units). With CadDetail::Surfaces texture coordinates have v = 0 at the
/// image's top row, as the texture layers store it (rows top to bottom), for every format.
/// \throws InputError "file: CAD model not found" or "file: cannot read CAD model: <why>".
const aiScene& readCadScene(Assimp::Importer& importer, const std::string& file, CadDetail detail);

}  // namespace cw::generalization::detail
