#pragma once
// The procedural maps behind "builtin:<pattern>" names: each pattern is a function of the position in
// its tile that returns colour, mask, height, occlusion, roughness and metalness; generating it at a size
// samples that function per pixel and derives the normal map from the height field.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include <cw/materials/Category.h>
#include <cw/materials/Image.h>

namespace cw::materials::detail {

/// What a pattern says about one point of its tile.
struct Sample {
    std::array<float, 3> colour{0.5f, 0.5f, 0.5f};   // sRGB, 0..1
    float alpha = 1.0f;                                // 0: the wall shows through (windows, doors)
    float height_m = 0.0f;                             // relief, metres; only differences matter
    float occlusion = 1.0f, roughness = 0.8f, metalness = 0.0f;
};

/// One built-in pattern. `sample(u, v)` takes tile coordinates in [0, 1) (u right, v down) and must be
/// periodic in both, so that the maps tile.
struct Pattern {
    std::string_view name;
    Category category;
    std::array<float, 2> size_m;   // real size of one repeat
    Sample (*sample)(float u, float v);
};

/// Every built-in pattern (walls and roofs in Patterns.cpp, windows, doors and glass in Openings.cpp).
std::span<const Pattern> builtInPatterns() noexcept;
std::span<const Pattern> wallPatterns() noexcept;
std::span<const Pattern> openingPatterns() noexcept;

enum class MapKind : std::uint8_t { Albedo, Normal, Orm };

/// "builtin:brick" -> (brick, Albedo), "builtin:brick_n" -> Normal, "builtin:brick_orm" -> Orm; nullopt
/// for anything else (not "builtin:", or no such pattern).
struct BuiltInMap {
    const Pattern* pattern;
    MapKind kind;
};
std::optional<BuiltInMap> parseBuiltInMap(std::string_view map) noexcept;

/// All three maps of a pattern at size x size.
struct PatternMaps {
    Image albedo, normal, orm;
};
PatternMaps generatePattern(const Pattern& pattern, std::uint32_t size);

/// The same maps written straight into `size * size * 4` bytes each (a texture array layer); a null
/// destination is not written. Saves allocating, zero-filling and copying three images per pattern,
/// which took a third of the bake's time.
void generatePatternInto(const Pattern& pattern, std::uint32_t size, std::uint8_t* albedo, std::uint8_t* normal,
                         std::uint8_t* orm);

}  // namespace cw::materials::detail
