#pragma once
/// \file
/// The detailed mesh of a placed CAD model (CityModel::cadModels), as the renderer draws it instead
/// of its footprint prism: the model's triangles in the city frame, its texture coordinates and,
/// per vertex, which of its materials it shows. Plain data, no GL and no image decoding: app/ turns
/// the materials into library materials (embedded images are decoded there).
///
///     std::vector<Warning> warnings;
///     if (std::optional<CadMesh> cad = loadCadMesh(city.cadModels[i], warnings)) {
///         // cad->mesh.materials[v] indexes cad->materials
///     }

#include <cw/generalization/CityModel.h>
#include <cw/generalization/bake.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace cw::generalization {

/// A texture stored inside the model file (GLB, some FBX and X3D files).
struct CadEmbeddedTexture {
    /// width == 0: `bytes` is an encoded image file (PNG, JPEG, ...), `formatHint` its extension as
    /// assimp gives it ("png", "jpg"). width > 0: raw pixels, RGBA8, rows top to bottom.
    std::uint32_t width = 0, height = 0;
    std::string formatHint;
    std::vector<std::uint8_t> bytes;
};

/// One material of a CAD model: its diffuse / base colour texture and colour.
struct CadMaterial {
    std::string name;            ///< as the model names it (may be empty)
    /// The texture's absolute path, found next to the model (by the exact name, else by a
    /// case-insensitive match of its file name); or the manifest's "texture" for a material that
    /// names none; empty: none (or an embedded one).
    std::string textureFile;
    /// Index into CadMesh::embeddedTextures, or -1.
    std::int32_t embeddedTexture = -1;
    /// Linear factor on the texture's colour: glTF's base colour factor; for other formats white
    /// when textured (their diffuse colour stands for the texture, not a tint), the diffuse colour
    /// when not.
    glm::vec3 colour{1.0f};
};

/// A CAD model ready to draw: one mesh in the city frame (cadModelTransform()), with
/// `mesh.uvs_m` in the texture's repeats (v = 0 at the image's top row) and `mesh.materials`
/// indexing `materials`; `surfaces` and `windowU` stay empty.
struct CadMesh {
    TriangleMesh mesh;
    std::vector<CadMaterial> materials;
    std::vector<CadEmbeddedTexture> embeddedTextures;
};

/// Reads `model.path` with the same importer steps as the footprint (one shared reader) and
/// transforms it by cadModelTransform(model). A model that cannot be read gives nullopt and a
/// warning ("cannot draw CAD model: ..."); a texture that is not found gives a warning ("CAD
/// texture not found: NAME") and a material without it. Never throws for bad input.
std::optional<CadMesh> loadCadMesh(const CadModel& model, std::vector<Warning>& warnings);

}  // namespace cw::generalization
