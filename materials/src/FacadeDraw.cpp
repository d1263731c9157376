#include <cw/materials/FacadeDraw.h>

#include <algorithm>

#include <cw/core/Contract.h>

#include "detail/Draw.h"

namespace cw::materials {
namespace {

constexpr std::uint64_t splitmixFinalize(std::uint64_t z) noexcept {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// splitmix64: tiny, full period, and the same bits everywhere (std engines are, std distributions
/// are not, and we only need a handful of numbers per building).
class SplitMix64 {
public:
    explicit SplitMix64(std::uint64_t seed) noexcept : m_state(seed) {}
    std::uint64_t next() noexcept { return splitmixFinalize(m_state += 0x9e3779b97f4a7c15ULL); }
    /// Uniform in [0, 1) from the top 53 bits: exact in a double, so no rounding differs across machines.
    double unit() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

private:
    std::uint64_t m_state;
};

/// The index whose cumulative weight first exceeds `u * total`; weights <= 0 are never chosen.
template <typename Items, typename Weight>
std::size_t pickWeighted(const Items& items, double u, Weight weight) {
    double total = 0.0;
    for (const auto& item : items) total += std::max(0.0, weight(item));
    const double target = u * total;
    double cumulative = 0.0;
    std::size_t last = 0;
    for (std::size_t i = 0; i < items.size(); ++i) {
        const double w = weight(items[i]);
        if (w <= 0.0) continue;
        cumulative += w;
        last = i;
        if (target < cumulative) return i;
    }
    return last;   // rounding at the very top of the range
}

/// The generator after the style's draw: the style takes the first number, the categories one each
/// (always, even when empty, so that editing one category never reshuffles the others).
BuildingMaterials drawCategories(const MaterialLibrary& library, std::uint32_t style, SplitMix64& random) {
    CW_ASSERT(style < library.styles.size(), "materials::drawBuildingMaterials(): style out of range");
    BuildingMaterials drawn;
    drawn.style = style;
    const Style& chosen = library.styles[style];
    for (std::size_t category = 0; category < kCategoryCount; ++category) {
        const double u = random.unit();
        const auto& choices = chosen.categories[category];
        if (choices.empty()) continue;
        const std::size_t pick = pickWeighted(choices, u, [](const WeightedMaterial& m) { return m.probability; });
        drawn.material[category] = static_cast<std::int32_t>(choices[pick].material);
    }
    return drawn;
}

}  // namespace

std::uint64_t buildingSeed(std::string_view buildingId) noexcept {
    std::uint64_t hash = 0xcbf29ce484222325ULL;   // FNV-1a 64
    for (const char c : buildingId) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 0x100000001b3ULL;
    }
    // FNV-1a alone leaves ids that differ in the last digit close in the low bits; the finalizer spreads them.
    return splitmixFinalize(hash);
}

BuildingMaterials drawBuildingMaterials(const MaterialLibrary& library, std::uint64_t seed) {
    CW_ASSERT(!library.styles.empty(), "materials::drawBuildingMaterials(): the library has no styles");
    SplitMix64 random(seed);
    const double u = random.unit();
    const auto style = static_cast<std::uint32_t>(
        pickWeighted(library.styles, u, [](const Style& s) { return s.probability; }));
    return drawCategories(library, style, random);
}

namespace detail {

BuildingMaterials drawWithStyle(const MaterialLibrary& library, std::uint32_t style, std::uint64_t seed) {
    SplitMix64 random(seed);
    random.next();   // the style's number, so the categories get the same numbers as in a plain draw
    return drawCategories(library, style, random);
}

}  // namespace detail
}  // namespace cw::materials
