// End to end: the citywall executable as a user runs it, on the embedded city and on real data.

#include <cw/materials/MaterialLibrary.h>
#include <cw/scene/SceneFile.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CitywallRunner.h"
#include "TestData.h"

namespace {

namespace fs = std::filesystem;
using namespace cw::test;

// The JSON chunk of a glTF binary (glTF 2.0 section 4.4: a 12-byte header, then the JSON chunk).
nlohmann::json glbJson(const fs::path& file) {
    std::ifstream stream(file, std::ios::binary);
    std::uint32_t header[5] = {};
    stream.read(reinterpret_cast<char*>(header), sizeof header);
    if (!stream || header[0] != 0x46546C67u || header[4] != 0x4E4F534Au) return {};   // "glTF", "JSON"
    std::string text(header[3], '\0');
    stream.read(text.data(), static_cast<std::streamsize>(text.size()));
    return nlohmann::json::parse(text);
}

TEST(PreprocessCommand, HelpIsAvailableForEveryCommand) {
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.Help");
    for (const char* arguments : {"--help", "preprocess --help", "bench --help", "bench preprocess --help"}) {
        const RunResult result = runCitywall(arguments, scratch);
        EXPECT_EQ(result.exitCode, 0) << arguments << "\n" << result.output;
        EXPECT_NE(result.output.find("Usage"), std::string::npos) << arguments;
    }
}

TEST(PreprocessCommand, BadMaterialLibraryIsOneLineNamingTheEntryAndWritesNothing) {
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.BadLibrary");
    fs::create_directories(scratch / "lib");
    std::ofstream(scratch / "lib" / "library.json")
        << R"({"materials": [{"name": "x", "category": "walls", "albedo": "builtin:brick", "size_m": [2, 2]}],
               "styles": [{"name": "s", "categories": {"wall": ["x"]}}]})";
    const fs::path scene = scratch / "city.cwscene";
    const RunResult result = runCitywall("preprocess synthetic:tiny -q -o " + quoted(scene) + " --materials " +
                                             quoted(scratch / "lib") + " --report " + quoted(scratch / "report.json"),
                                         scratch);
    EXPECT_NE(result.exitCode, 0);
    EXPECT_NE(result.output.find("library.json: materials[0] 'x': unknown category 'walls'"), std::string::npos)
        << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
    EXPECT_FALSE(fs::exists(scene));
    EXPECT_FALSE(fs::exists(scratch / "report.json"));
}

TEST(PreprocessCommand, BadSalienceWeightsAreOneLineAndWriteNothing) {
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.BadSalience");
    std::ofstream(scratch / "weights.json") << R"({"tags": [{"tag": "wikidata", "weight": -3}]})";
    const fs::path scene = scratch / "city.cwscene";
    const RunResult result = runCitywall("preprocess synthetic:tiny -q -o " + quoted(scene) + " --salience " +
                                             quoted(scratch / "weights.json") + " --report " + quoted(scratch / "report.json"),
                                         scratch);
    EXPECT_NE(result.exitCode, 0);
    EXPECT_NE(result.output.find("weights.json: tags[0].weight must be a finite number >= 0"), std::string::npos)
        << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
    EXPECT_FALSE(fs::exists(scene));
    EXPECT_FALSE(fs::exists(scratch / "report.json"));
}

