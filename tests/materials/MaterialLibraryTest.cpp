#include <cw/materials/MaterialLibrary.h>

#include <gtest/gtest.h>

#include "MaterialTestFiles.h"
#include "TestData.h"
#include "ThrownError.h"

namespace cw::materials {
namespace {

using cw::test::thrownMessage;

TEST(Category, NamesRoundTrip) {
    for (std::size_t i = 0; i < kCategoryCount; ++i) {
        const auto category = static_cast<Category>(i);
        EXPECT_EQ(categoryFromName(categoryName(category)), category);
    }
    EXPECT_EQ(categoryName(Category::GroundWindow), "ground_window");
    EXPECT_EQ(categoryFromName("walls"), std::nullopt);
}

/// A folder with a.png (grey), b.png (RGB) and library.json `json`.
class MaterialLibraryFiles : public ::testing::Test {
protected:
    void SetUp() override {
        m_folder = cw::test::scratchDirectory("MaterialLibrary") / "lib";
        test::writePng(m_folder / "a.png", 8, 8, 1, 100);
        test::writePng(m_folder / "maps/b.png", 4, 4, 3, 50);
    }
    MaterialLibrary load(std::string_view json) {
        test::writeText(m_folder / "library.json", json);
        return loadMaterialLibrary(m_folder);
    }
    std::string error(std::string_view json) {
        return thrownMessage([&] { load(json); });
    }
    std::string file() const { return (m_folder / "library.json").string(); }

    std::filesystem::path m_folder;
};

constexpr std::string_view kGood = R"({
  "materials": [
    {"name": "brick", "category": "wall", "albedo": "a.png", "normal": "maps/b.png", "size_m": [2.0, 1.5], "tint": [1, 0.5, 0.25]},
    {"name": "plaster", "category": "wall", "albedo": "builtin:plaster", "orm": "builtin:plaster_orm"},
    {"name": "tiles", "category": "roof", "albedo": "maps/b.png"}
  ],
  "styles": [
    {"name": "old", "probability": 3, "categories": {"wall": [{"material": "plaster", "probability": 0.25}, {"material": "brick", "probability": 0.75}], "roof": [{"material": "tiles"}]}},
    {"name": "plain", "categories": {"wall": ["plaster"]}}
  ]
})";

TEST_F(MaterialLibraryFiles, LoadsAGoodLibrary) {
    const MaterialLibrary library = load(kGood);
    EXPECT_EQ(library.source, file());
    ASSERT_EQ(library.materials.size(), 3u);
    const Material& brick = library.materials[0];
    EXPECT_EQ(brick.name, "brick");
    EXPECT_EQ(brick.category, Category::Wall);
    EXPECT_TRUE(std::filesystem::path(brick.albedo).is_absolute());
    EXPECT_TRUE(std::filesystem::equivalent(brick.albedo, m_folder / "a.png"));
    EXPECT_TRUE(std::filesystem::equivalent(brick.normal, m_folder / "maps/b.png"));
    EXPECT_EQ(brick.orm, "");
    EXPECT_EQ(brick.size_m, (std::array<float, 2>{2.0f, 1.5f}));
    EXPECT_EQ(brick.tint, (std::array<float, 3>{1.0f, 0.5f, 0.25f}));
    EXPECT_EQ(library.materials[1].albedo, "builtin:plaster");
    EXPECT_EQ(library.materials[1].size_m, (std::array<float, 2>{1.0f, 1.0f}));
    EXPECT_EQ(library.materials[2].category, Category::Roof);

    ASSERT_EQ(library.styles.size(), 2u);
    const Style& old = library.styles[0];
    EXPECT_EQ(old.probability, 3.0);
    const auto& walls = old.categories[std::size_t(Category::Wall)];
    ASSERT_EQ(walls.size(), 2u);
    EXPECT_EQ(walls[0].material, 1u);   // written order kept
    EXPECT_EQ(walls[0].probability, 0.25);
    EXPECT_EQ(walls[1].material, 0u);
    EXPECT_EQ(old.categories[std::size_t(Category::Roof)].size(), 1u);
    EXPECT_TRUE(old.categories[std::size_t(Category::Door)].empty());
    EXPECT_EQ(library.styles[1].probability, 1.0);

    EXPECT_EQ(library.findMaterial("tiles"), 2u);
    EXPECT_EQ(library.findMaterial("til"), std::nullopt);
    EXPECT_EQ(library.findStyle("plain"), 1u);
    EXPECT_EQ(library.findStyle("modern"), std::nullopt);
}

std::string replaced(std::string_view text, std::string_view from, std::string_view to) {
    std::string result(text);
    const auto at = result.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) result.replace(at, from.size(), to);
    return result;
}

