#include <cw/materials/MaterialMaps.h>
#include <cw/materials/TextureBake.h>

#include <algorithm>
#include <memory>
#include <set>

#include <gtest/gtest.h>

#include "MaterialTestFiles.h"
#include "TestData.h"
#include "ThrownError.h"

namespace cw::materials {
namespace {

using cw::test::thrownMessage;

TEST(TextureBake, RefusesLayerSizesThatAreNoPowerOfTwoIn16To2048) {
    const MaterialLibrary library = builtInMaterialLibrary();
    EXPECT_EQ(thrownMessage([&] { bakeTextures(library, 500); }), "built-in: texture layer size 500 is not a power of two in 16..2048");
    EXPECT_EQ(thrownMessage([&] { bakeTextures(library, 8); }), "built-in: texture layer size 8 is not a power of two in 16..2048");
    EXPECT_EQ(thrownMessage([&] { bakeTextures(library, 4096); }), "built-in: texture layer size 4096 is not a power of two in 16..2048");
}

TEST(TextureBake, AMissingFileFailsNamingIt) {
    MaterialLibrary library = builtInMaterialLibrary();
    library.materials[3].normal = "/nonexistent/n.png";
    EXPECT_TRUE(thrownMessage([&] { bakeTextures(library, 16); }).starts_with("/nonexistent/n.png: cannot read image"));
}

TEST(TextureBake, EmptyMapsHaveNoLayer) {
    MaterialLibrary library = builtInMaterialLibrary();
    library.materials[0].normal.clear();
    library.materials[0].orm.clear();
    const BakedTextures baked = bakeTextures(library, 16);
    EXPECT_EQ(baked.materials[0].normal, -1);
    EXPECT_EQ(baked.materials[0].orm, -1);
    EXPECT_GE(baked.materials[0].albedo, 0);
    // The layer of a map is its pixels: baking one material's maps alone gives the same bytes.
    const std::size_t bytes = 16 * 16 * 4;
    const Image direct = loadMap(library.materials[5].albedo, 16);
    const auto layer = std::size_t(baked.materials[5].albedo);
    EXPECT_TRUE(std::equal(direct.rgba.begin(), direct.rgba.end(), baked.albedo.begin() + std::ptrdiff_t(layer * bytes)));
}

TEST(TextureBake, AMapUsedInTwoArraysIsInBoth) {
    MaterialLibrary library;
    library.materials = {{"odd", Category::Wall, "builtin:brick", "builtin:brick", "builtin:brick_orm", {1, 1}, {1, 1, 1}, nullptr}};
    const BakedTextures baked = bakeTextures(library, 32);
    ASSERT_EQ(baked.normalLayers(), 1u);
    EXPECT_EQ(baked.normal, baked.albedo);
    EXPECT_EQ(baked.orm, loadMap("builtin:brick_orm", 32).rgba);
}

TEST(TextureBake, ImagesInMemoryGetOneLayerEach) {
    // CAD materials carry decoded textures; materials sharing one image share its layer.
    auto ramp = std::make_shared<Image>();
    ramp->width = 8;
    ramp->height = 4;
    for (std::uint32_t i = 0; i < 8 * 4; ++i) ramp->rgba.insert(ramp->rgba.end(), {std::uint8_t(i * 8), 40, 80, 255});
    auto white = std::make_shared<Image>();
    white->width = white->height = 1;
    white->rgba = {255, 255, 255, 255};
    MaterialLibrary library = builtInMaterialLibrary();
    const std::size_t first = library.materials.size();
    for (const auto& image : {ramp, white, ramp}) {
        Material material;
        material.name = "cad:" + std::to_string(library.materials.size());
        material.albedo = "in memory";   // only names it
        material.albedoImage = image;
        library.materials.push_back(material);
    }
    const BakedTextures plain = bakeTextures(builtInMaterialLibrary(), 16);
    const BakedTextures baked = bakeTextures(library, 16);
    EXPECT_EQ(baked.albedoLayers(), plain.albedoLayers() + 2);
    EXPECT_EQ(baked.materials[first].albedo, baked.materials[first + 2].albedo);
    EXPECT_NE(baked.materials[first].albedo, baked.materials[first + 1].albedo);
    const std::size_t bytes = 16 * 16 * 4;
    const Image expected = resizeImage(*ramp, 16, "ramp");
    const auto layer = std::size_t(baked.materials[first].albedo);
    EXPECT_TRUE(std::equal(expected.rgba.begin(), expected.rgba.end(), baked.albedo.begin() + std::ptrdiff_t(layer * bytes)));
    const auto whiteLayer = std::size_t(baked.materials[first + 1].albedo);
    EXPECT_EQ(baked.albedo[whiteLayer * bytes + 5], 255);
}

TEST(TextureBake, TintedVariantsCostNoLayers) {
    const MaterialLibrary base = builtInMaterialLibrary();
    const MaterialLibrary many = withTintedVariants(base, 400);
    ASSERT_GE(many.materials.size(), 400u);
    ASSERT_EQ(many.styles.size(), base.styles.size());
    std::set<std::string> names;
    for (const Material& material : many.materials) EXPECT_TRUE(names.insert(material.name).second) << material.name;
    EXPECT_TRUE(many.findMaterial("brick_red~1"));
    EXPECT_NE(many.materials[*many.findMaterial("brick_red~1")].tint, base.materials[*base.findMaterial("brick_red")].tint);
    for (std::size_t s = 0; s < base.styles.size(); ++s) {
        EXPECT_EQ(many.styles[s].probability, base.styles[s].probability);
        for (std::size_t c = 0; c < kCategoryCount; ++c) {
            double baseTotal = 0.0, manyTotal = 0.0;
            for (const auto& choice : base.styles[s].categories[c]) baseTotal += choice.probability;
            for (const auto& choice : many.styles[s].categories[c]) {
                manyTotal += choice.probability;
                EXPECT_EQ(many.materials[choice.material].category, Category(c));
            }
            EXPECT_NEAR(manyTotal, baseTotal, 1e-9);
            EXPECT_GE(many.styles[s].categories[c].size(), base.styles[s].categories[c].size());
        }
    }
    const BakedTextures baseBaked = bakeTextures(base, 64), manyBaked = bakeTextures(many, 64);
    EXPECT_LE(manyBaked.albedoLayers(), baseBaked.albedoLayers());
    EXPECT_LE(manyBaked.normalLayers(), baseBaked.normalLayers());
    EXPECT_LE(manyBaked.ormLayers(), baseBaked.ormLayers());
    EXPECT_EQ(manyBaked.materials.size(), many.materials.size());
    EXPECT_EQ(withTintedVariants(base, 3).materials.size(), base.materials.size());
}

// How long this takes is `citywall bench preprocess`'s bake stage; a test decides by results only.
TEST(TextureBake, BuiltInLibraryAt512HasTheLayersOfEverySize) {
    const MaterialLibrary library = builtInMaterialLibrary();
    const BakedTextures small = bakeTextures(library, 64);
    const BakedTextures baked = bakeTextures(library, 512);
    std::printf("bakeTextures(builtInMaterialLibrary(), 512): %u+%u+%u layers\n", baked.albedoLayers(), baked.normalLayers(),
                baked.ormLayers());
    EXPECT_EQ(baked.layerSize, 512u);
    EXPECT_GT(baked.albedoLayers(), 0u);
    EXPECT_EQ(baked.albedoLayers(), small.albedoLayers());
    EXPECT_EQ(baked.normalLayers(), small.normalLayers());
    EXPECT_EQ(baked.ormLayers(), small.ormLayers());
    EXPECT_EQ(baked.albedo.size(), std::size_t{512} * 512 * 4 * baked.albedoLayers());
    ASSERT_EQ(baked.materials.size(), library.materials.size());
    for (std::size_t m = 0; m < baked.materials.size(); ++m) {
        EXPECT_EQ(baked.materials[m].albedo, small.materials[m].albedo) << library.materials[m].name;
        EXPECT_LT(baked.materials[m].albedo, static_cast<std::int32_t>(baked.albedoLayers())) << library.materials[m].name;
    }
}

/// The CC0 textures in shared/data/textures (SOURCES.md "textures/"), sizes from OSM2World's style.
TEST(TextureBake, RealTexturesLoadAndShareLayers) {
    CW_REQUIRE_TEST_DATA(textures, "textures/Bricks008/Bricks008_Color.jpg");
    const auto root = textures.parent_path().parent_path();
    const auto folder = cw::test::scratchDirectory("RealTextures");
    const auto set = [&](const char* name, const char* category, const char* ext, double w, double h) {
        const std::string base = (root / name / name).string();
        return std::string(R"({"name": ")") + name + R"(", "category": ")" + category + R"(", "albedo": ")" + base + "_Color." + ext +
               R"(", "normal": ")" + base + "_Normal." + ext + R"(", "orm": ")" + base + "_ORM." + ext + R"(", "size_m": [)" +
               std::to_string(w) + ", " + std::to_string(h) + "]}";
    };
    const std::string doors = (root / "doors").string();
    const std::string json = R"({"materials": [)" + set("Plaster002", "wall", "jpg", 2.5, 2.5) + ", " +
                             set("Bricks008", "wall", "jpg", 2.0, 2.0) + ", " + set("WoodSiding008", "wall", "jpg", 3.2, 1.6) + ", " +
                             set("Concrete034", "wall", "jpg", 1.2, 0.6) + ", " + set("RoofingTiles010", "roof", "jpg", 2.4, 2.4) +
                             ", " + set("Facade005", "glass", "jpg", 2.25, 3.0) + ", " + set("Windows", "upper_window", "png", 2.5, 2.5) +
                             ", " + set("Window", "ground_window", "png", 1.5, 1.5) + R"(,
        {"name": "plaster_yellow", "category": "wall", "albedo": ")" + (root / "Plaster002/Plaster002_Color.jpg").string() +
                             R"(", "size_m": [2.5, 2.5], "tint": [1.0, 0.9, 0.6]},
        {"name": "door", "category": "door", "albedo": ")" + doors + R"(/DE19F1FreisingDoor00005_small.png", "size_m": [0.8, 2.1]},
        {"name": "garage", "category": "door", "albedo": ")" + doors + R"(/DE20F1GarageDoor00001.jpg", "size_m": [2.5, 2.125]}],
      "styles": [{"name": "old", "probability": 0.6, "categories": {"wall": [{"material": "Plaster002", "probability": 2}, {"material": "plaster_yellow", "probability": 1}, {"material": "Bricks008", "probability": 1}],
                   "upper_window": ["Windows"], "ground_window": ["Window"], "door": ["door"], "roof": ["RoofingTiles010"]}},
                 {"name": "new", "probability": 0.4, "categories": {"wall": ["Concrete034", "WoodSiding008"], "glass": ["Facade005"],
                   "upper_window": ["Windows"], "ground_window": ["Window"], "door": ["garage"], "roof": ["RoofingTiles010"]}}]})";
    test::writeText(folder / "library.json", json);
    const MaterialLibrary library = loadMaterialLibrary(folder);
    ASSERT_EQ(library.materials.size(), 11u);
    EXPECT_EQ(library.materials[*library.findMaterial("Concrete034")].size_m, (std::array<float, 2>{1.2f, 0.6f}));
    const BakedTextures baked = bakeTextures(library, 256);
    EXPECT_EQ(baked.albedoLayers(), 10u);   // plaster_yellow shares Plaster002's albedo
    EXPECT_EQ(baked.normalLayers(), 8u);
    EXPECT_EQ(baked.ormLayers(), 8u);
    const auto plaster = *library.findMaterial("Plaster002"), yellow = *library.findMaterial("plaster_yellow");
    EXPECT_EQ(baked.materials[plaster].albedo, baked.materials[yellow].albedo);
    EXPECT_EQ(baked.materials[yellow].normal, -1);
    // Real pixels arrived: the brick albedo is neither empty nor flat.
    const std::size_t bytes = 256 * 256 * 4, layer = std::size_t(baked.materials[*library.findMaterial("Bricks008")].albedo);
    std::set<std::uint8_t> reds;
    for (std::size_t i = 0; i < bytes; i += 4) reds.insert(baked.albedo[layer * bytes + i]);
    EXPECT_GT(reds.size(), 50u);
}

}  // namespace
}  // namespace cw::materials
