#include "CadDrawing.h"

#include <cw/core/Error.h>
#include <cw/generalization/cadMeshes.h>
#include <cw/materials/MaterialMaps.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace cw::app {
namespace {

using ImagePointer = std::shared_ptr<const materials::Image>;

// A material without a texture: white, so that the tint is its colour. Small: the bake resizes it.
ImagePointer whiteImage() {
    auto image = std::make_shared<materials::Image>();
    image->width = image->height = 4;
    image->rgba.assign(4 * 4 * 4, 255);
    return image;
}

// Decodes the textures of the CAD materials, each file once however many models use it; a texture
// that does not decode is a warning and the material falls back to white.
class TextureCache {
public:
    explicit TextureCache(std::vector<generalization::Warning>& warnings) : m_warnings(warnings) {}

    ImagePointer file(const std::string& path, const std::string& model) {
        if (const auto found = m_files.find(path); found != m_files.end()) return found->second;
        ImagePointer image = decoded(model, path, [&] { return materials::readImage(path); });
        m_files.emplace(path, image);
        return image;
    }

    ImagePointer embedded(const generalization::CadEmbeddedTexture& texture, const std::string& model, std::size_t index) {
        const std::string name = model + "#texture" + std::to_string(index);
        return decoded(model, name, [&] {
            if (texture.width == 0) return materials::decodeImage(texture.bytes, texture.formatHint, name);
            materials::Image raw;
            raw.width = texture.width;
            raw.height = texture.height;
            raw.rgba = texture.bytes;
            return raw;
        });
    }

    const ImagePointer& white() const { return m_white; }

private:
    template <typename Decode>
    ImagePointer decoded(const std::string& model, const std::string& name, Decode&& decode) {
        try {
            materials::Image image = decode();
            if (image.width == 0 || image.height == 0 || image.rgba.size() != std::size_t{image.width} * image.height * 4)
                throw Error(name, "image has no pixels");
            return std::make_shared<const materials::Image>(std::move(image));
        } catch (const Error& error) {
            m_warnings.push_back({model, error.what(), "CAD texture unreadable (drawn white)"});
            return m_white;
        }
    }

    std::vector<generalization::Warning>& m_warnings;
    std::map<std::string, ImagePointer> m_files;
    ImagePointer m_white = whiteImage();
};

materials::Material libraryMaterial(const generalization::CadMaterial& cad, const generalization::CadMesh& mesh,
                                    const std::string& model, std::size_t index, TextureCache& textures) {
    materials::Material material;
    material.name = "cad:" + std::filesystem::path(model).filename().string() + ":" +
                    (cad.name.empty() ? std::to_string(index) : cad.name);
    material.category = materials::Category::Wall;
    if (!cad.textureFile.empty()) {
        material.albedo = cad.textureFile;
        material.albedoImage = textures.file(cad.textureFile, model);
    } else if (cad.embeddedTexture >= 0 && static_cast<std::size_t>(cad.embeddedTexture) < mesh.embeddedTextures.size()) {
        const auto embedded = static_cast<std::size_t>(cad.embeddedTexture);
        material.albedo = model + "#texture" + std::to_string(embedded);
        material.albedoImage = textures.embedded(mesh.embeddedTextures[embedded], model, embedded);
    } else {
        material.albedo = "white";
        material.albedoImage = textures.white();
    }
    material.size_m = {1.0f, 1.0f};
    material.tint = {cad.colour.r, cad.colour.g, cad.colour.b};
    return material;
}

}  // namespace

CadDrawing loadCadDrawing(const generalization::CityModel& city, std::size_t firstMaterial,
                          std::vector<generalization::Warning>& warnings) {
    CadDrawing drawing;
    TextureCache textures(warnings);
    for (const generalization::CadModel& model : city.cadModels) {
        std::optional<generalization::CadMesh> cad = generalization::loadCadMesh(model, warnings);
        if (!cad) {
            drawing.meshes.emplace_back();
            continue;
        }
        const std::size_t first = firstMaterial + drawing.materials.size();
        for (std::size_t m = 0; m < cad->materials.size(); ++m) {
            drawing.materials.push_back(libraryMaterial(cad->materials[m], *cad, model.path, m, textures));
        }
        for (std::uint32_t& material : cad->mesh.materials) material += static_cast<std::uint32_t>(first);
        drawing.meshes.push_back(std::move(cad->mesh));
    }
    return drawing;
}

void drawCadModels(std::vector<generalization::FeatureMesh>& features, const CadDrawing& drawing) {
    for (generalization::FeatureMesh& feature : features) {
        if (feature.cadModel < 0 || static_cast<std::size_t>(feature.cadModel) >= drawing.meshes.size()) continue;
        if (const auto& mesh = drawing.meshes[static_cast<std::size_t>(feature.cadModel)]) feature.mesh = *mesh;
    }
}

}  // namespace cw::app
