// The textured mesh of a placed CAD model (cadMeshes.h). The triangles come from the same reader
// as the footprint (CadScene.h); this file adds what only drawing needs: normals, texture
// coordinates, materials and where their textures are.

#include <cw/generalization/cadMeshes.h>

#include "CadScene.h"

#include <cw/generalization/import.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <string_view>

#include <assimp/material.h>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;

std::string lowerCase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

// "%20" and friends: glTF and X3D write texture names as URIs.
std::string percentDecoded(std::string_view text) {
    std::string decoded;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '%' && i + 2 < text.size() && std::isxdigit(static_cast<unsigned char>(text[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(text[i + 2]))) {
            decoded.push_back(static_cast<char>(std::stoi(std::string(text.substr(i + 1, 2)), nullptr, 16)));
            i += 2;
        } else {
            decoded.push_back(text[i]);
        }
    }
    return decoded;
}

// The file in `directory` whose name equals `name` but for case (3DS files written on Windows name
// "IMAGE1.JPG" for image1.jpg), or empty.
fs::path caseInsensitiveMatch(const fs::path& directory, const std::string& name) {
    std::error_code error;
    if (!fs::is_directory(directory, error)) return {};
    const std::string wanted = lowerCase(name);
    for (const auto& entry : fs::directory_iterator(directory, error)) {
        if (entry.is_regular_file(error) && lowerCase(entry.path().filename().string()) == wanted) return entry.path();
    }
    return {};
}

// A texture name as a model file writes it, resolved against the model's folder: the exact path,
// else the same name in another case there, else the bare file name next to the model (absolute
// paths of the machine that exported it). Empty when none exists.
fs::path resolveOneTexture(const std::string& written, const fs::path& modelDirectory) {
    std::string name = percentDecoded(written);
    std::replace(name.begin(), name.end(), '\\', '/');
    if (name.starts_with("file://")) name.erase(0, 7);
    if (name.empty()) return {};
    fs::path path(name);
    if (path.is_relative()) path = modelDirectory / path;
    std::error_code error;
    if (fs::is_regular_file(path, error)) return path.lexically_normal();
    const std::string fileName = path.filename().string();
    if (fs::path found = caseInsensitiveMatch(path.parent_path(), fileName); !found.empty()) return found;
    return caseInsensitiveMatch(modelDirectory, fileName);
}

// X3D gives a list of alternatives ("earth-topo.png" "earth-topo.jpg" ...), which assimp hands on
// with the quotes between them: the first that exists wins.
fs::path resolveTexture(const std::string& written, const fs::path& modelDirectory) {
    if (written.find('"') == std::string::npos) return resolveOneTexture(written, modelDirectory);
    std::size_t start = 0;
    while (start <= written.size()) {
        const std::size_t end = std::min(written.find('"', start), written.size());
        const std::string piece = written.substr(start, end - start);
        if (piece.find_first_not_of(" \t") != std::string::npos && piece.find("://") == std::string::npos) {
            if (fs::path found = resolveOneTexture(piece, modelDirectory); !found.empty()) return found;
        }
        start = end + 1;
    }
    return {};
}

CadEmbeddedTexture copyEmbedded(const aiTexture& texture) {
    CadEmbeddedTexture copy;
    if (texture.mHeight == 0) {
        // Compressed: mWidth is the byte count of the encoded file.
        const auto* bytes = reinterpret_cast<const std::uint8_t*>(texture.pcData);
        copy.bytes.assign(bytes, bytes + texture.mWidth);
        copy.formatHint = texture.achFormatHint;
        return copy;
    }
    copy.width = texture.mWidth;
    copy.height = texture.mHeight;
    copy.bytes.reserve(static_cast<std::size_t>(texture.mWidth) * texture.mHeight * 4);
    for (std::size_t i = 0; i < static_cast<std::size_t>(texture.mWidth) * texture.mHeight; ++i) {
        const aiTexel& texel = texture.pcData[i];   // stored b, g, r, a
        copy.bytes.insert(copy.bytes.end(), {texel.r, texel.g, texel.b, texel.a});
    }
    return copy;
}

class MaterialReader {
public:
    MaterialReader(const aiScene& scene, const CadModel& model, CadMesh& out, std::vector<Warning>& warnings)
        : m_scene(scene), m_model(model), m_out(out), m_warnings(warnings),
          m_directory(fs::path(model.path).parent_path()) {}

