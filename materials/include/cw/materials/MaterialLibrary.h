#pragma once
/// \file
/// The material library (seed 001 §3): materials (maps, real size, tint) and styles (per category, which
/// materials with which weight), read from a folder's library.json or generated (built-in).
///
///     const auto library = options.materials ? cw::materials::loadMaterialLibrary(*options.materials)
///                                            : cw::materials::builtInMaterialLibrary();
///     const auto brick = library.findMaterial("brick_red");   // index into library.materials
///
/// library.json (paths relative to its folder, or "builtin:<pattern>"):
///
///     { "materials": [ { "name": "brick", "category": "wall", "albedo": "Bricks008/Bricks008_Color.jpg",
///                        "normal": "Bricks008/Bricks008_Normal.jpg", "orm": "Bricks008/Bricks008_ORM.jpg",
///                        "size_m": [2.0, 2.0], "tint": [1.0, 0.9, 0.9] }, ... ],
///       "styles": [ { "name": "brick", "probability": 0.4,
///                     "categories": { "wall": [ { "material": "brick", "probability": 0.7 },
///                                               { "material": "brick_dark", "probability": 0.3 } ],
///                                     "roof": [ { "material": "roof_tiles" } ] } } ] }
///
/// A category's materials are an array of {"material", "probability"} (a relative weight >= 0, 1 when
/// missing, at least one > 0); a bare name stands for weight 1. Style probabilities are relative weights too (>= 0, at least one style > 0).

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <cw/materials/Category.h>
#include <cw/materials/Image.h>

namespace cw::materials {

/// One surface: its maps and how large one repeat of them is on the building.
struct Material {
    std::string name;
    Category category = Category::Wall;
    /// Absolute file path, or "builtin:<pattern>" for a generated map (sRGB colour; alpha is the mask of
    /// windows and doors over the wall).
    std::string albedo;
    /// Tangent-space normal map, OpenGL convention (+Y up = green); empty: flat.
    std::string normal;
    /// Occlusion, roughness, metalness in R, G, B; empty: occlusion 1, roughness 0.8, metalness 0.
    std::string orm;
    /// Real size of one repeat of the maps: width (U) and height (V), metres.
    std::array<float, 2> size_m{1.0f, 1.0f};
    /// Multiplies the albedo's RGB (linear factor, applied by the renderer).
    std::array<float, 3> tint{1.0f, 1.0f, 1.0f};
    /// An albedo already in memory (a CAD model's texture, decoded): when set, baked instead of
    /// `albedo`, which then only names it. Materials sharing one image share its layer.
    std::shared_ptr<const Image> albedoImage;
};

/// One choice within a style's category: `material` indexes MaterialLibrary::materials, `probability` is a
/// relative weight among the category's choices.
struct WeightedMaterial {
    std::uint32_t material = 0;
    double probability = 1.0;
};

/// A look a whole building gets (level 1 of seed 001 §3): per category, the materials it may draw.
struct Style {
    std::string name;
    /// Relative weight among the library's styles.
    double probability = 1.0;
    /// Indexed by Category; may be empty for a category (the building has none of it).
    std::array<std::vector<WeightedMaterial>, kCategoryCount> categories;
};

/// Materials and styles. Plain data; valid as loaded (every index in range, every category list's
/// materials of that category, at least one style).
struct MaterialLibrary {
    /// The library.json path, or "built-in".
    std::string source;
    std::vector<Material> materials;
    std::vector<Style> styles;

    /// The index of the material called `name` (exact), or nullopt.
    std::optional<std::uint32_t> findMaterial(std::string_view name) const noexcept;
    /// The index of the style called `name` (exact), or nullopt.
    std::optional<std::uint32_t> findStyle(std::string_view name) const noexcept;
};

/// Reads FOLDER/library.json (format above); relative map paths become absolute paths under `folder`.
/// \throws cw::Error, one line naming the file and the entry, e.g.
/// "lib/library.json: materials[2] 'brick': unknown category 'walls'",
/// "lib/library.json: materials[0] 'x': albedo 'a.png' not found",
/// "lib/library.json: styles[1] 'modern': wall: unknown material 'glas'",
/// "lib/library.json: materials[3] 'y': size_m must be two positive numbers".
/// Also for: not JSON, no "materials" array, duplicate names, unknown keys, a negative probability or
/// weight, a category with no weight > 0, no style with probability > 0, an unknown category key, a
/// material listed in a category other than its own, no styles. Maps are checked to exist, not decoded.
MaterialLibrary loadMaterialLibrary(const std::filesystem::path& folder);

/// What loadMaterialLibrary(folder) would return if FOLDER/library.json held `text`: the same checks,
/// the same messages (naming FOLDER/library.json), map paths resolved under `folder`. For editors that
/// must refuse a change before they write it (`citywall materials set`). \throws cw::Error as above.
MaterialLibrary parseMaterialLibrary(std::string_view text, const std::filesystem::path& folder);

/// The library used without --materials: generated maps only ("builtin:<pattern>", no files): bricks,
/// plaster, concrete panels, wood siding, roof tiles, a glass curtain wall, three upper-window kinds, two
/// ground-window kinds (one shop-like) and two doors, with tinted variants sharing maps; styles "brick",
/// "plaster", "modern" and "wooden" whose probabilities add up to 1, each with a wall, upper window,
/// ground window, door and roof. The same on every call.
MaterialLibrary builtInMaterialLibrary();

}  // namespace cw::materials