TEST(PreprocessCommand, SalienceWeightsFileDecidesTheLandmarksAndBakesAgain) {
    // A file that weighs only a name: every dynamic landmark is there for its name alone.
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.SalienceFile");
    std::ofstream(scratch / "weights.json") << R"({"visual": {"height": 0, "size": 0}, "local_margin": 0,
        "structural": {"square": 0, "major_junction": 0, "vista": 0}, "tags": [{"tag": "name", "weight": 10}]})";
    const fs::path scene = scratch / "city.cwscene";
    const auto run = [&](const std::string& salience, const fs::path& report) {
        return runCitywall("preprocess synthetic:tiny -q -o " + quoted(scene) + " --salience " + salience +
                               " --report " + quoted(report),
                           scratch);
    };
    ASSERT_EQ(run("height", scratch / "height.json").exitCode, 0);
    const std::string heightKey(openScene(scene).inputKey());
    const RunResult weighted = run(quoted(scratch / "weights.json"), scratch / "weighted.json");
    ASSERT_EQ(weighted.exitCode, 0) << weighted.output;
    EXPECT_NE(openScene(scene).inputKey(), heightKey) << "a new criterion bakes the scene again";
    const auto height = readJson(scratch / "height.json");
    const auto byName = readJson(scratch / "weighted.json");
    EXPECT_EQ(height["salience"], "height");
    EXPECT_EQ(byName["salience"], (scratch / "weights.json").string());
    ASSERT_FALSE(byName["dynamic_landmarks"].empty());
    for (const auto& landmark : byName["dynamic_landmarks"]) {
        EXPECT_EQ(landmark["reasons"], nlohmann::json::array({"name"})) << landmark.dump();
        EXPECT_EQ(landmark["salience"], 10.0);
        EXPECT_FALSE(landmark["name"].get<std::string>().empty());
    }
    for (const auto& landmark : height["dynamic_landmarks"])
        EXPECT_EQ(landmark["salience"], landmark["height"]) << "the paper's criterion: the height";
}

