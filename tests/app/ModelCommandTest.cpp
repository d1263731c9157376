// `citywall model solve` as a user runs it: a synthetic gable house's project file, solved into a
// GLB with the right bounding box and a report with the recovered numbers.

#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include <cw/tracking/CameraModel.h>

#include "../photomodel/SyntheticLandmark.h"
#include "CitywallRunner.h"
#include "TestData.h"

namespace cw::test {
namespace {

TEST(ModelCommand, AProjectBecomesAGlbWithTheRightSizeAndAReport) {
    const fs::path scratch = scratchDirectory("ModelCommand");
    const SyntheticScene scene = gableHouse();
    tracking::writeCameraJson(scratch / "camera.json", syntheticCamera());
    std::ofstream(scratch / "PROJECT.json") << projectJson(perturbedStart(scene, 31));
    const RunResult result = runCitywall("model solve " + quoted((scratch / "PROJECT.json").string()) + " -o " +
                                             quoted((scratch / "house.glb").string()) + " --report " + quoted((scratch / "r.json").string()),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("body.height_m"), std::string::npos) << result.output;

    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string error, warning;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, (scratch / "house.glb").string())) << error;
    ASSERT_EQ(model.meshes.size(), 2u);  // body and roof
    glm::dvec3 low(1e9), high(-1e9);
    for (const tinygltf::Mesh& mesh : model.meshes) {
        const tinygltf::Accessor& position = model.accessors[static_cast<std::size_t>(mesh.primitives[0].attributes.at("POSITION"))];
        for (int c = 0; c < 3; ++c) {
            low[c] = std::min(low[c], position.minValues[static_cast<std::size_t>(c)]);
            high[c] = std::max(high[c], position.maxValues[static_cast<std::size_t>(c)]);
        }
    }
    // glTF is y-up: city (x, y, z) is glTF (x, z, -y). The house: 20 x 12, 15 + 5 m high.
    EXPECT_NEAR(low.x, -10.0, 0.05);
    EXPECT_NEAR(high.x, 10.0, 0.05);
    EXPECT_NEAR(low.y, 0.0, 1e-6);
    EXPECT_NEAR(high.y, 20.0, 0.1);
    EXPECT_NEAR(low.z, -6.0, 0.03);
    EXPECT_NEAR(high.z, 6.0, 0.03);

    const nlohmann::json report = readJson(scratch / "r.json");
    EXPECT_LT(report["edge_rms_px"].get<double>(), 0.7);
    EXPECT_TRUE(report["distrusted_edges"].empty());
    ASSERT_EQ(report["photos"].size(), scene.cameras.size());
    const auto& p0 = report["photos"][0]["position_m"];
    EXPECT_LT(glm::length(glm::dvec3(p0[0], p0[1], p0[2]) - scene.cameras[0].centre_m), 0.02);
    for (const auto& parameter : report["parameters"]) {
        if (parameter["name"] == "body.height_m") {
            EXPECT_NEAR(parameter["value_m"].get<double>(), 15.0, 0.075);
            EXPECT_GT(parameter["stddev_m"].get<double>(), 0.0);
        }
        if (parameter["name"] == "body.width_m") {
            EXPECT_TRUE(parameter["fixed"].get<bool>());
        }
    }
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

TEST(ModelCommand, AnUnsolvableProjectIsOneLineAndWritesNothing) {
    const fs::path scratch = scratchDirectory("ModelCommand.Bad");
    tracking::writeCameraJson(scratch / "camera.json", syntheticCamera());
    Project project = perturbedStart(gableHouse(), 32);
    project.fixed.clear();
    std::ofstream(scratch / "PROJECT.json") << projectJson(project);
    const RunResult result = runCitywall("model solve " + quoted((scratch / "PROJECT.json").string()) + " -o " +
                                             quoted((scratch / "house.glb").string()),
                                         scratch);
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_NE(result.output.find("PROJECT.json: nothing fixes the scale"), std::string::npos) << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
    EXPECT_FALSE(fs::exists(scratch / "house.glb"));
}

}  // namespace
}  // namespace cw::test
