// CAD manifests: real models from shared/data/models placed by a manifest the test writes into
// its scratch directory (the models themselves are never copied).

#include "ClipperConvert.h"
#include "import/CadManifest.h"

#include <cw/generalization/import.h>

#include <TestData.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path writeManifest(const std::string& testName, const json& manifest) {
    const fs::path path = test::scratchDirectory(testName) / "landmarks.json";
    std::ofstream(path) << manifest.dump(2);
    return path;
}

CityModel importManifest(const fs::path& path) {
    const std::vector<std::string> inputs{path.string()};
    return importInputs(inputs, {});
}


Point2 bboxSize(const Ring& ring) {
    Point2 low(1e300), high(-1e300);
    for (Point2 p : ring) low = glm::min(low, p), high = glm::max(high, p);
    return high - low;
}

Point2 bboxCentre(const Ring& ring) {
    Point2 low(1e300), high(-1e300);
    for (Point2 p : ring) low = glm::min(low, p), high = glm::max(high, p);
    return 0.5 * (low + high);
}

void expectCadBuilding(const CityModel& city, std::size_t model) {
    ASSERT_LT(model, city.cadModels.size());
    const CadModel& cad = city.cadModels[model];
    ASSERT_GE(cad.building, 0);
    const Building& building = city.buildings[static_cast<std::size_t>(cad.building)];
    EXPECT_EQ(building.cadModel, static_cast<std::int32_t>(model));
    EXPECT_EQ(building.heightSource, HeightSource::CadModel);
    EXPECT_GT(area_m2(building.footprint), 0.0);
    EXPECT_TRUE(fs::path(cad.path).is_absolute());
    EXPECT_TRUE(fs::exists(cad.path));
}

TEST(CadManifestReader, PlacesRealModels) {
    CW_REQUIRE_TEST_DATA(models, "models");
    CW_REQUIRE_TEST_DATA(castle, "models/raylib_medieval/castle.obj");
    const json manifest = {
        {"crs", "local"},
        {"models",
         {
             {{"file", (models / "raylib_medieval/castle.obj").string()}, {"position", {0, 0, 0}}, {"scale", 0.5}, {"name", "Castle"}},
             {{"file", (models / "assimp/duck.dae").string()}, {"position", {100, 0, 2}}, {"scale", 10.0}},
             {{"file", (models / "assimp/BoxTextured.glb").string()}, {"position", {10, 20, 5}}, {"rotation_deg", 45.0}, {"scale", 2.0}},
             {{"file", (models / "assimp/test1.3ds").string()}, {"position", {300, 0, 0}}, {"up", "z"}},
             {{"file", (models / "assimp/HelloWorld.x3d").string()}, {"position", {-200, 50, 0}}},
         }},
    };
    const CityModel city = importManifest(writeManifest("CadManifestPlaces", manifest));
    ASSERT_EQ(city.cadModels.size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) expectCadBuilding(city, i);
    // "local": the positions are city frame metres, untouched.
    EXPECT_EQ(city.frame.origin, Point2(0.0));
    EXPECT_EQ(city.cadModels[2].position_m, glm::dvec3(10, 20, 5));

    auto buildingOf = [&](std::size_t model) -> const Building& {
        return city.buildings[static_cast<std::size_t>(city.cadModels[model].building)];
    };
    // The castle is 30.92 units high along its y axis (y up).
    EXPECT_NEAR(buildingOf(0).height_m, 30.92 * 0.5, 0.05);
    EXPECT_EQ(buildingOf(0).name, "Castle");
    EXPECT_GT(area_m2(buildingOf(0).footprint), 0.25 * 400.0);
    EXPECT_LT(area_m2(buildingOf(0).footprint), 0.25 * 42.3 * 32.7);
    EXPECT_EQ(city.cadModels[0].rotation_deg, glm::dvec3(90.0, 0.0, 0.0));  // y up turned to z up
    // The duck spans 0.0993 to 1.6397 units in y.
    EXPECT_NEAR(buildingOf(1).height_m, (1.6397 - 0.0993) * 10.0, 0.01);
    EXPECT_NEAR(buildingOf(1).baseZ_m, 2.0 + 0.993, 0.01);
    // The unit box, scaled by 2 and turned 45 degrees: a 2 x 2 m square, diamond-shaped from above.
    const Building& box = buildingOf(2);
    EXPECT_NEAR(box.height_m, 2.0, 1e-3);
    EXPECT_NEAR(box.baseZ_m, 4.0, 1e-3);
    EXPECT_NEAR(area_m2(box.footprint), 4.0, 0.02);
    EXPECT_NEAR(bboxSize(box.footprint.outer).x, 2.0 * std::numbers::sqrt2, 0.02);
    EXPECT_NEAR(glm::distance(bboxCentre(box.footprint.outer), Point2(10, 20)), 0.0, 0.01);
    EXPECT_NEAR(city.cadModels[2].rotation_deg.x, 90.0, 1e-9);
    // test1.3ds is z up: 10.42 units from -10.2303 to 0.1942.
    EXPECT_NEAR(buildingOf(3).height_m, 10.2303 + 0.1942, 0.01);
    EXPECT_EQ(city.cadModels[3].rotation_deg, glm::dvec3(0.0));
    // HelloWorld.x3d's unit sphere: a 2 m tall disc of area pi from above.
    EXPECT_NEAR(buildingOf(4).height_m, 2.0, 0.01);
    EXPECT_NEAR(area_m2(buildingOf(4).footprint), std::numbers::pi, 0.1);
}