TEST(PreprocessCommand, MaterialOverridesGiveBuildingsTheirStyle) {
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.Overrides");
    const fs::path plain = scratch / "plain.json", overridden = scratch / "overridden.json";
    ASSERT_EQ(runCitywall("preprocess synthetic:tiny -q -o " + quoted(scratch / "a.cwscene") + " --report " + quoted(plain),
                          scratch).exitCode, 0);
    const auto buildings = readJson(plain)["buildings"].get<std::size_t>();
    ASSERT_LT(readJson(plain)["materials"]["per_style"]["wooden"].get<std::size_t>(), buildings);
    // Every building by its id: all of them wooden.
    std::ofstream overrides(scratch / "overrides.json");
    overrides << R"({"buildings": [)";
    for (std::size_t b = 1; b <= buildings; ++b) {
        overrides << (b > 1 ? ", " : "") << R"({"id": "synthetic:b)" << b << R"(", "style": "wooden"})";
    }
    overrides << "]}";
    overrides.close();
    const RunResult result = runCitywall("preprocess synthetic:tiny -q -o " + quoted(scratch / "b.cwscene") +
                                             " --material-overrides " + quoted(scratch / "overrides.json") +
                                             " --report " + quoted(overridden),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const auto after = readJson(overridden)["materials"]["per_style"];
    EXPECT_EQ(after["wooden"].get<std::size_t>(), buildings) << after.dump();
    EXPECT_EQ(after["brick"].get<std::size_t>(), 0u);
}

TEST(PreprocessCommand, SyntheticCityEndToEndWithEveryOutput) {
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.Synthetic");
    const fs::path scene = scratch / "city.cwscene";
    const RunResult result =
        runCitywall("preprocess synthetic:tiny -o " + quoted(scene) + " --report " + quoted(scratch / "report.json") +
                        " --geojson " + quoted(scratch / "geojson") + " --glb " + quoted(scratch / "city.glb") +
                        " --preview " + quoted(scratch / "preview") + " --preview-size 512",
                    scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;

    const auto report = readJson(scratch / "report.json");
    for (const char* key : {"buildings", "roads", "warnings", "loas", "hierarchy", "dynamic_landmarks",
                            "seconds_total", "peak_rss_mb"}) {
        EXPECT_TRUE(report.contains(key)) << key;
    }
    EXPECT_GT(report["buildings"].get<int>(), 100);
    ASSERT_EQ(report["loas"].size(), 4u);
    for (const auto& loa : report["loas"]) {
        for (const char* key : {"level", "streets", "cells", "blocks", "landmarks", "slivers_removed", "coverage"}) {
            EXPECT_TRUE(loa.contains(key)) << key;
        }
        for (const char* key : {"arrangement", "point_in_polygon", "buffering", "boolean_ops", "total"}) {
            EXPECT_TRUE(loa["seconds"].contains(key)) << key;
        }
    }
    EXPECT_LE(report["dynamic_landmarks"].size(), 10u);
    // Why each is a landmark, and where the heights came from (the synthetic city's are measured).
    EXPECT_EQ(report["salience"], "default");
    EXPECT_EQ(report["heights"]["measured"].get<int>(), report["buildings"].get<int>());
    ASSERT_FALSE(report["dynamic_landmarks"].empty());
    for (const auto& landmark : report["dynamic_landmarks"]) {
        EXPECT_GT(landmark["salience"].get<double>(), 0.0);
        ASSERT_FALSE(landmark["reasons"].empty()) << landmark.dump();
        EXPECT_EQ(landmark["height_source"], "measured");
    }
    EXPECT_EQ(report["dynamic_landmarks"][0]["name"], "Fernsehturm");
    EXPECT_EQ(report["dynamic_landmarks"][0]["reasons"][0], "height 250 m");
    ASSERT_EQ(report["hierarchy_spread"].size(), report["hierarchy"].size());
    for (std::size_t level = 1; level < report["hierarchy"].size(); ++level)
        EXPECT_GT(report["hierarchy_spread"][level]["reduction"].get<double>(), 1.0);

    const auto file = openScene(scene);
    EXPECT_EQ(file.loas().size(), 5u);  // LOA 0 and the four generalized ones
    EXPECT_EQ(file.loas()[0].level, 0u);
    EXPECT_EQ(file.facades().size(), report["buildings"].get<std::size_t>());
    EXPECT_EQ(file.materials().size(), report["materials"]["count"].get<std::size_t>());
    EXPECT_GT(file.textures().albedoLayers, 0u);
    // Walls are opaque: their whole tile; windows are fetched only around their opening.
    for (const cw::scene::SceneMaterial& material : file.materials()) {
        const float* box = material.openingBox;
        if (material.category == cw::scene::SceneMaterialCategory::Wall) {
            EXPECT_EQ(box[0], 0.0f);
            EXPECT_EQ(box[3], 1.0f);
        } else if (material.category == cw::scene::SceneMaterialCategory::UpperWindow) {
            EXPECT_GT(box[0], 0.05f);
            EXPECT_LT(box[2], 0.95f);
            EXPECT_LT(box[0], box[2]);
            EXPECT_LT(box[1], box[3]);
        }
    }
    EXPECT_FALSE(file.vertices().empty());
    EXPECT_FALSE(file.meshes().empty());
    EXPECT_EQ(file.crs(), "EPSG:32633");
    for (int level = 1; level <= 4; ++level) {
        EXPECT_TRUE(fs::exists(scratch / "geojson" / ("loa" + std::to_string(level) + ".geojson"))) << level;
        EXPECT_TRUE(fs::exists(scratch / "preview" / ("loa" + std::to_string(level) + ".png"))) << level;
    }
    EXPECT_TRUE(fs::exists(scratch / "city.glb"));
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());

    // LOA 0 keeps its look in the exports: textured buildings in the GLB, styles and materials of the
    // (built-in) library in the GeoJSON.
    const auto gltf = glbJson(scratch / "city.glb");
    ASSERT_TRUE(gltf.contains("scenes")) << "not a GLB";
    const auto& roots = gltf["scenes"][0]["nodes"];
    ASSERT_EQ(roots.size(), 5u);
    EXPECT_EQ(gltf["nodes"][roots[0].get<std::size_t>()]["name"], "LOA0");
    EXPECT_EQ(gltf["nodes"][roots[1].get<std::size_t>()]["name"], "LOA1");
    std::size_t texturedMaterials = 0;
    for (const auto& material : gltf["materials"]) {
        if (material["pbrMetallicRoughness"].contains("baseColorTexture")) ++texturedMaterials;
    }
    EXPECT_GT(texturedMaterials, 4u);
    for (const auto& image : gltf["images"]) {
        EXPECT_EQ(image["mimeType"], "image/png");
        EXPECT_TRUE(image.contains("bufferView"));
    }
    std::size_t geojsonLandmarks = 0;
    const auto loa1 = readJson(scratch / "geojson" / "loa1.geojson");
    for (const auto& feature : loa1["features"]) {
        if (feature["properties"]["kind"] != "landmark") continue;
        ++geojsonLandmarks;
        EXPECT_GT(feature["properties"]["salience"].get<double>(), 0.0);
        EXPECT_FALSE(feature["properties"]["reasons"].empty());
    }
    EXPECT_GT(geojsonLandmarks, 0u);
    const cw::materials::MaterialLibrary library = cw::materials::builtInMaterialLibrary();
    const auto loa0 = readJson(scratch / "geojson" / "loa0.geojson");
    EXPECT_EQ(loa0["features"].size(), report["buildings"].get<std::size_t>());
    for (const auto& feature : loa0["features"]) {
        ASSERT_TRUE(library.findStyle(feature["properties"]["style"].get<std::string>()).has_value());
        ASSERT_FALSE(feature["properties"]["materials"].empty());
        for (const auto& [category, name] : feature["properties"]["materials"].items()) {
            ASSERT_TRUE(library.findMaterial(name.get<std::string>()).has_value()) << category << " " << name;
        }
    }
}

TEST(PreprocessCommand, UnchangedInputsReuseTheSceneUnlessForced) {
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.Reuse");
    const fs::path scene = scratch / "city.cwscene";
    const fs::path report = scratch / "report.json";
    const std::string arguments = "preprocess synthetic:tiny -o " + quoted(scene) + " --report " + quoted(report);
    ASSERT_EQ(runCitywall(arguments, scratch).exitCode, 0);
    const auto firstWrite = fs::last_write_time(scene);
    const int buildings = readJson(report)["buildings"].get<int>();

    const RunResult again = runCitywall(arguments, scratch);
    ASSERT_EQ(again.exitCode, 0) << again.output;
    EXPECT_NE(again.output.find("up to date"), std::string::npos) << again.output;
    EXPECT_EQ(fs::last_write_time(scene), firstWrite);
    EXPECT_EQ(readJson(report)["buildings"].get<int>(), buildings);  // the report still describes the scene

    // A requested output that is missing is made again, so the scene is rebuilt with it.
    fs::remove(report);
    const RunResult missingReport = runCitywall(arguments, scratch);
    ASSERT_EQ(missingReport.exitCode, 0) << missingReport.output;
    EXPECT_EQ(missingReport.output.find("up to date"), std::string::npos);
    EXPECT_EQ(readJson(report)["buildings"].get<int>(), buildings);

    const RunResult otherOptions = runCitywall(arguments + " --k 1.5", scratch);
    ASSERT_EQ(otherOptions.exitCode, 0) << otherOptions.output;
    EXPECT_EQ(otherOptions.output.find("up to date"), std::string::npos);

    const RunResult forced = runCitywall(arguments + " --k 1.5 --force", scratch);
    ASSERT_EQ(forced.exitCode, 0) << forced.output;
    EXPECT_EQ(forced.output.find("up to date"), std::string::npos);
}

TEST(PreprocessCommand, BadInputFailsWithOneLineNamingTheFileAndWritesNothing) {
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.BadInput");
    std::ofstream(scratch / "garbage.osm.pbf") << "this is not a protocol buffer";
    std::ofstream(scratch / "broken.osm") << "<?xml version='1.0'?><osm><node id='1' lat='1' lon=";
    std::ofstream(scratch / "empty.osm") << "<?xml version='1.0'?><osm version='0.6'></osm>";
    std::ofstream(scratch / "city.unknown") << "what is this";
    for (const std::string input : {"garbage.osm.pbf", "broken.osm", "empty.osm", "city.unknown", "missing.osm.pbf"}) {
        const fs::path scene = scratch / (input + ".cwscene");
        const RunResult result = runCitywall("preprocess " + quoted(scratch / input) + " -o " + quoted(scene) +
                                                 " --report " + quoted(scratch / (input + ".json")),
                                             scratch);
        EXPECT_NE(result.exitCode, 0) << input;
        EXPECT_NE(result.output.find(input), std::string::npos) << input << ": " << result.output;
        EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << input << ": " << result.output;
        EXPECT_FALSE(fs::exists(scene)) << input;
        EXPECT_FALSE(fs::exists(scratch / (input + ".json"))) << input;
    }
    const RunResult unknownSynthetic = runCitywall("preprocess synthetic:atlantis -o " + quoted(scratch / "a.cwscene"), scratch);
    EXPECT_NE(unknownSynthetic.exitCode, 0);
    EXPECT_NE(unknownSynthetic.output.find("atlantis"), std::string::npos) << unknownSynthetic.output;
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

// Every OSM extract and CityGML file of ../shared/data/SOURCES.md, end to end.
class RealDataPreprocess : public testing::TestWithParam<const char*> {};

TEST_P(RealDataPreprocess, ProducesAValidSceneAndReport) {
    CW_REQUIRE_TEST_DATA(input, GetParam());
    const std::string name = fs::path(GetParam()).filename().string();
    const fs::path scratch = cw::test::scratchDirectory("RealDataPreprocess." + name);
    const fs::path scene = scratch / "city.cwscene";
    const RunResult result = runCitywall("preprocess " + quoted(input) + " -o " + quoted(scene) + " --report " +
                                             quoted(scratch / "report.json") + " --geojson " + quoted(scratch / "geojson"),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const auto report = readJson(scratch / "report.json");
    EXPECT_GT(report["buildings"].get<int>(), 0);
    ASSERT_GE(report["loas"].size(), 1u);
    const auto file = openScene(scene);
    EXPECT_EQ(file.loas().size(), report["loas"].size() + 1);  // and LOA 0
    EXPECT_FALSE(file.meshes().empty());
    EXPECT_TRUE(fs::exists(scratch / "geojson" / "loa1.geojson"));
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealDataPreprocess,
                         testing::Values("osm/monaco.osm.pbf", "osm/london_city.osm.pbf", "osm/munich_centre.osm.pbf",
                                         "osm/nyc_west_village.osm.pbf", "osm/helsinki_centre.osm.pbf",
                                         "citygml/berlin_lod2_3910_5820.gml", "citygml/berlin_lod2_3900_5820.gml",
                                         "citygml/berlin_moabit_1bldg_lod2.gml",
                                         "citygml/bavaria_lod2_1bldg_DEBY_LOD2_5744682.gml"),
                         [](const testing::TestParamInfo<const char*>& info) {
                             std::string name = fs::path(info.param).stem().stem().string();
                             for (char& c : name) {
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             }
                             return name;
                         });

TEST(PreprocessCommand, OsmAndCadManifestMerge) {
    CW_REQUIRE_TEST_DATA(osm, "osm/monaco.osm.pbf");
    CW_REQUIRE_TEST_DATA(turret, "models/raylib_medieval/turret.obj");
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.Merge");
    // The turret stands on the Place du Casino, given in longitude/latitude.
    nlohmann::json manifest = {
        {"crs", "EPSG:4326"},
        {"models", {{{"file", turret.string()}, {"position", {7.4284, 43.7395, 0.0}}, {"scale", 3.0}, {"up", "y"},
                     {"name", "Turret"}}}}};
    std::ofstream(scratch / "landmarks.json") << manifest.dump(2);
    const fs::path scene = scratch / "city.cwscene";
    const RunResult result = runCitywall("preprocess " + quoted(osm) + " " + quoted(scratch / "landmarks.json") +
                                             " -o " + quoted(scene) + " --report " + quoted(scratch / "report.json"),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_EQ(readJson(scratch / "report.json")["cad_models"].get<int>(), 1);
    const auto file = openScene(scene);
    ASSERT_EQ(file.cadModels().size(), 1u);
    EXPECT_TRUE(fs::equivalent(fs::path(file.cadModelPath(file.cadModels()[0])), turret));
    bool cadMeshShown = false;
    for (const auto& mesh : file.meshes()) cadMeshShown |= mesh.cadModel == 0 && mesh.loaMask != 0;
    EXPECT_TRUE(cadMeshShown);
}

// The vertices of CAD model `model`'s meshes, and the scene materials its Textured surfaces use.
struct CadSurfaces {
    std::size_t vertices = 0, textured = 0;
    std::set<std::uint32_t> materials;
};

CadSurfaces cadSurfaces(const cw::scene::SceneFile& file, std::int32_t model) {
    CadSurfaces result;
    const auto indices = file.indices();
    const auto vertices = file.vertices();
    for (const auto& mesh : file.meshes()) {
        if (mesh.cadModel != model) continue;
        for (std::uint32_t i = mesh.firstIndex; i < mesh.firstIndex + mesh.indexCount; ++i) {
            const auto& vertex = vertices[indices[i]];
            ++result.vertices;
            if (cw::scene::surfaceKind(vertex.surface) != cw::scene::SurfaceKind::Textured) continue;
            ++result.textured;
            result.materials.insert(vertex.surface & 0xffffffu);
        }
    }
    return result;
}

TEST(PreprocessCommand, CadModelsAreDrawnWithTheirOwnTextures) {
    CW_REQUIRE_TEST_DATA(models, "models");
    CW_REQUIRE_TEST_DATA(box, "models/assimp/BoxTextured.glb");
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.CadTextures");
    // An OBJ whose material names a texture that is not there, and a model assimp cannot read.
    std::ofstream(scratch / "tri.mtl") << "newmtl red\nKd 0.8 0.1 0.1\nmap_Kd no_such_texture.png\n";
    std::ofstream(scratch / "tri.obj") << "mtllib tri.mtl\nv 0 0 0\nv 4 0 0\nv 0 0 4\nv 4 0 4\nv 2 3 2\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                           "usemtl red\nf 1/1 3/3 2/2\nf 2/2 3/3 4/2\nf 1/1 2/2 5/3\nf 2/2 4/2 5/3\nf 4/2 3/3 5/3\nf 3/3 1/1 5/3\n";
    const nlohmann::json manifest = {
        {"crs", "local"},
        {"models",
         {{{"file", box.string()}, {"position", {0, 0, 0}}, {"scale", 10.0}, {"name", "Box"}},
          {{"file", (models / "raylib_medieval/castle.obj").string()}, {"position", {120, 0, 0}},
           {"texture", (models / "raylib_medieval/castle_diffuse.png").string()}, {"name", "Castle"}},
          {{"file", (models / "assimp/test1.3ds").string()}, {"position", {-120, 0, 0}}, {"up", "z"}},
          {{"file", "tri.obj"}, {"position", {0, 120, 0}}}}}};
    std::ofstream(scratch / "landmarks.json") << manifest.dump(2);
    const fs::path scene = scratch / "city.cwscene";
    const RunResult result = runCitywall("preprocess " + quoted(scratch / "landmarks.json") + " -q -o " + quoted(scene) +
                                             " --texture-size 64 --report " + quoted(scratch / "report.json"),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const auto report = readJson(scratch / "report.json");
    EXPECT_EQ(report["cad_models"].get<int>(), 4);
    EXPECT_EQ(report["warnings"]["by_reason"]["CAD texture not found"].get<int>(), 1) << report["warnings"].dump();
    const auto file = openScene(scene);
    ASSERT_EQ(file.cadModels().size(), 4u);
    const auto materials = file.materials();
    const std::uint32_t layerBytes = file.textures().layerSize * file.textures().layerSize * 4;
    for (std::int32_t model = 0; model < 4; ++model) {
        const CadSurfaces surfaces = cadSurfaces(file, model);
        EXPECT_GT(surfaces.vertices, 0u) << model;
        EXPECT_EQ(surfaces.textured, surfaces.vertices) << "model " << model << ": every vertex is the model's own";
        for (std::uint32_t material : surfaces.materials) {
            ASSERT_LT(material, materials.size());
            const auto& entry = materials[material];
            ASSERT_GE(entry.albedoLayer, 0);
            ASSERT_LE(std::size_t(entry.albedoLayer + 1) * layerBytes, file.albedoTexels().size());
            EXPECT_FLOAT_EQ(entry.size_m[0], 1.0f);
        }
    }
    // The box's embedded image (the Cesium logo on a light ground) is in its layer: not one flat colour.
    const CadSurfaces box0 = cadSurfaces(file, 0);
    ASSERT_EQ(box0.materials.size(), 1u);
    const auto layer = file.albedoTexels().subspan(std::size_t(materials[*box0.materials.begin()].albedoLayer) * layerBytes, layerBytes);
    std::set<std::uint32_t> colours;
    for (std::size_t p = 0; p < layer.size(); p += 4) colours.insert(layer[p] | layer[p + 1] << 8 | layer[p + 2] << 16);
    EXPECT_GT(colours.size(), 16u);
    // The missing texture: the OBJ's red diffuse colour tints a white layer.
    const CadSurfaces tri = cadSurfaces(file, 3);
    ASSERT_EQ(tri.materials.size(), 1u);
    const auto& red = materials[*tri.materials.begin()];
    EXPECT_FLOAT_EQ(red.tint[0], 0.8f);
    EXPECT_FLOAT_EQ(red.tint[1], 0.1f);
    EXPECT_EQ(file.albedoTexels()[std::size_t(red.albedoLayer) * layerBytes], 255);
    // The castle and test1.3ds found their textures: layers that are not white.
    for (std::int32_t model : {1, 2}) {
        const CadSurfaces surfaces = cadSurfaces(file, model);
        bool coloured = false;
        for (std::uint32_t material : surfaces.materials) {
            const auto texels = file.albedoTexels().subspan(std::size_t(materials[material].albedoLayer) * layerBytes, layerBytes);
            coloured |= std::any_of(texels.begin(), texels.end(), [](std::uint8_t v) { return v < 200; });
        }
        EXPECT_TRUE(coloured) << "model " << model;
    }
}

TEST(PreprocessCommand, ACadModelThatCannotBeReadIsOneLineNamingIt) {
    // Its footprint comes from the model, so there is no prism to keep: import refuses it.
    const fs::path scratch = cw::test::scratchDirectory("PreprocessCommand.CadUnreadable");
    std::ofstream(scratch / "broken.glb") << "glTF but not really";
    std::ofstream(scratch / "landmarks.json") << R"({"models": [{"file": "broken.glb"}]})";
    const RunResult result = runCitywall("preprocess " + quoted(scratch / "landmarks.json") + " -q -o " +
                                             quoted(scratch / "city.cwscene"),
                                         scratch);
    EXPECT_NE(result.exitCode, 0);
    EXPECT_NE(result.output.find("broken.glb"), std::string::npos) << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
    EXPECT_FALSE(fs::exists(scratch / "city.cwscene"));
}

}  // namespace
