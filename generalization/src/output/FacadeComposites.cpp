// Composing a wall tile with its window or door (FacadeComposites.h) the way facades.glsl's over()
// does: albedo (linear, tinted), normal and ORM mixed by the opening's alpha.

#include "output/FacadeComposites.h"

#include <cw/core/Srgb.h>
#include <cw/materials/MaterialMaps.h>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace cw::generalization {
namespace {

// What a material without an ORM map has (MaterialLibrary.h).
constexpr glm::vec3 kDefaultOrm{1.0f, 0.8f, 0.0f};

std::uint8_t toByte(float value) { return static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f)); }

// Bilinear sample at (x, y) in image fractions (row 0 at y = 0), repeating or clamped at the edges.
glm::vec4 sample(const materials::Image& image, float x, float y, bool repeat) {
    const auto w = static_cast<int>(image.width), h = static_cast<int>(image.height);
    const float fx = x * static_cast<float>(w) - 0.5f, fy = y * static_cast<float>(h) - 0.5f;
    const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
    const float tx = fx - static_cast<float>(x0), ty = fy - static_cast<float>(y0);
    const auto texel = [&](int px, int py) {
        px = repeat ? ((px % w) + w) % w : std::clamp(px, 0, w - 1);
        py = repeat ? ((py % h) + h) % h : std::clamp(py, 0, h - 1);
        const std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(py) * image.width + static_cast<std::size_t>(px)) * 4];
        return glm::vec4(p[0], p[1], p[2], p[3]) / 255.0f;
    };
    const glm::vec4 top = texel(x0, y0) * (1.0f - tx) + texel(x0 + 1, y0) * tx;
    const glm::vec4 bottom = texel(x0, y0 + 1) * (1.0f - tx) + texel(x0 + 1, y0 + 1) * tx;
    return top * (1.0f - ty) + bottom * ty;
}

struct Layer {
    glm::vec3 albedo_linear, normal, orm;
    float alpha = 1.0f;
};

struct MaterialMaps {
    const materials::Material* material = nullptr;
    const materials::Image *albedo = nullptr, *normal = nullptr, *orm = nullptr;

    Layer at(float x, float y, bool repeat) const {
        Layer layer;
        const glm::vec4 colour = albedo ? sample(*albedo, x, y, repeat) : glm::vec4(1.0f);
        layer.albedo_linear = glm::vec3(srgbToLinear(colour.r), srgbToLinear(colour.g), srgbToLinear(colour.b)) *
                              glm::vec3(material->tint[0], material->tint[1], material->tint[2]);
        layer.alpha = colour.a;
        layer.normal = normal ? glm::vec3(sample(*normal, x, y, repeat)) * 2.0f - 1.0f : glm::vec3(0.0f, 0.0f, 1.0f);
        layer.orm = orm ? glm::vec3(sample(*orm, x, y, repeat)) : kDefaultOrm;
        return layer;
    }
};

MaterialMaps mapsOf(MapCache& maps, std::uint32_t index) {
    const materials::Material& material = maps.library().materials.at(index);
    return {&material, maps.find(material.albedo), maps.find(material.normal), maps.find(material.orm)};
}

materials::Image blank(std::uint32_t size_px) {
    materials::Image image;
    image.width = image.height = size_px;
    image.rgba.assign(static_cast<std::size_t>(size_px) * size_px * 4, 255);
    return image;
}

}  // namespace

const materials::Image* MapCache::find(const std::string& map) {
    if (map.empty()) return nullptr;
    auto found = m_maps.find(map);
    if (found == m_maps.end()) found = m_maps.emplace(map, materials::loadMap(map, m_size_px)).first;
    return &found->second;
}

CompositeMaps composeTile(MapCache& maps, const CompositeTile& tile) {
    const MaterialMaps wall = mapsOf(maps, tile.wall), opening = mapsOf(maps, tile.opening);
    const auto repeatsU = static_cast<float>(tile.wallRepeatsU), repeatsV = static_cast<float>(tile.wallRepeatsV);
    const std::uint32_t size = maps.size_px();
    CompositeMaps result{blank(size), blank(size), blank(size), wall.normal != nullptr || opening.normal != nullptr};
    for (std::uint32_t row = 0; row < size; ++row) {
        const float y = (static_cast<float>(row) + 0.5f) / static_cast<float>(size);   // 0 at the top
        for (std::uint32_t column = 0; column < size; ++column) {
            const float x = (static_cast<float>(column) + 0.5f) / static_cast<float>(size);
            Layer layer = wall.at(x * repeatsU, y * repeatsV, true);
            float openingX = x, openingY = y;
            bool inside = true;
            if (tile.door) {   // facades.glsl: the door keeps its width, centred
                openingX = (x - 0.5f) / tile.doorWidth + 0.5f;
                inside = openingX >= 0.0f && openingX <= 1.0f;
            }
            if (inside) {
                const Layer top = opening.at(openingX, openingY, false);
                const float a = top.alpha;
                layer.albedo_linear = layer.albedo_linear * (1.0f - a) + top.albedo_linear * a;
                layer.normal = layer.normal * (1.0f - a) + top.normal * a;
                layer.orm = layer.orm * (1.0f - a) + top.orm * a;
            }
            const std::size_t i = (static_cast<std::size_t>(row) * size + column) * 4;
            const glm::vec3 normal =
                glm::length(layer.normal) > 1e-4f ? glm::normalize(layer.normal) : glm::vec3(0.0f, 0.0f, 1.0f);
            for (int c = 0; c < 3; ++c) {
                result.albedo.rgba[i + c] = toByte(linearToSrgb(layer.albedo_linear[c]));
                result.normal.rgba[i + c] = toByte(normal[c] * 0.5f + 0.5f);
                result.orm.rgba[i + c] = toByte(layer.orm[c]);
            }
        }
    }
    return result;
}

}  // namespace cw::generalization
