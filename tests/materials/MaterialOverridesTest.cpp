#include <cw/materials/MaterialOverrides.h>

#include <gtest/gtest.h>

#include "MaterialTestFiles.h"
#include "TestData.h"
#include "ThrownError.h"

namespace cw::materials {
namespace {

using cw::test::thrownMessage;

class MaterialOverridesFiles : public ::testing::Test {
protected:
    void SetUp() override { m_file = cw::test::scratchDirectory("MaterialOverrides") / "overrides.json"; }
    MaterialOverrides load(std::string_view json) {
        test::writeText(m_file, json);
        return MaterialOverrides::load(m_file, m_library);
    }
    std::string error(std::string_view json) {
        return thrownMessage([&] { load(json); });
    }
    std::int32_t material(const char* name) const { return std::int32_t(*m_library.findMaterial(name)); }

    MaterialLibrary m_library = builtInMaterialLibrary();
    std::filesystem::path m_file;
};

/// A building id whose drawn style is not `style`.
std::string idNotOfStyle(const MaterialLibrary& library, std::uint32_t style) {
    for (int i = 0;; ++i) {
        std::string id = "osm:w" + std::to_string(i);
        if (drawBuildingMaterials(library, buildingSeed(id)).style != style) return id;
    }
}

TEST_F(MaterialOverridesFiles, NoOverrideIsTheDraw) {
    const MaterialOverrides none;
    EXPECT_EQ(none.size(), 0u);
    const BuildingMaterials drawn = none.materialsFor(m_library, "osm:w1", "x");
    const BuildingMaterials expected = drawBuildingMaterials(m_library, buildingSeed("osm:w1"));
    EXPECT_EQ(drawn.style, expected.style);
    EXPECT_EQ(drawn.material, expected.material);
}

TEST_F(MaterialOverridesFiles, StyleByIdAndCategoryByName) {
    const std::uint32_t modern = *m_library.findStyle("modern");
    const std::string id = idNotOfStyle(m_library, modern);
    const MaterialOverrides overrides = load(R"({"buildings": [
        {"id": ")" + id + R"(", "style": "modern"},
        {"name": "Frauenkirche", "materials": {"wall": "brick_dark", "roof": "roof_tiles"}}]})");
    EXPECT_EQ(overrides.size(), 2u);

    const BuildingMaterials byId = overrides.materialsFor(m_library, id, "");
    EXPECT_EQ(byId.style, modern);
    const auto& walls = m_library.styles[modern].categories[std::size_t(Category::Wall)];
    const bool fromModern = std::any_of(walls.begin(), walls.end(), [&](const WeightedMaterial& m) {
        return std::int32_t(m.material) == byId.material[std::size_t(Category::Wall)];
    });
    EXPECT_TRUE(fromModern);
    EXPECT_EQ(byId.material[std::size_t(Category::Door)], material("door_glass"));

    const BuildingMaterials byName = overrides.materialsFor(m_library, "osm:r77", "Frauenkirche");
    const BuildingMaterials drawn = drawBuildingMaterials(m_library, buildingSeed("osm:r77"));
    EXPECT_EQ(byName.style, drawn.style);
    EXPECT_EQ(byName.material[std::size_t(Category::Wall)], material("brick_dark"));
    EXPECT_EQ(byName.material[std::size_t(Category::Roof)], material("roof_tiles"));
    EXPECT_EQ(byName.material[std::size_t(Category::Door)], drawn.material[std::size_t(Category::Door)]);

    const BuildingMaterials other = overrides.materialsFor(m_library, "osm:r77", "Dom");
    EXPECT_EQ(other.material, drawn.material);
}

TEST_F(MaterialOverridesFiles, StyleAndMaterialTogetherAndIdBeforeName) {
    const MaterialOverrides overrides = load(R"({"buildings": [
        {"name": "Rathaus", "style": "wooden"},
        {"id": "osm:w5", "style": "brick", "materials": {"roof": "roof_tiles_dark"}}]})");
    const BuildingMaterials both = overrides.materialsFor(m_library, "osm:w5", "Rathaus");
    EXPECT_EQ(both.style, *m_library.findStyle("brick"));
    EXPECT_EQ(both.material[std::size_t(Category::Roof)], material("roof_tiles_dark"));
    EXPECT_EQ(overrides.materialsFor(m_library, "osm:w6", "Rathaus").style, *m_library.findStyle("wooden"));
}

TEST_F(MaterialOverridesFiles, MalformedEntriesNameFileAndEntry) {
    const std::string f = m_file.string() + ": ";
    EXPECT_EQ(error(R"({"buildings": [ )"), f + "not JSON (syntax error at byte 17)");
    EXPECT_EQ(error(R"({"building": []})"), f + "missing \"buildings\" array");
    EXPECT_EQ(error(R"({"buildings": [{"style": "brick"}]})"), f + "buildings[0]: neither id nor name");
    EXPECT_EQ(error(R"({"buildings": [{"id": "a"}, {"id": "b", "style": "gothic"}]})"), f + "buildings[1] 'b': unknown style 'gothic'");
    EXPECT_EQ(error(R"({"buildings": [{"name": "Dom", "materials": {"wall": "marble"}}]})"),
              f + "buildings[0] 'Dom': wall: unknown material 'marble'");
    EXPECT_EQ(error(R"({"buildings": [{"name": "Dom", "materials": {"roof": "brick_red"}}]})"),
              f + "buildings[0] 'Dom': roof: material 'brick_red' is a wall, not a roof");
    EXPECT_EQ(error(R"({"buildings": [{"name": "Dom", "materials": {"walls": "brick_red"}}]})"),
              f + "buildings[0] 'Dom': unknown category 'walls'");
    EXPECT_EQ(error(R"({"buildings": [{"id": "a", "colour": "red"}]})"), f + "buildings[0] 'a': unknown key 'colour'");
    EXPECT_EQ(error(R"({"buildings": [{"id": "a"}, {"id": "a"}]})"), f + "buildings[1] 'a': duplicate id (also buildings[0])");
    EXPECT_EQ(error(R"({"buildings": [{"id": 5}]})"), f + "buildings[0]: id must be a non-empty string");
}

}  // namespace
}  // namespace cw::materials
