// The textured meshes of CAD models (cadMeshes.h): real models from shared/data/models placed by a
// manifest the test writes, and broken ones the test makes.

#include <cw/generalization/cadMeshes.h>
#include <cw/generalization/import.h>

#include <TestData.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

CityModel importModels(const std::string& testName, const json& models) {
    const fs::path path = test::scratchDirectory(testName) / "landmarks.json";
    std::ofstream(path) << json{{"crs", "local"}, {"models", models}}.dump(2);
    const std::vector<std::string> inputs{path.string()};
    return importInputs(inputs, {});
}

// Every per-vertex array is filled, every index and material in range.
void expectWellFormed(const CadMesh& cad) {
    const TriangleMesh& mesh = cad.mesh;
    ASSERT_FALSE(mesh.positions_m.empty());
    EXPECT_EQ(mesh.normals.size(), mesh.positions_m.size());
    EXPECT_EQ(mesh.uvs_m.size(), mesh.positions_m.size());
    EXPECT_EQ(mesh.materials.size(), mesh.positions_m.size());
    EXPECT_TRUE(mesh.surfaces.empty());
    EXPECT_EQ(mesh.indices.size() % 3, 0u);
    EXPECT_TRUE(std::all_of(mesh.indices.begin(), mesh.indices.end(), [&](std::uint32_t i) { return i < mesh.positions_m.size(); }));
    EXPECT_TRUE(std::all_of(mesh.materials.begin(), mesh.materials.end(), [&](std::uint32_t m) { return m < cad.materials.size(); }));
    for (const glm::vec3& normal : mesh.normals) EXPECT_NEAR(glm::length(normal), 1.0f, 1e-3f);
}

TEST(CadMeshes, TheGlbBoxIsPlacedWithItsEmbeddedTexture) {
    CW_REQUIRE_TEST_DATA(box, "models/assimp/BoxTextured.glb");
    const CityModel city = importModels("CadMeshes.Box", {{{"file", box.string()}, {"position", {10, 20, 5}}, {"scale", 2.0}}});
    std::vector<Warning> warnings;
    const std::optional<CadMesh> cad = loadCadMesh(city.cadModels.at(0), warnings);
    ASSERT_TRUE(cad);
    EXPECT_TRUE(warnings.empty());
    expectWellFormed(*cad);
    // The unit box scaled by 2 around (10, 20, 5), as its footprint building says.
    glm::vec3 low(1e30f), high(-1e30f);
    for (const glm::vec3& p : cad->mesh.positions_m) low = glm::min(low, p), high = glm::max(high, p);
    EXPECT_NEAR(high.x - low.x, 2.0f, 1e-3f);
    EXPECT_NEAR(high.z - low.z, 2.0f, 1e-3f);
    EXPECT_NEAR(0.5f * (low.z + high.z), 5.0f, 1e-3f);
    EXPECT_NEAR(0.5f * (low.x + high.x), 10.0f, 1e-3f);
    EXPECT_NEAR(low.z, static_cast<float>(city.buildings.at(0).baseZ_m), 1e-3f);
    ASSERT_EQ(cad->materials.size(), 1u);
    ASSERT_EQ(cad->embeddedTextures.size(), 1u);
    EXPECT_EQ(cad->materials[0].embeddedTexture, 0);
    EXPECT_TRUE(cad->materials[0].textureFile.empty());
    EXPECT_EQ(cad->embeddedTextures[0].width, 0u);   // an encoded PNG
    EXPECT_GT(cad->embeddedTextures[0].bytes.size(), 100u);
    // Texture coordinates in [0, 1]: the box maps the image once per face.
    for (const glm::vec2& uv : cad->mesh.uvs_m) {
        EXPECT_GE(uv.x, -1e-4f);
        EXPECT_LE(uv.y, 1.0f + 1e-4f);
    }
}

