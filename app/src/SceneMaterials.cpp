#include "SceneMaterials.h"

#include <cw/core/Error.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <string>

namespace cw::app {
namespace {

constexpr double kDefaultWindowWidth_m = 2.5;

std::int32_t materialOf(const materials::BuildingMaterials& drawn, materials::Category category) {
    return drawn.material[static_cast<std::size_t>(category)];
}

// The mean occlusion, roughness and metalness of one ORM layer; without one, the shaders' defaults.
std::array<float, 3> meanOrm(const materials::BakedTextures& baked, std::int32_t layer) {
    if (layer < 0) return {1.0f, 0.8f, 0.0f};
    const std::size_t texels = std::size_t{baked.layerSize} * baked.layerSize;
    const std::uint8_t* begin = baked.orm.data() + static_cast<std::size_t>(layer) * texels * 4u;
    std::uint64_t occlusion = 0, roughness = 0, metalness = 0;
    for (std::size_t i = 0; i < texels; ++i) {
        occlusion += begin[4 * i];
        roughness += begin[4 * i + 1];
        metalness += begin[4 * i + 2];
    }
    const auto mean = [&](std::uint64_t sum) { return static_cast<float>(sum) / (255.0f * static_cast<float>(texels)); };
    return {mean(occlusion), mean(roughness), mean(metalness)};
}

// The bounding box of an albedo layer's texels with alpha above zero, in [0, 1] (rows from the
// top), one texel wider on each side for the bilinear footprint; the whole tile when every texel
// is opaque or the layer is missing.
std::array<float, 4> openingBox(const materials::BakedTextures& baked, std::int32_t layer) {
    if (layer < 0 || baked.layerSize == 0) return {0.0f, 0.0f, 1.0f, 1.0f};
    const std::uint32_t size = baked.layerSize;
    const std::uint8_t* texels = baked.albedo.data() + static_cast<std::size_t>(layer) * size * size * 4u;
    std::uint32_t x0 = size, y0 = size, x1 = 0, y1 = 0;
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            if (texels[(std::size_t{y} * size + x) * 4u + 3u] == 0) continue;
            x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
        }
    }
    if (x0 > x1) return {0.0f, 0.0f, 0.0f, 0.0f};  // all transparent: never fetched
    const auto at = [&](std::int64_t texel) {
        return std::clamp(static_cast<float>(texel) / static_cast<float>(size), 0.0f, 1.0f);
    };
    return {at(std::int64_t{x0} - 1), at(std::int64_t{y0} - 1), at(std::int64_t{x1} + 2), at(std::int64_t{y1} + 2)};
}

}  // namespace

std::vector<materials::BuildingMaterials> drawCityMaterials(const generalization::CityModel& city,
                                                            const materials::MaterialLibrary& library,
                                                            const materials::MaterialOverrides& overrides) {
    std::vector<materials::BuildingMaterials> drawn;
    drawn.reserve(city.buildings.size());
    for (const generalization::Building& building : city.buildings) {
        drawn.push_back(overrides.materialsFor(library, building.sourceId, building.name));
    }
    return drawn;
}

std::vector<double> windowWidths(const materials::MaterialLibrary& library,
                                 const std::vector<materials::BuildingMaterials>& drawn) {
    std::vector<double> widths;
    widths.reserve(drawn.size());
    for (const materials::BuildingMaterials& building : drawn) {
        std::int32_t window = materialOf(building, materials::Category::UpperWindow);
        if (window < 0) window = materialOf(building, materials::Category::GroundWindow);
        widths.push_back(window >= 0 ? library.materials[static_cast<std::size_t>(window)].size_m[0]
                                     : kDefaultWindowWidth_m);
    }
    return widths;
}

SceneMaterials sceneMaterials(const materials::MaterialLibrary& library, materials::BakedTextures baked,
                              const std::vector<materials::BuildingMaterials>& drawn,
                              const std::vector<generalization::FacadeLayout>& layouts) {
    if (library.materials.size() >= scene::kNoSceneMaterial) {
        throw Error(library.source, std::to_string(library.materials.size()) + " materials, more than the " +
                                        std::to_string(scene::kNoSceneMaterial - 1) + " a scene holds");
    }
    // Per layer, not per material: tinted variants share their layers, and each scan reads a layer.
    std::vector<std::optional<std::array<float, 3>>> meanOfOrmLayer(baked.ormLayers());
    std::vector<std::optional<std::array<float, 4>>> boxOfAlbedoLayer(baked.albedoLayers());
    const auto cached = [](auto& cache, std::int32_t layer, auto&& compute) {
        if (layer < 0 || static_cast<std::size_t>(layer) >= cache.size()) return compute(layer);
        auto& entry = cache[static_cast<std::size_t>(layer)];
        if (!entry) entry = compute(layer);
        return *entry;
    };
    SceneMaterials scene;
    scene.materials.reserve(library.materials.size());
    for (std::size_t i = 0; i < library.materials.size(); ++i) {
        const materials::Material& material = library.materials[i];
        const materials::BakedTextures::Layers& layers = baked.materials[i];
        scene::SceneMaterial entry{};
        entry.albedoLayer = layers.albedo;
        entry.normalLayer = layers.normal;
        entry.ormLayer = layers.orm;
        entry.category = static_cast<scene::SceneMaterialCategory>(material.category);
        entry.size_m[0] = material.size_m[0];
        entry.size_m[1] = material.size_m[1];
        const std::array<float, 3> mean =
            cached(meanOfOrmLayer, layers.orm, [&](std::int32_t layer) { return meanOrm(baked, layer); });
        entry.meanRoughnessMetalness[0] = mean[1];
        entry.meanRoughnessMetalness[1] = mean[2];
        std::copy_n(material.tint.begin(), 3, entry.tint);
        entry.tint[3] = mean[0];
        const std::array<float, 4> box =
            cached(boxOfAlbedoLayer, layers.albedo, [&](std::int32_t layer) { return openingBox(baked, layer); });
        std::copy(box.begin(), box.end(), entry.openingBox);
        scene.materials.push_back(entry);
    }
    scene.facades.reserve(drawn.size());
    for (std::size_t b = 0; b < drawn.size(); ++b) {
        scene::SceneFacade facade{};
        for (std::size_t c = 0; c < scene::kSceneMaterialCategories; ++c) {
            const std::int32_t material = drawn[b].material[c];
            facade.material[c] = material >= 0 ? static_cast<std::uint16_t>(material) : scene::kNoSceneMaterial;
        }
        const generalization::FacadeLayout layout = b < layouts.size() ? layouts[b] : generalization::FacadeLayout{};
        facade.doorColumn = layout.doorColumn;
        facade.groundFloor_m = layout.groundFloor_m;
        facade.floorHeight_m = layout.floorHeight_m > 0.0f ? layout.floorHeight_m : 3.0f;
        facade.wallTop_m = layout.wallTop_m;
        scene.facades.push_back(facade);
    }
    scene.textures = {baked.layerSize, baked.albedoLayers(), baked.normalLayers(), baked.ormLayers()};
    scene.albedoTexels = std::move(baked.albedo);
    scene.normalTexels = std::move(baked.normal);
    scene.ormTexels = std::move(baked.orm);
    return scene;
}

}  // namespace cw::app
