#include "GpuMaterials.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <span>
#include <tuple>
#include <utility>

#include <cw/core/Srgb.h>

namespace cw::render::detail {
namespace {

// The detail array holds one layer per pair of normal and ORM layers the materials use: normal x
// and y in R and G (z follows from a unit normal), roughness in B, occlusion in A. One fetch gives
// a pixel both maps: on llvmpipe every fetch site costs on every pixel, taken or not. Metalness
// is the material's mean: facade materials are metal or not as a whole. Combined here, not in the
// file, so scene files keep glTF's ORM convention that the library and the exports share.
std::vector<std::uint8_t> combineDetail(std::span<const std::pair<std::int32_t, std::int32_t>> pairs,
                                        std::span<const std::uint8_t> normals, std::span<const std::uint8_t> orms,
                                        std::size_t texelsPerLayer) {
    std::vector<std::uint8_t> texels(texelsPerLayer * 4u * pairs.size());
    std::uint8_t* out = texels.data();
    for (const auto& [normalLayer, ormLayer] : pairs) {
        const std::uint8_t* normal =
            normalLayer >= 0 ? normals.data() + texelsPerLayer * 4u * static_cast<std::size_t>(normalLayer) : nullptr;
        const std::uint8_t* orm =
            ormLayer >= 0 ? orms.data() + texelsPerLayer * 4u * static_cast<std::size_t>(ormLayer) : nullptr;
        for (std::size_t t = 0; t < texelsPerLayer; ++t, out += 4) {
            out[0] = normal ? normal[4 * t] : 128u;
            out[1] = normal ? normal[4 * t + 1] : 128u;
            out[2] = orm ? orm[4 * t + 1] : 204u;  // roughness 0.8 without a map
            out[3] = orm ? orm[4 * t] : 255u;      // occlusion 1
        }
    }
    return texels;
}

// The mean of an albedo layer inside a box (s0, t0, s1, t1 of the layer; t = 0 its top row):
// linear RGB weighted by alpha, and the mean alpha. What facades.glsl composes over the wall for a
// window too small on screen to be worth its texture fetch.
std::array<float, 4> openingMean(const std::uint8_t* layer, std::uint32_t layerSize, const float (&box)[4]) {
    // The box's edges lie between texels: its first texel starts at s0, its last ends at s1.
    const auto texel = [&](float at, bool end) {
        const float scaled = at * static_cast<float>(layerSize);
        const float index = end ? std::ceil(scaled) - 1.0f : std::floor(scaled);
        return static_cast<std::uint32_t>(std::clamp(index, 0.0f, static_cast<float>(layerSize - 1u)));
    };
    const std::uint32_t x0 = texel(box[0], false), y0 = texel(box[1], false);
    const std::uint32_t x1 = std::max(texel(box[2], true), x0), y1 = std::max(texel(box[3], true), y0);
    double r = 0.0, g = 0.0, b = 0.0, alpha = 0.0;
    std::size_t count = 0;
    for (std::uint32_t y = y0; y <= y1; ++y) {
        for (std::uint32_t x = x0; x <= x1; ++x, ++count) {
            const std::uint8_t* p = layer + (std::size_t{y} * layerSize + x) * 4u;
            const double a = p[3] / 255.0;
            r += srgbToLinear(p[0] / 255.0f) * a;
            g += srgbToLinear(p[1] / 255.0f) * a;
            b += srgbToLinear(p[2] / 255.0f) * a;
            alpha += a;
        }
    }
    if (alpha <= 0.0) return {0.0f, 0.0f, 0.0f, 0.0f};
    return {static_cast<float>(r / alpha), static_cast<float>(g / alpha), static_cast<float>(b / alpha),
            static_cast<float>(alpha / static_cast<double>(count))};
}

bool isOpening(scene::SceneMaterialCategory category) {
    return category == scene::SceneMaterialCategory::GroundWindow ||
           category == scene::SceneMaterialCategory::UpperWindow || category == scene::SceneMaterialCategory::Door;
}

}  // namespace

GpuMaterials gpuMaterials(const scene::SceneFile& scene) {
    GpuMaterials result;
    const scene::SceneTextureInfo info = scene.textures();
    const std::size_t texelsPerLayer = std::size_t{info.layerSize} * info.layerSize;
    const std::span<const std::uint8_t> albedos = scene.albedoTexels();
    std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
    // Tinted variants share their layers and boxes: each mean is taken once.
    std::map<std::tuple<std::int32_t, float, float, float, float>, std::array<float, 4>> means;
    for (const scene::SceneMaterial& material : scene.materials()) {
        GpuMaterial& gpu = result.materials.emplace_back();
        gpu.albedoLayer = material.albedoLayer;
        gpu.category = static_cast<std::uint32_t>(material.category);
        std::copy_n(material.size_m, 2, gpu.size_m);
        std::copy_n(material.meanRoughnessMetalness, 2, gpu.meanRoughnessMetalness);
        std::copy_n(material.tint, 4, gpu.tint);
        std::copy_n(material.openingBox, 4, gpu.openingBox);
        const std::pair<std::int32_t, std::int32_t> pair{material.normalLayer, material.ormLayer};
        if (pair.first >= 0 || pair.second >= 0) {
            auto found = std::find(pairs.begin(), pairs.end(), pair);
            if (found == pairs.end()) found = pairs.insert(pairs.end(), pair);
            gpu.detailLayer = static_cast<std::int32_t>(found - pairs.begin());
        }
        if (isOpening(material.category) && material.albedoLayer >= 0 && texelsPerLayer > 0) {
            const auto key = std::tuple{material.albedoLayer, material.openingBox[0], material.openingBox[1],
                                        material.openingBox[2], material.openingBox[3]};
            auto mean = means.find(key);
            if (mean == means.end()) {
                const std::uint8_t* layer = albedos.data() + texelsPerLayer * 4u * static_cast<std::size_t>(material.albedoLayer);
                mean = means.emplace(key, openingMean(layer, info.layerSize, material.openingBox)).first;
            }
            for (int c = 0; c < 3; ++c) gpu.openingMean[c] = mean->second[static_cast<std::size_t>(c)] * material.tint[c];
            gpu.openingMean[3] = mean->second[3];
        }
    }
    result.detailLayers = static_cast<std::uint32_t>(pairs.size());
    result.detailTexels = combineDetail(pairs, scene.normalTexels(), scene.ormTexels(), texelsPerLayer);
    return result;
}

}  // namespace cw::render::detail