TEST_F(MaterialLibraryFiles, MalformedMaterialsNameFileAndEntry) {
    const std::string f = file() + ": ";
    EXPECT_EQ(error(replaced(kGood, R"("category": "roof")", R"("category": "walls")")),
              f + "materials[2] 'tiles': unknown category 'walls'");
    EXPECT_EQ(error(replaced(kGood, R"("albedo": "a.png")", R"("albedo": "missing.png")")),
              f + "materials[0] 'brick': albedo 'missing.png' not found");
    EXPECT_EQ(error(replaced(kGood, R"("normal": "maps/b.png")", R"("normal": "maps")")),
              f + "materials[0] 'brick': normal 'maps' not found");
    EXPECT_EQ(error(replaced(kGood, "builtin:plaster_orm", "builtin:plastic_orm")),
              f + "materials[1] 'plaster': orm 'builtin:plastic_orm' is no built-in map");
    EXPECT_EQ(error(replaced(kGood, "[2.0, 1.5]", "[2.0, 0]")), f + "materials[0] 'brick': size_m must be two positive numbers");
    EXPECT_EQ(error(replaced(kGood, "[2.0, 1.5]", "[2.0]")), f + "materials[0] 'brick': size_m must be two positive numbers");
    EXPECT_EQ(error(replaced(kGood, "[1, 0.5, 0.25]", "[1, -0.5, 0.25]")), f + "materials[0] 'brick': tint must be three numbers >= 0");
    EXPECT_EQ(error(replaced(kGood, R"("name": "tiles")", R"("name": "brick")")),
              f + "materials[2] 'brick': duplicate name (also materials[0])");
    EXPECT_EQ(error(replaced(kGood, R"({"name": "tiles", )", "{")), f + "materials[2]: missing name");
    EXPECT_EQ(error(replaced(kGood, R"(, "albedo": "maps/b.png")", "")), f + "materials[2] 'tiles': missing albedo");
    EXPECT_EQ(error(replaced(kGood, R"("category": "roof", )", "")), f + "materials[2] 'tiles': missing category");
    EXPECT_EQ(error(replaced(kGood, R"("category": "roof")", R"("category": "roof", "colour": 1)")),
              f + "materials[2] 'tiles': unknown key 'colour'");
}

TEST_F(MaterialLibraryFiles, MalformedStylesNameFileAndEntry) {
    const std::string f = file() + ": ";
    EXPECT_EQ(error(replaced(kGood, R"({"material": "brick", "probability": 0.75})", R"({"material": "brik", "probability": 0.75})")),
              f + "styles[0] 'old': wall: unknown material 'brik'");
    EXPECT_EQ(error(replaced(kGood, R"("roof": [{"material": "tiles"}])", R"("roof": [{"material": "brick"}])")),
              f + "styles[0] 'old': roof: material 'brick' is a wall, not a roof");
    EXPECT_EQ(error(replaced(kGood, R"("roof": [{"material": "tiles"}])", R"("roofs": [{"material": "tiles"}])")),
              f + "styles[0] 'old': unknown category 'roofs'");
    EXPECT_EQ(error(replaced(kGood, R"("probability": 3)", R"("probability": -1)")),
              f + "styles[0] 'old': probability must be a number >= 0");
    EXPECT_EQ(error(replaced(kGood, R"("probability": 0.25}, {"material": "brick", "probability": 0.75})", R"("probability": 0}, {"material": "brick", "probability": 0})")),
              f + "styles[0] 'old': wall: no material has a weight > 0");
    EXPECT_EQ(error(replaced(kGood, R"("plaster", "probability": 0.25)", R"("plaster", "probability": -0.25)")),
              f + "styles[0] 'old': wall: probability of 'plaster' must be a number >= 0");
    EXPECT_EQ(error(replaced(replaced(kGood, R"("probability": 3)", R"("probability": 0)"), R"("name": "plain",)",
                             R"("name": "plain", "probability": 0,)")),
              f + "no style has a probability > 0");
    EXPECT_EQ(error(replaced(kGood, R"("name": "plain")", R"("name": "old")")), f + "styles[1] 'old': duplicate name (also styles[0])");
    EXPECT_EQ(error(replaced(kGood, R"("name": "plain", "categories": {"wall": ["plaster"]})", R"("name": "plain")")),
              f + "styles[1] 'plain': missing \"categories\" object");
}

TEST_F(MaterialLibraryFiles, MalformedFilesNameTheFile) {
    const std::string f = file() + ": ";
    EXPECT_EQ(error("{\"materials\": [ }"), f + "not JSON (syntax error at byte 17)");
    EXPECT_EQ(error("[1, 2]"), f + "not a JSON object");
    EXPECT_EQ(error(R"({"styles": []})"), f + "missing \"materials\" array");
    EXPECT_EQ(error(R"({"materials": [{"name": "x", "category": "wall", "albedo": "a.png"}]})"), f + "no styles");
    EXPECT_EQ(error(R"({"materials": [], "styles": []})"), f + "no styles");
    EXPECT_EQ(error(replaced(kGood, R"("styles": [)", R"("style": 1, "styles": [)")), f + "unknown key 'style'");
    std::filesystem::remove(m_folder / "library.json");
    EXPECT_EQ(thrownMessage([&] { loadMaterialLibrary(m_folder); }), f + "cannot open");
}

// An editor checks its change in memory: the text is judged as the file would be, maps included.
TEST_F(MaterialLibraryFiles, ParsedTextIsJudgedAsTheFileWouldBe) {
    std::filesystem::remove(m_folder / "library.json");
    const MaterialLibrary library = parseMaterialLibrary(kGood, m_folder);
    EXPECT_EQ(library.source, file());
    EXPECT_EQ(library.materials[0].albedo, (m_folder / "a.png").string());
    const std::string bad = replaced(kGood, R"("probability": 3)", R"("probability": -3)");
    EXPECT_EQ(thrownMessage([&] { parseMaterialLibrary(bad, m_folder); }), error(bad));
    EXPECT_EQ(thrownMessage([&] { parseMaterialLibrary(replaced(kGood, "a.png", "gone.png"), m_folder); }),
              file() + ": materials[0] 'brick': albedo 'gone.png' not found");
}

}  // namespace
}  // namespace cw::materials
