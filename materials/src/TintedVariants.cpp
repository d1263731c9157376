// Libraries of many materials for benchmarks (seed 001 §5 speaks of 400): tinted copies of a base
// library's materials. They share the base's maps, so baking them costs no extra layer.

#include <cw/materials/TextureBake.h>

#include <algorithm>

namespace cw::materials {
namespace {

/// A deterministic tint factor for variant `k` of material `material`: brightness 0.7..1.1 and a small
/// warm/cool shift, from a golden-ratio sequence (evenly spread, no generator state).
std::array<float, 3> variantFactor(std::size_t material, std::size_t k) {
    const auto fraction = [](double x) { return static_cast<float>(x - static_cast<double>(static_cast<long long>(x))); };
    const float a = fraction(0.6180339887498949 * static_cast<double>(k) + 0.1 * static_cast<double>(material));
    const float b = fraction(0.7548776662466927 * static_cast<double>(k) + 0.37 * static_cast<double>(material));
    const float brightness = 0.7f + 0.4f * a;
    const float warmth = (b - 0.5f) * 0.2f;   // -0.1 (cool) .. +0.1 (warm)
    return {brightness * (1.0f + warmth), brightness, brightness * (1.0f - warmth)};
}

}  // namespace

MaterialLibrary withTintedVariants(const MaterialLibrary& base, std::size_t count) {
    MaterialLibrary library = base;
    if (base.materials.empty() || base.materials.size() >= count) return library;
    // variants[m]: the indices of material m's variants, in the order they were made.
    std::vector<std::vector<std::uint32_t>> variants(base.materials.size());
    for (std::size_t k = 1; library.materials.size() < count; ++k) {
        for (std::size_t m = 0; m < base.materials.size() && library.materials.size() < count; ++m) {
            Material variant = base.materials[m];
            variant.name.push_back('~');
            variant.name.append(std::to_string(k));
            const auto factor = variantFactor(m, k);
            for (std::size_t c = 0; c < 3; ++c) variant.tint[c] = std::max(0.0f, variant.tint[c] * factor[c]);
            variants[m].push_back(static_cast<std::uint32_t>(library.materials.size()));
            library.materials.push_back(std::move(variant));
        }
    }
    for (Style& style : library.styles) {
        for (auto& choices : style.categories) {
            std::vector<WeightedMaterial> spread;
            for (const WeightedMaterial& choice : choices) {
                const auto& copies = variants[choice.material];
                const double share = choice.probability / static_cast<double>(copies.size() + 1);
                spread.push_back({choice.material, share});
                for (const std::uint32_t copy : copies) spread.push_back({copy, share});
            }
            choices = std::move(spread);
        }
    }
    return library;
}

}  // namespace cw::materials