TEST(CadMeshes, AnObjWithoutMaterialsTakesTheManifestTexture) {
    CW_REQUIRE_TEST_DATA(castle, "models/raylib_medieval/castle.obj");
    const fs::path texture = castle.parent_path() / "castle_diffuse.png";
    const CityModel city = importModels(
        "CadMeshes.Castle", {{{"file", castle.string()}, {"texture", texture.string()}, {"scale", 0.5}},
                             {{"file", castle.string()}, {"position", {100, 0, 0}}}});
    std::vector<Warning> warnings;
    const std::optional<CadMesh> textured = loadCadMesh(city.cadModels.at(0), warnings);
    ASSERT_TRUE(textured);
    expectWellFormed(*textured);
    ASSERT_FALSE(textured->materials.empty());
    for (const CadMaterial& material : textured->materials) {
        EXPECT_TRUE(fs::equivalent(material.textureFile, texture));
        EXPECT_EQ(material.colour, glm::vec3(1.0f));   // a texture is not tinted by an OBJ's diffuse colour
    }
    const std::optional<CadMesh> plain = loadCadMesh(city.cadModels.at(1), warnings);
    ASSERT_TRUE(plain);
    for (const CadMaterial& material : plain->materials) EXPECT_TRUE(material.textureFile.empty());
    EXPECT_TRUE(warnings.empty());
}

TEST(CadMeshes, TexturesAreFoundInAnotherCase) {
    // test1.3ds names IMAGE1.JPG, IMAGE2.JPG and CWALL02.JPG; the files are .jpg.
    CW_REQUIRE_TEST_DATA(model, "models/assimp/test1.3ds");
    const CityModel city = importModels("CadMeshes.Case", {{{"file", model.string()}, {"up", "z"}}});
    std::vector<Warning> warnings;
    const std::optional<CadMesh> cad = loadCadMesh(city.cadModels.at(0), warnings);
    ASSERT_TRUE(cad);
    expectWellFormed(*cad);
    EXPECT_TRUE(warnings.empty()) << warnings.front().feature << ": " << warnings.front().reason;
    std::size_t textured = 0;
    for (const CadMaterial& material : cad->materials) {
        if (material.textureFile.empty()) continue;
        ++textured;
        EXPECT_TRUE(fs::is_regular_file(material.textureFile)) << material.textureFile;
        EXPECT_TRUE(fs::equivalent(fs::path(material.textureFile).parent_path(), model.parent_path()));
    }
    EXPECT_GE(textured, 1u);
}

TEST(CadMeshes, AMissingTextureIsAWarningAndTheMaterialKeepsItsColour) {
    const fs::path directory = test::scratchDirectory("CadMeshes.MissingTexture");
    std::ofstream(directory / "tri.mtl") << "newmtl red\nKd 0.8 0.1 0.1\nmap_Kd no_such_texture.png\n";
    std::ofstream(directory / "tri.obj") << "mtllib tri.mtl\nv 0 0 0\nv 4 0 0\nv 0 0 4\nv 4 0 4\nv 2 3 2\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                           "usemtl red\nf 1/1 3/3 2/2\nf 2/2 3/3 4/2\nf 1/1 2/2 5/3\nf 2/2 4/2 5/3\nf 4/2 3/3 5/3\nf 3/3 1/1 5/3\n";
    const CityModel city = importModels("CadMeshes.MissingTexture.Manifest",
                                        {{{"file", (directory / "tri.obj").string()}, {"up", "y"}}});
    std::vector<Warning> warnings;
    const std::optional<CadMesh> cad = loadCadMesh(city.cadModels.at(0), warnings);
    ASSERT_TRUE(cad);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0].reason, "CAD texture not found");
    EXPECT_EQ(warnings[0].feature, "no_such_texture.png");
    ASSERT_EQ(cad->materials.size(), 1u);
    EXPECT_TRUE(cad->materials[0].textureFile.empty());
    EXPECT_NEAR(cad->materials[0].colour.r, 0.8f, 1e-6f);
    EXPECT_NEAR(cad->materials[0].colour.g, 0.1f, 1e-6f);
}

TEST(CadMeshes, AModelThatCannotBeReadIsAWarningNotAnError) {
    const fs::path directory = test::scratchDirectory("CadMeshes.Unreadable");
    std::ofstream(directory / "broken.glb") << "glTF but not really";
    CadModel model;
    model.path = (directory / "broken.glb").string();
    std::vector<Warning> warnings;
    EXPECT_FALSE(loadCadMesh(model, warnings));
    model.path = (directory / "gone.obj").string();
    EXPECT_FALSE(loadCadMesh(model, warnings));
    ASSERT_EQ(warnings.size(), 2u);
    for (const Warning& warning : warnings) EXPECT_EQ(warning.reason, "CAD model not drawn (its footprint prism is)");
    EXPECT_NE(warnings[0].feature.find("broken.glb"), std::string::npos) << warnings[0].feature;
}

}  // namespace
}  // namespace cw::generalization
