// The library used without --materials: only generated maps, so a fresh checkout renders plausible
// facades with no texture files at all. Variants are tints of the same maps, so they cost no layers.

#include <cw/materials/MaterialLibrary.h>

#include <cw/core/Contract.h>

#include "detail/Patterns.h"

namespace cw::materials {
namespace {

struct MaterialSpec {
    const char* name;
    const char* pattern;
    std::array<float, 3> tint;
};

constexpr MaterialSpec kMaterials[] = {
    {"brick_red", "brick", {1.0f, 1.0f, 1.0f}},
    {"brick_dark", "brick", {0.72f, 0.64f, 0.62f}},
    {"plaster_white", "plaster", {1.0f, 1.0f, 1.0f}},
    {"plaster_yellow", "plaster", {1.0f, 0.9f, 0.66f}},
    {"plaster_pink", "plaster", {1.0f, 0.82f, 0.78f}},
    {"plaster_grey", "plaster", {0.8f, 0.82f, 0.84f}},
    {"concrete", "concrete", {1.0f, 1.0f, 1.0f}},
    {"concrete_light", "concrete", {1.12f, 1.1f, 1.06f}},
    {"wood_siding_white", "wood_siding", {1.0f, 1.0f, 1.0f}},
    {"wood_siding_red", "wood_siding", {0.66f, 0.24f, 0.18f}},
    {"wood_siding_blue", "wood_siding", {0.6f, 0.68f, 0.78f}},
    {"roof_tiles", "roof_tiles", {1.0f, 1.0f, 1.0f}},
    {"roof_tiles_dark", "roof_tiles", {0.5f, 0.52f, 0.56f}},
    {"window_casement", "window_casement", {1.0f, 1.0f, 1.0f}},
    {"window_sash", "window_sash", {1.0f, 1.0f, 1.0f}},
    {"window_modern", "window_modern", {1.0f, 1.0f, 1.0f}},
    {"shop_window", "shop_window", {1.0f, 1.0f, 1.0f}},
    {"ground_casement", "ground_casement", {1.0f, 1.0f, 1.0f}},
    {"door_wood", "door_wood", {1.0f, 1.0f, 1.0f}},
    {"door_glass", "door_glass", {1.0f, 1.0f, 1.0f}},
    {"glass_curtain", "glass_curtain", {1.0f, 1.0f, 1.0f}},
};

// Modern flat roofs reuse the concrete maps as a roof material (a material's category is fixed).
constexpr MaterialSpec kRoofConcrete{"roof_concrete", "concrete", {0.85f, 0.85f, 0.85f}};

struct Choice {
    Category category;
    const char* material;
    double weight;
};

struct StyleSpec {
    const char* name;
    double probability;
    std::vector<Choice> choices;
};

std::vector<StyleSpec> styleSpecs() {
    using C = Category;
    return {
        {"brick", 0.3, {{C::Wall, "brick_red", 0.7}, {C::Wall, "brick_dark", 0.3},
                        {C::UpperWindow, "window_sash", 0.5}, {C::UpperWindow, "window_casement", 0.5},
                        {C::GroundWindow, "ground_casement", 0.6}, {C::GroundWindow, "shop_window", 0.4},
                        {C::Door, "door_wood", 1.0},
                        {C::Roof, "roof_tiles", 0.7}, {C::Roof, "roof_tiles_dark", 0.3}}},
        {"plaster", 0.35, {{C::Wall, "plaster_white", 0.4}, {C::Wall, "plaster_yellow", 0.3},
                           {C::Wall, "plaster_pink", 0.15}, {C::Wall, "plaster_grey", 0.15},
                           {C::UpperWindow, "window_casement", 0.6}, {C::UpperWindow, "window_sash", 0.4},
                           {C::GroundWindow, "shop_window", 0.5}, {C::GroundWindow, "ground_casement", 0.5},
                           {C::Door, "door_wood", 0.7}, {C::Door, "door_glass", 0.3},
                           {C::Roof, "roof_tiles", 0.6}, {C::Roof, "roof_tiles_dark", 0.4}}},
        {"modern", 0.25, {{C::Wall, "concrete", 0.6}, {C::Wall, "concrete_light", 0.4},
                          {C::UpperWindow, "window_modern", 1.0}, {C::GroundWindow, "shop_window", 1.0},
                          {C::Door, "door_glass", 1.0}, {C::Roof, "roof_concrete", 1.0},
                          {C::Glass, "glass_curtain", 1.0}}},
        {"wooden", 0.1, {{C::Wall, "wood_siding_white", 0.5}, {C::Wall, "wood_siding_red", 0.3},
                         {C::Wall, "wood_siding_blue", 0.2},
                         {C::UpperWindow, "window_casement", 1.0}, {C::GroundWindow, "ground_casement", 1.0},
                         {C::Door, "door_wood", 1.0},
                         {C::Roof, "roof_tiles", 0.5}, {C::Roof, "roof_tiles_dark", 0.5}}},
    };
}

Material builtInMaterial(const MaterialSpec& spec, Category category) {
    const auto map = detail::parseBuiltInMap(std::string("builtin:") + spec.pattern);
    CW_ASSERT(map.has_value(), "materials::builtInMaterialLibrary(): unknown pattern");
    Material material;
    material.name = spec.name;
    material.category = category;
    material.albedo = std::string("builtin:") + spec.pattern;
    material.normal = material.albedo + "_n";
    material.orm = material.albedo + "_orm";
    material.size_m = map->pattern->size_m;
    material.tint = spec.tint;
    return material;
}

}  // namespace

MaterialLibrary builtInMaterialLibrary() {
    MaterialLibrary library;
    library.source = "built-in";
    for (const MaterialSpec& spec : kMaterials) {
        const auto map = detail::parseBuiltInMap(std::string("builtin:") + spec.pattern);
        CW_ASSERT(map.has_value(), "materials::builtInMaterialLibrary(): unknown pattern");
        library.materials.push_back(builtInMaterial(spec, map->pattern->category));
    }
    library.materials.push_back(builtInMaterial(kRoofConcrete, Category::Roof));
    for (const StyleSpec& spec : styleSpecs()) {
        Style style;
        style.name = spec.name;
        style.probability = spec.probability;
        for (const Choice& choice : spec.choices) {
            const auto index = library.findMaterial(choice.material);
            CW_ASSERT(index.has_value(), "materials::builtInMaterialLibrary(): unknown material in a style");
            style.categories[static_cast<std::size_t>(choice.category)].push_back({*index, choice.weight});
        }
        library.styles.push_back(std::move(style));
    }
    return library;
}

}  // namespace cw::materials
