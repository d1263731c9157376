#pragma once
/// \file
/// Which materials a building gets (seed 001 §3): level 1 draws one style per building, level 2 one
/// material per category for the whole building. Deterministic bit for bit on every machine and standard
/// library: the generator is our own (splitmix64), never std::hash or a std distribution.
///
///     const auto drawn = cw::materials::drawBuildingMaterials(library, cw::materials::buildingSeed("osm:w123"));
///     if (drawn.material[std::size_t(Category::Roof)] >= 0) ...

#include <array>
#include <cstdint>
#include <string_view>

#include <cw/materials/Category.h>
#include <cw/materials/MaterialLibrary.h>

namespace cw::materials {

/// What one building was given: a style and, per Category, a material index (into
/// MaterialLibrary::materials).
struct BuildingMaterials {
    std::uint32_t style = 0;
    /// -1: the style has no material of that category.
    std::array<std::int32_t, kCategoryCount> material{-1, -1, -1, -1, -1, -1};
};

/// A stable 64-bit seed from a building's id (e.g. "osm:w123"): FNV-1a over its bytes, then the
/// splitmix64 finalizer; the same on every machine and run.
std::uint64_t buildingSeed(std::string_view buildingId) noexcept;

/// Draws the style by the styles' relative probabilities, then one material per category by that style's
/// weights, from a splitmix64 generator seeded by `seed`. `library` must hold at least one style with
/// probability > 0 (every loaded or built-in library does).
BuildingMaterials drawBuildingMaterials(const MaterialLibrary& library, std::uint64_t seed);

}  // namespace cw::materials
