#include <cw/materials/FacadeDraw.h>

#include <map>

#include <gtest/gtest.h>

namespace cw::materials {
namespace {

TEST(FacadeDraw, BuildingSeedIsStable) {
    // Fixed values: a change here reshuffles every city already baked.
    // (FNV-1a 64 then the splitmix64 finalizer, computed independently.)
    EXPECT_EQ(buildingSeed(""), 0xf52a15e9a9b5e89bULL);
    EXPECT_EQ(buildingSeed("osm:w123"), 0x8cf16ad6a0240df5ULL);
    EXPECT_NE(buildingSeed("osm:w123"), buildingSeed("osm:w124"));
}

TEST(FacadeDraw, SameSeedSameMaterials) {
    const MaterialLibrary library = builtInMaterialLibrary();
    for (int i = 0; i < 100; ++i) {
        const std::uint64_t seed = buildingSeed("osm:w" + std::to_string(i));
        const BuildingMaterials a = drawBuildingMaterials(library, seed), b = drawBuildingMaterials(library, seed);
        EXPECT_EQ(a.style, b.style);
        EXPECT_EQ(a.material, b.material);
    }
}

TEST(FacadeDraw, SharesFollowTheProbabilities) {
    const MaterialLibrary library = builtInMaterialLibrary();
    constexpr int kBuildings = 10000;
    std::vector<int> styleCount(library.styles.size(), 0);
    // [style][category][material] -> count
    std::map<std::tuple<std::uint32_t, std::size_t, std::int32_t>, int> materialCount;
    for (int i = 0; i < kBuildings; ++i) {
        const BuildingMaterials drawn = drawBuildingMaterials(library, buildingSeed("osm:w" + std::to_string(i)));
        ASSERT_LT(drawn.style, library.styles.size());
        ++styleCount[drawn.style];
        for (std::size_t category = 0; category < kCategoryCount; ++category) {
            const auto& choices = library.styles[drawn.style].categories[category];
            if (choices.empty()) {
                EXPECT_EQ(drawn.material[category], -1);
                continue;
            }
            ++materialCount[{drawn.style, category, drawn.material[category]}];
        }
    }
    double totalProbability = 0.0;
    for (const Style& style : library.styles) totalProbability += style.probability;
    for (std::size_t s = 0; s < library.styles.size(); ++s) {
        const Style& style = library.styles[s];
        EXPECT_NEAR(double(styleCount[s]) / kBuildings, style.probability / totalProbability, 0.03) << style.name;
        for (std::size_t category = 0; category < kCategoryCount; ++category) {
            double weights = 0.0;
            for (const WeightedMaterial& choice : style.categories[category]) weights += choice.probability;
            for (const WeightedMaterial& choice : style.categories[category]) {
                const int count = materialCount[{std::uint32_t(s), category, std::int32_t(choice.material)}];
                EXPECT_NEAR(double(count) / styleCount[s], choice.probability / weights, 0.03)
                    << style.name << " " << categoryName(Category(category)) << " " << library.materials[choice.material].name;
            }
        }
    }
}

TEST(FacadeDraw, DrawsOnlyWhatTheStyleAllows) {
    MaterialLibrary library;
    library.materials = {{"w", Category::Wall, "builtin:brick", "", "", {1, 1}, {1, 1, 1}, nullptr},
                         {"r", Category::Roof, "builtin:roof_tiles", "", "", {1, 1}, {1, 1, 1}, nullptr}};
    Style never;
    never.name = "never";
    never.probability = 0.0;
    Style only;
    only.name = "only";
    only.categories[std::size_t(Category::Wall)] = {{0, 0.0}, {0, 2.0}};
    library.styles = {never, only};
    for (int i = 0; i < 200; ++i) {
        const BuildingMaterials drawn = drawBuildingMaterials(library, buildingSeed(std::to_string(i)));
        EXPECT_EQ(drawn.style, 1u);
        EXPECT_EQ(drawn.material, (std::array<std::int32_t, kCategoryCount>{0, -1, -1, -1, -1, -1}));
    }
}

}  // namespace
}  // namespace cw::materials