    // The CadMesh material of the scene's material `index`, made the first time it is used.
    std::uint32_t materialOf(unsigned index) {
        if (const auto found = m_materials.find(index); found != m_materials.end()) return found->second;
        const auto ours = static_cast<std::uint32_t>(m_out.materials.size());
        m_out.materials.push_back(index < m_scene.mNumMaterials ? read(*m_scene.mMaterials[index]) : CadMaterial{});
        m_materials.emplace(index, ours);
        return ours;
    }

private:
    CadMaterial read(const aiMaterial& material) {
        CadMaterial result;
        result.name = material.GetName().C_Str();
        aiString texture;
        const bool named = material.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS ||
                           material.GetTexture(aiTextureType_BASE_COLOR, 0, &texture) == AI_SUCCESS;
        if (named) {
            const auto [embedded, embeddedIndex] = m_scene.GetEmbeddedTextureAndIndex(texture.C_Str());
            if (embedded) {
                result.embeddedTexture = embeddedOf(*embedded, embeddedIndex);
            } else if (const fs::path file = resolveTexture(texture.C_Str(), m_directory); !file.empty()) {
                result.textureFile = file.string();
            } else {
                m_warnings.push_back({m_model.path, texture.C_Str(), "CAD texture not found"});
            }
        } else if (!m_model.texture.empty()) {
            if (fs::is_regular_file(m_model.texture)) result.textureFile = m_model.texture;
            else m_warnings.push_back({m_model.path, m_model.texture, "CAD texture not found"});
        }
        aiColor4D base(1.0f, 1.0f, 1.0f, 1.0f), diffuse(1.0f, 1.0f, 1.0f, 1.0f);
        const bool hasBase = material.Get(AI_MATKEY_BASE_COLOR, base) == AI_SUCCESS;
        material.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
        const bool textured = !result.textureFile.empty() || result.embeddedTexture >= 0;
        if (hasBase) result.colour = {base.r, base.g, base.b};
        else if (!textured) result.colour = {diffuse.r, diffuse.g, diffuse.b};
        return result;
    }

    std::int32_t embeddedOf(const aiTexture& texture, int sceneIndex) {
        const auto [found, inserted] = m_embedded.emplace(sceneIndex, static_cast<std::int32_t>(m_out.embeddedTextures.size()));
        if (inserted) m_out.embeddedTextures.push_back(copyEmbedded(texture));
        return found->second;
    }

    const aiScene& m_scene;
    const CadModel& m_model;
    CadMesh& m_out;
    std::vector<Warning>& m_warnings;
    fs::path m_directory;
    std::map<unsigned, std::uint32_t> m_materials;
    std::map<int, std::int32_t> m_embedded;
};

void appendMesh(const aiMesh& source, const glm::dmat4& T_city_model, const glm::dmat3& normalMatrix,
                std::uint32_t material, TriangleMesh& mesh) {
    const auto first = static_cast<std::uint32_t>(mesh.positions_m.size());
    const bool hasUv = source.HasTextureCoords(0);
    for (unsigned v = 0; v < source.mNumVertices; ++v) {
        const aiVector3D& p = source.mVertices[v];
        mesh.positions_m.emplace_back(T_city_model * glm::dvec4(p.x, p.y, p.z, 1.0));
        glm::dvec3 normal(0.0, 0.0, 1.0);
        if (source.HasNormals()) {
            const aiVector3D& n = source.mNormals[v];
            const glm::dvec3 turned = normalMatrix * glm::dvec3(n.x, n.y, n.z);
            if (glm::dot(turned, turned) > 1e-24) normal = glm::normalize(turned);
        }
        mesh.normals.emplace_back(normal);
        mesh.uvs_m.emplace_back(hasUv ? glm::vec2(source.mTextureCoords[0][v].x, source.mTextureCoords[0][v].y)
                                      : glm::vec2(0.0f));
        mesh.materials.push_back(material);
    }
    for (unsigned f = 0; f < source.mNumFaces; ++f) {
        const aiFace& face = source.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines after triangulation
        for (unsigned k = 0; k < 3; ++k) mesh.indices.push_back(first + face.mIndices[k]);
    }
}

}  // namespace

std::optional<CadMesh> loadCadMesh(const CadModel& model, std::vector<Warning>& warnings) {
    Assimp::Importer importer;
    const aiScene* scene = nullptr;
    try {
        scene = &detail::readCadScene(importer, model.path, detail::CadDetail::Surfaces);
    } catch (const InputError& error) {
        warnings.push_back({model.path, error.what(), "CAD model not drawn (its footprint prism is)"});
        return std::nullopt;
    }
    const glm::dmat4 T_city_model = cadModelTransform(model);
    const glm::dmat3 normalMatrix = glm::inverseTranspose(glm::dmat3(T_city_model));
    CadMesh result;
    MaterialReader materials(*scene, model, result, warnings);
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& mesh = *scene->mMeshes[m];
        if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
        appendMesh(mesh, T_city_model, normalMatrix, materials.materialOf(mesh.mMaterialIndex), result.mesh);
    }
    if (result.mesh.indices.empty()) {
        warnings.push_back({model.path, "", "CAD model not drawn (its footprint prism is): no triangles"});
        return std::nullopt;
    }
    return result;
}

}  // namespace cw::generalization