TEST(CadManifestReader, RelativePathsAndRotationAboutZ) {
    CW_REQUIRE_TEST_DATA(castle, "models/raylib_medieval/castle.obj");
    const fs::path directory = test::scratchDirectory("CadManifestRelative");
    const std::string relative = fs::relative(castle, directory).string();
    const json manifest = {{"models",
                            {{{"file", relative}, {"position", {0, 0, 0}}},
                             {{"file", relative}, {"position", {100, 0, 0}}, {"rotation_deg", {0, 0, 90}}}}}};
    const fs::path path = directory / "landmarks.json";
    std::ofstream(path) << manifest.dump();
    const CityModel city = importManifest(path);
    ASSERT_EQ(city.buildings.size(), 2u);
    EXPECT_EQ(fs::path(city.cadModels[0].path), fs::weakly_canonical(castle));
    const Building& plain = city.buildings[0];
    const Building& turned = city.buildings[1];
    EXPECT_NEAR(area_m2(plain.footprint), area_m2(turned.footprint), 0.01 * area_m2(plain.footprint));
    // A quarter turn about z swaps the footprint's width and depth.
    EXPECT_NEAR(bboxSize(plain.footprint.outer).x, bboxSize(turned.footprint.outer).y, 0.05);
    EXPECT_NEAR(bboxSize(plain.footprint.outer).y, bboxSize(turned.footprint.outer).x, 0.05);
    EXPECT_NEAR(turned.height_m, plain.height_m, 1e-6);
}

TEST(CadManifestReader, GeographicPositionsAreProjected) {
    CW_REQUIRE_TEST_DATA(box, "models/assimp/BoxTextured.glb");
    const json manifest = {{"crs", "EPSG:4326"},
                           {"models", {{{"file", box.string()}, {"position", {13.4, 52.52, 30}}, {"scale", 10.0}}}}};
    const CityModel city = importManifest(writeManifest("CadManifestGeographic", manifest));
    EXPECT_EQ(city.frame.crs, "EPSG:32633");
    ASSERT_EQ(city.buildings.size(), 1u);
    // The model stays rigid: a 10 x 10 m square at the origin (the centre of the data).
    EXPECT_NEAR(area_m2(city.buildings[0].footprint), 100.0, 0.1);
    EXPECT_NEAR(city.cadModels[0].position_m.x, 0.0, 1.0);
    EXPECT_NEAR(city.cadModels[0].position_m.y, 0.0, 1.0);
    EXPECT_NEAR(city.frame.origin.x, 391'440.0, 20.0);
}

void expectManifestError(const std::string& testName, const json& manifest, const std::string& mentions) {
    const fs::path path = writeManifest(testName, manifest);
    try {
        importManifest(path);
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find(mentions), std::string::npos) << message;
    }
}

TEST(CadManifestReader, UnknownKeysAreErrors) {
    CW_REQUIRE_TEST_DATA(box, "models/assimp/BoxTextured.glb");
    const json badModelKey = {{"models", {{{"file", box.string()}, {"positon", {0, 0, 0}}}}}};
    expectManifestError("CadManifestBadKey", badModelKey, "positon");
    expectManifestError("CadManifestBadKey", badModelKey, "landmarks.json");
    const json badTopKey = {{"models", json::array()}, {"units", "m"}};
    expectManifestError("CadManifestBadTopKey", badTopKey, "units");
}

// Found by FuzzCadManifest: a key holding a line break (JSON "\n") broke the message in two.
TEST(CadManifestReader, ALineBreakInAKeyKeepsTheErrorOnOneLine) {
    try {
        detail::parseCadManifest(R"({"models": [], "a\nb": 1})", "landmarks.json", "/city");
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& error) {
        EXPECT_EQ(std::string(error.what()), R"(landmarks.json: unknown key "a\x0ab")");
    }
}

TEST(CadManifestReader, UnreadableModelsAreErrors) {
    const fs::path directory = test::scratchDirectory("CadManifestUnreadable");
    const fs::path garbage = directory / "broken.glb";
    std::ofstream(garbage) << "glTF but not really";
    const json manifest = {{"models", {{{"file", "broken.glb"}}}}};
    std::ofstream(directory / "landmarks.json") << manifest.dump();
    try {
        importManifest(directory / "landmarks.json");
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find("broken.glb"), std::string::npos) << error.what();
    }
    const json missing = {{"models", {{{"file", "no_such_model.obj"}}}}};
    expectManifestError("CadManifestMissingModel", missing, "no_such_model.obj");
    expectManifestError("CadManifestMalformed", json::array({1, 2}), "landmarks.json");
}

}  // namespace
}  // namespace cw::generalization
