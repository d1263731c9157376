// `citywall model solve` as a user runs it: a synthetic gable house's project file, solved into a
// GLB with the right bounding box and a report with the recovered numbers; and with rendered
// photos, textured and placed in a city through a CAD manifest, in every LOA.

#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include <set>

#include <nlohmann/json.hpp>

#include <cw/photomodel/ProjectWriter.h>
#include <cw/render/ImageFile.h>
#include <cw/scene/SceneFile.h>
#include <cw/tracking/CameraModel.h>

#include "../photomodel/RenderedPhotos.h"
#include "../photomodel/SyntheticLandmark.h"
#include "CitywallRunner.h"
#include "TestData.h"

namespace cw::test {
namespace {

TEST(ModelCommand, AProjectBecomesAGlbWithTheRightSizeAndAReport) {
    const fs::path scratch = scratchDirectory("ModelCommand");
    const SyntheticScene scene = gableHouse();
    tracking::writeCameraJson(scratch / "camera.json", syntheticCamera());
    std::ofstream(scratch / "PROJECT.json") << photomodel::projectJson(perturbedStart(scene, 31));
    const RunResult result = runCitywall("model solve " + quoted((scratch / "PROJECT.json").string()) + " -o " +
                                             quoted((scratch / "house.glb").string()) + " --untextured --report " +
                                             quoted((scratch / "r.json").string()),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("body.height_m"), std::string::npos) << result.output;

    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string error, warning;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, (scratch / "house.glb").string())) << error;
    ASSERT_EQ(model.meshes.size(), 2u);  // body and roof
    EXPECT_TRUE(model.images.empty());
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
    std::ofstream(scratch / "PROJECT.json") << photomodel::projectJson(project);
    const RunResult result = runCitywall("model solve " + quoted((scratch / "PROJECT.json").string()) + " -o " +
                                             quoted((scratch / "house.glb").string()),
                                         scratch);
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_NE(result.output.find("PROJECT.json: nothing fixes the scale"), std::string::npos) << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
    EXPECT_FALSE(fs::exists(scratch / "house.glb"));
}

// The scene's photos rendered at 0.4 of the synthetic camera (1200 x 800) into `directory` as PNG,
// with the project's edges scaled to them.
Project withRenderedPhotos(SyntheticScene& scene, Project project, const fs::path& directory) {
    const tracking::CameraIntrinsics camera = scaledCamera(0.4);
    tracking::writeCameraJson(directory / "camera.json", camera);
    const std::vector<photomodel::ModelMesh> truth = photomodel::meshModel(scene.truth, photomodel::initialParameters(scene.truth));
    for (std::size_t p = 0; p < project.photos.size(); ++p) {
        project.photos[p].intrinsics = camera;
        project.photos[p].image = project.photos[p].id + ".png";
        const textures::PhotoPixels photo = renderPhoto(truth, scene.cameras[p], camera);
        render::writeImage(directory / project.photos[p].image, render::Image{photo.width_px, photo.height_px, 4, photo.rgba});
    }
    for (photomodel::EdgeObservation& edge : project.edges)
        for (double& c : edge.segment_px) c = (c + 0.5) * 0.4 - 0.5;
    return project;
}

