#include <cw/materials/MaterialLibrary.h>
#include <cw/materials/MaterialMaps.h>
#include <cw/materials/TextureBake.h>

#include <cmath>
#include <numeric>
#include <set>

#include <gtest/gtest.h>

namespace cw::materials {
namespace {

TEST(BuiltInMaterialLibrary, EveryStyleHasTheFacadeCategoriesAndProbabilitiesAddUpToOne) {
    const MaterialLibrary library = builtInMaterialLibrary();
    EXPECT_EQ(library.source, "built-in");
    ASSERT_GE(library.styles.size(), 4u);
    double total = 0.0;
    std::set<std::string> names;
    for (const Material& material : library.materials) {
        EXPECT_TRUE(names.insert(material.name).second) << material.name;
        EXPECT_TRUE(material.albedo.starts_with("builtin:")) << material.name;
        EXPECT_GT(material.size_m[0], 0.0f);
        EXPECT_GT(material.size_m[1], 0.0f);
    }
    for (const Style& style : library.styles) {
        total += style.probability;
        for (const Category required : {Category::Wall, Category::UpperWindow, Category::GroundWindow, Category::Door, Category::Roof})
            EXPECT_FALSE(style.categories[std::size_t(required)].empty()) << style.name << " " << categoryName(required);
        for (std::size_t category = 0; category < kCategoryCount; ++category) {
            for (const WeightedMaterial& choice : style.categories[category]) {
                ASSERT_LT(choice.material, library.materials.size());
                EXPECT_EQ(std::size_t(library.materials[choice.material].category), category) << style.name;
                EXPECT_GT(choice.probability, 0.0);
            }
        }
    }
    EXPECT_NEAR(total, 1.0, 1e-12);
    for (const char* style : {"brick", "plaster", "modern", "wooden"}) EXPECT_TRUE(library.findStyle(style)) << style;
}

TEST(BuiltInMaterialLibrary, BakesAt256And512WithSharedLayers) {
    const MaterialLibrary library = builtInMaterialLibrary();
    for (const std::uint32_t size : {256u, 512u}) {
        const BakedTextures baked = bakeTextures(library, size);
        EXPECT_EQ(baked.layerSize, size);
        ASSERT_EQ(baked.materials.size(), library.materials.size());
        std::set<std::string> albedoMaps;
        for (const Material& material : library.materials) albedoMaps.insert(material.albedo);
        EXPECT_EQ(baked.albedoLayers(), albedoMaps.size());
        EXPECT_LT(baked.albedoLayers(), library.materials.size());   // tinted variants share maps
        EXPECT_EQ(baked.normalLayers(), baked.albedoLayers());
        EXPECT_EQ(baked.ormLayers(), baked.albedoLayers());
        EXPECT_EQ(baked.albedo.size(), std::size_t(size) * size * 4 * baked.albedoLayers());
        for (const auto& layers : baked.materials) {
            EXPECT_GE(layers.albedo, 0);
            EXPECT_GE(layers.normal, 0);
            EXPECT_GE(layers.orm, 0);
        }
        const auto brick = *library.findMaterial("brick_red"), dark = *library.findMaterial("brick_dark");
        EXPECT_EQ(baked.materials[brick].albedo, baked.materials[dark].albedo);
    }
}

/// Mean absolute difference between two lines of pixels (column or row `a` and `b`), RGBA.
double lineDifference(const Image& image, bool columns, std::uint32_t a, std::uint32_t b) {
    double sum = 0.0;
    const std::uint32_t n = columns ? image.height : image.width;
    for (std::uint32_t i = 0; i < n; ++i) {
        const std::size_t pa = columns ? std::size_t(i) * image.width + a : std::size_t(a) * image.width + i;
        const std::size_t pb = columns ? std::size_t(i) * image.width + b : std::size_t(b) * image.width + i;
        for (int c = 0; c < 4; ++c) sum += std::abs(int(image.rgba[pa * 4 + c]) - int(image.rgba[pb * 4 + c]));
    }
    return sum / (4.0 * n);
}

/// Across the seam (last line to first) the map changes no more than between typical neighbours.
void expectTiles(const Image& image, const std::string& map) {
    for (const bool columns : {true, false}) {
        const std::uint32_t n = columns ? image.width : image.height;
        double neighbours = 0.0;
        for (std::uint32_t i = 0; i + 1 < n; ++i) neighbours += lineDifference(image, columns, i, i + 1);
        neighbours /= double(n - 1);
        const double seam = lineDifference(image, columns, n - 1, 0);
        EXPECT_LE(seam, 3.0 * neighbours + 2.0) << map << (columns ? " columns" : " rows") << ": seam " << seam
                                                << ", neighbours " << neighbours;
    }
}

TEST(BuiltInMaterialLibrary, MapsTileAndAreDeterministic) {
    // At 512 px, the size the viewer uses: joints and mullions on a tile's border are then several
    // pixels wide, as they are everywhere else.
    const BakedTextures baked = bakeTextures(builtInMaterialLibrary(), 512);
    const std::size_t bytes = 512 * 512 * 4;
    const auto check = [&](const std::vector<std::uint8_t>& layers, std::uint32_t count, const char* kind) {
        for (std::uint32_t layer = 0; layer < count; ++layer) {
            Image image{512, 512, {layers.begin() + std::ptrdiff_t(layer * bytes), layers.begin() + std::ptrdiff_t((layer + 1) * bytes)}};
            expectTiles(image, std::string(kind) + " layer " + std::to_string(layer));
        }
    };
    check(baked.albedo, baked.albedoLayers(), "albedo");
    check(baked.normal, baked.normalLayers(), "normal");
    check(baked.orm, baked.ormLayers(), "orm");
    EXPECT_EQ(loadMap("builtin:brick", 64).rgba, loadMap("builtin:brick", 64).rgba);
}

TEST(BuiltInMaterialLibrary, OpeningsAreOpaqueInsideAndTransparentAround) {
    const MaterialLibrary library = builtInMaterialLibrary();
    int openings = 0;
    for (const Material& material : library.materials) {
        const Image albedo = loadMap(material.albedo, 256);
        const auto alpha = [&](std::uint32_t x, std::uint32_t y) { return albedo.rgba[(std::size_t(y) * 256 + x) * 4 + 3]; };
        const bool opening = material.category == Category::UpperWindow || material.category == Category::GroundWindow ||
                             material.category == Category::Door;
        if (!opening) {
            EXPECT_EQ(alpha(0, 0), 255) << material.name;
            EXPECT_EQ(alpha(128, 128), 255) << material.name;
            continue;
        }
        ++openings;
        for (const auto& [x, y] : {std::pair{0u, 0u}, {255u, 0u}, {0u, 255u}, {255u, 255u}, {128u, 2u}, {2u, 128u}, {128u, 254u}})
            EXPECT_EQ(alpha(x, y), 0) << material.name << " at " << x << "," << y;
        EXPECT_GT(alpha(128, 128), 0) << material.name;
        std::size_t opaque = 0;
        for (std::size_t i = 3; i < albedo.rgba.size(); i += 4) opaque += albedo.rgba[i] > 0;
        const double share = double(opaque) / (256.0 * 256.0);
        EXPECT_GT(share, 0.15) << material.name;
        EXPECT_LT(share, 0.85) << material.name;
    }
    EXPECT_GE(openings, 7);
}

TEST(BuiltInMaterialLibrary, GlassIsSmoothAndBricksAreRough) {
    const auto meanRoughness = [](const char* map) {
        const Image orm = loadMap(map, 64);
        double sum = 0.0;
        for (std::size_t i = 1; i < orm.rgba.size(); i += 4) sum += orm.rgba[i];
        return sum / (64.0 * 64.0 * 255.0);
    };
    EXPECT_GT(meanRoughness("builtin:brick_orm"), 0.8);
    EXPECT_LT(meanRoughness("builtin:glass_curtain_orm"), 0.25);
}

TEST(BuiltInMaterialLibrary, NormalMapsAreUnitVectorsFacingOut) {
    const Image normal = loadMap("builtin:roof_tiles_n", 128);
    for (std::size_t i = 0; i < normal.rgba.size(); i += 4) {
        const double x = normal.rgba[i] / 127.5 - 1.0, y = normal.rgba[i + 1] / 127.5 - 1.0, z = normal.rgba[i + 2] / 127.5 - 1.0;
        ASSERT_NEAR(std::sqrt(x * x + y * y + z * z), 1.0, 0.03);
        ASSERT_GT(z, 0.0);
    }
}

}  // namespace
}  // namespace cw::materials
