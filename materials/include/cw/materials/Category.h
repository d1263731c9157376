#pragma once
/// \file
/// The six kinds of surface a facade is dressed with (seed 001 §3). A material belongs to exactly one
/// category; a style lists, per category, which materials a building of that style may get.
///
///     if (auto category = cw::materials::categoryFromName("roof")) ...;   // Category::Roof
///     cw::materials::categoryName(Category::UpperWindow);                 // "upper_window"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace cw::materials {

/// What a material covers. The values index `Style::categories` and `BuildingMaterials::material`.
enum class Category : std::uint8_t { Wall = 0, GroundWindow = 1, UpperWindow = 2, Door = 3, Roof = 4, Glass = 5 };

/// How many categories there are (the size of every per-category array).
inline constexpr std::size_t kCategoryCount = 6;

/// The name used in library.json and override files: "wall", "ground_window", "upper_window", "door",
/// "roof", "glass"; "" for a value outside the enum.
std::string_view categoryName(Category category) noexcept;

/// The category called `name` (exact, lower case), or nullopt.
std::optional<Category> categoryFromName(std::string_view name) noexcept;

}  // namespace cw::materials