TEST(ModelCommand, ATexturedLandmarkIsPlacedInEveryLoaOfACityThroughTheCadManifest) {
    const fs::path scratch = scratchDirectory("ModelCommand.Textured");
    SyntheticScene scene = gableHouse();
    std::ofstream(scratch / "PROJECT.json") << photomodel::projectJson(withRenderedPhotos(scene, perturbedStart(scene, 34), scratch));
    const RunResult solved = runCitywall("model solve " + quoted((scratch / "PROJECT.json").string()) + " -o " +
                                             quoted((scratch / "house.glb").string()) + " --report " + quoted((scratch / "r.json").string()),
                                         scratch);
    ASSERT_EQ(solved.exitCode, 0) << solved.output;
    EXPECT_NE(solved.output.find("texture atlas"), std::string::npos) << solved.output;

    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string error, warning;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, (scratch / "house.glb").string())) << error;
    ASSERT_EQ(model.images.size(), 1u);
    EXPECT_GT(model.images[0].width, 256);
    for (const tinygltf::Mesh& mesh : model.meshes) {
        ASSERT_TRUE(mesh.primitives[0].attributes.count("TEXCOORD_0")) << mesh.name;
        const tinygltf::Material& material = model.materials.at(static_cast<std::size_t>(mesh.primitives[0].material));
        EXPECT_EQ(material.pbrMetallicRoughness.baseColorTexture.index, 0) << mesh.name;
    }
    const nlohmann::json report = readJson(scratch / "r.json");
    ASSERT_TRUE(report.contains("texturing"));
    EXPECT_EQ(report["texturing"]["photos"].size(), 6u);
    EXPECT_GT(report["texturing"]["blocks"][1]["seen"].get<double>(), 0.95);

    // Placed 40 m east and 25 m north, turned 30 degrees, in a city of nothing else.
    const nlohmann::json manifest = {
        {"crs", "local"}, {"models", {{{"file", "house.glb"}, {"position", {40.0, 25.0, 0.0}}, {"rotation_deg", 30.0}, {"name", "House"}}}}};
    std::ofstream(scratch / "landmarks.json") << manifest.dump(2);
    const RunResult baked = runCitywall("preprocess " + quoted(scratch / "landmarks.json") + " -q -o " + quoted(scratch / "city.cwscene") +
                                            " --texture-size 128",
                                        scratch);
    ASSERT_EQ(baked.exitCode, 0) << baked.output;
    const cw::scene::SceneFile file = cw::scene::SceneFile::open(scratch / "city.cwscene");
    ASSERT_EQ(file.cadModels().size(), 1u);
    std::uint32_t shownIn = 0;
    glm::dvec2 low(1e9), high(-1e9);
    std::set<std::uint32_t> materials;
    const auto vertices = file.vertices();
    const auto indices = file.indices();
    for (const auto& mesh : file.meshes()) {
        if (mesh.cadModel != 0) continue;
        shownIn |= mesh.loaMask;
        for (std::uint32_t i = mesh.firstIndex; i < mesh.firstIndex + mesh.indexCount; ++i) {
            const cw::scene::SceneVertex& v = vertices[indices[i]];
            low = glm::min(low, glm::dvec2(v.position_m[0], v.position_m[1]));
            high = glm::max(high, glm::dvec2(v.position_m[0], v.position_m[1]));
            EXPECT_EQ(cw::scene::surfaceKind(v.surface), cw::scene::SurfaceKind::Textured);
            materials.insert(v.surface & 0xffffffu);
        }
    }
    for (const cw::scene::SceneLoa& loa : file.loas()) EXPECT_NE(shownIn & (1u << loa.level), 0u) << "LOA " << loa.level;
    // The 20 x 12 m footprint turned by 30 degrees about its centre at (40, 25).
    const double halfX = 10.0 * std::cos(0.5236) + 6.0 * std::sin(0.5236), halfY = 10.0 * std::sin(0.5236) + 6.0 * std::cos(0.5236);
    EXPECT_NEAR(low.x, 40.0 - halfX, 0.15);
    EXPECT_NEAR(high.x, 40.0 + halfX, 0.15);
    EXPECT_NEAR(low.y, 25.0 - halfY, 0.15);
    EXPECT_NEAR(high.y, 25.0 + halfY, 0.15);
    // Its material is the atlas: a layer of the photos' colours, not one flat colour.
    ASSERT_EQ(materials.size(), 1u);
    const auto& entry = file.materials()[*materials.begin()];
    const std::uint32_t layerBytes = file.textures().layerSize * file.textures().layerSize * 4;
    ASSERT_GE(entry.albedoLayer, 0);
    const auto layer = file.albedoTexels().subspan(std::size_t(entry.albedoLayer) * layerBytes, layerBytes);
    std::set<std::uint32_t> colours;
    for (std::size_t p = 0; p < layer.size(); p += 4) colours.insert(layer[p] | layer[p + 1] << 8 | layer[p + 2] << 16);
    EXPECT_GT(colours.size(), 500u);
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

}  // namespace
}  // namespace cw::test
