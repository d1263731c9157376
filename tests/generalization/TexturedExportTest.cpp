// LOA 0 with its look in the exports: the GLB's "LOA0" node with PBR materials and embedded PNG
// textures (read back with tinygltf and with assimp, as Blender and `assimp info` read it), and the
// style and materials of every building in the GeoJSON.

#include <cw/generalization/export.h>
#include <cw/generalization/facades.h>
#include <cw/materials/FacadeDraw.h>
#include <cw/materials/MaterialLibrary.h>

#include "OutputFixture.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>
#include <unistd.h>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;
using materials::Category;
using nlohmann::json;

constexpr std::uint32_t kTextureSize_px = 64;   // small: the test decodes every image

class TexturedExportTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_directory = fs::temp_directory_path() / ("cw_textured_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(m_directory);
        fs::create_directories(m_directory);
        for (const Building& building : m_city.buildings) {
            m_drawn.push_back(materials::drawBuildingMaterials(m_library, materials::buildingSeed(building.sourceId)));
        }
        std::vector<double> windowWidths;
        for (const auto& drawn : m_drawn) {
            const std::int32_t window = drawn.material[static_cast<std::size_t>(Category::UpperWindow)];
            windowWidths.push_back(window >= 0 ? m_library.materials[static_cast<std::size_t>(window)].size_m[0] : 2.5);
        }
        m_cityAsItIs = bakeCityAsItIs(m_city, RoofRules{}, windowWidths);
        m_meshes = bakeMeshes(m_city, m_generalized);
    }
    void TearDown() override { fs::remove_all(m_directory); }

    TexturedLoa0 loa0() const { return {&m_cityAsItIs, looks(), kTextureSize_px}; }
    BuildingLooks looks() const { return {&m_library, &m_drawn}; }
    std::int32_t material(std::size_t building, Category category) const {
        return m_drawn[building].material[static_cast<std::size_t>(category)];
    }

    fs::path m_directory;
    CityModel m_city = test::outputTestCity();
    GeneralizedCity m_generalized = test::outputTestGeneralization();
    materials::MaterialLibrary m_library = materials::builtInMaterialLibrary();
    std::vector<materials::BuildingMaterials> m_drawn;
    CityAsItIs m_cityAsItIs;
    std::vector<FeatureMesh> m_meshes;
};

json readJson(const fs::path& path) {
    std::ifstream stream(path);
    return json::parse(stream);
}

TEST_F(TexturedExportTest, GlbHasATexturedLoa0NodeWithSharedMaterialsAndEmbeddedImages) {
    const fs::path file = m_directory / "city.glb";
    const TexturedLoa0 textured = loa0();
    writeGlb(file, m_meshes, m_generalized, &textured);

    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string error, warning;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, file.string())) << error;
    ASSERT_EQ(model.scenes.size(), 1u);
    ASSERT_EQ(model.scenes[0].nodes.size(), 1u + m_generalized.loas.size());
    const tinygltf::Node& root = model.nodes.at(static_cast<std::size_t>(model.scenes[0].nodes[0]));
    EXPECT_EQ(root.name, "LOA0");
    for (std::size_t l = 0; l < m_generalized.loas.size(); ++l) {   // the LOA nodes stay as they were
        EXPECT_EQ(model.nodes.at(static_cast<std::size_t>(model.scenes[0].nodes[l + 1])).name,
                  "LOA" + std::to_string(m_generalized.loas[l].level));
    }

    std::size_t buildings = 0;
    std::set<int> usedMaterials;
    for (const int child : root.children) {
        const tinygltf::Node& node = model.nodes.at(static_cast<std::size_t>(child));
        if (node.name.rfind("building ", 0) != 0) continue;
        ++buildings;
        EXPECT_TRUE(node.extras.Get("style").IsString()) << node.name;
        const tinygltf::Mesh& mesh = model.meshes.at(static_cast<std::size_t>(node.mesh));
        std::set<int> materialsOfMesh;
        for (const tinygltf::Primitive& primitive : mesh.primitives) {
            ASSERT_GE(primitive.material, 0);
            EXPECT_TRUE(materialsOfMesh.insert(primitive.material).second) << "one primitive per material";
            usedMaterials.insert(primitive.material);
            const tinygltf::Material& material = model.materials.at(static_cast<std::size_t>(primitive.material));
            EXPECT_GE(material.pbrMetallicRoughness.baseColorTexture.index, 0) << material.name;
            EXPECT_GE(material.pbrMetallicRoughness.metallicRoughnessTexture.index, 0) << material.name;
            ASSERT_TRUE(primitive.attributes.contains("TEXCOORD_0"));
            const tinygltf::Accessor& uv = model.accessors.at(static_cast<std::size_t>(primitive.attributes.at("TEXCOORD_0")));
            const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(uv.bufferView));
            const auto* values = reinterpret_cast<const float*>(model.buffers.at(0).data.data() + view.byteOffset + uv.byteOffset);
            for (std::size_t i = 0; i < 2 * uv.count; ++i) ASSERT_TRUE(std::isfinite(values[i])) << node.name;
        }
    }
    EXPECT_EQ(buildings, m_cityAsItIs.meshes.size());

    // Shared: one material per library material used plainly (walls, roofs) and per composite.
    std::set<std::int32_t> plain;
    std::set<std::tuple<std::int32_t, std::int32_t>> composites;
    for (std::size_t b = 0; b < m_drawn.size(); ++b) {
        plain.insert(material(b, Category::Wall));
        plain.insert(material(b, Category::Roof));
        for (const Category opening : {Category::GroundWindow, Category::UpperWindow, Category::Door}) {
            composites.emplace(material(b, Category::Wall), material(b, opening));
        }
    }
    const std::size_t loaMaterials = 4;   // block, landmark, road, water
    EXPECT_LE(model.materials.size(), loaMaterials + plain.size() + composites.size());
    EXPECT_LE(usedMaterials.size(), plain.size() + composites.size());
    EXPECT_GT(usedMaterials.size(), plain.size()) << "some tiles are composites";

    // Images live in the binary chunk as PNG and decode at the size asked for.
    ASSERT_FALSE(model.images.empty());
    EXPECT_LE(model.images.size(), 3 * (model.materials.size() - loaMaterials));
    for (const tinygltf::Image& image : model.images) {
        EXPECT_EQ(image.mimeType, "image/png");
        EXPECT_GE(image.bufferView, 0);
        EXPECT_TRUE(image.uri.empty());
        EXPECT_EQ(image.width, static_cast<int>(kTextureSize_px)) << image.name;
        EXPECT_EQ(image.height, static_cast<int>(kTextureSize_px)) << image.name;
        EXPECT_EQ(image.image.size(), static_cast<std::size_t>(image.width * image.height * image.component));
    }
}

TEST_F(TexturedExportTest, AssimpReadsTheGlbWithTexturedMaterials) {
    const fs::path file = m_directory / "city.glb";
    const TexturedLoa0 textured = loa0();
    writeGlb(file, m_meshes, m_generalized, &textured);

    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(file.string(), 0);
    ASSERT_NE(scene, nullptr) << importer.GetErrorString();
    EXPECT_GT(scene->mNumTextures, 0u);   // embedded
    std::size_t textured_count = 0;
    for (unsigned m = 0; m < scene->mNumMaterials; ++m) {
        const aiMaterial* material = scene->mMaterials[m];
        // Assimp's glTF importer files baseColorTexture as DIFFUSE (and, in newer releases, BASE_COLOR too).
        const aiTextureType type =
            material->GetTextureCount(aiTextureType_DIFFUSE) > 0 ? aiTextureType_DIFFUSE : aiTextureType_BASE_COLOR;
        if (material->GetTextureCount(type) == 0) continue;
        ++textured_count;
        aiString path;
        ASSERT_EQ(material->GetTexture(type, 0, &path), aiReturn_SUCCESS);
        EXPECT_NE(scene->GetEmbeddedTexture(path.C_Str()), nullptr) << path.C_Str();
    }
    EXPECT_GE(textured_count, 2u);
    // Every LOA 0 material is textured; besides them the four LOA materials and assimp's own default.
    EXPECT_GE(textured_count + 5, scene->mNumMaterials);
}

TEST_F(TexturedExportTest, GeoJsonCarriesStylesAndMaterialsOfTheLibrary) {
    writeGeoJson(m_directory, m_city, m_generalized, looks());
    const auto checkLook = [&](const json& properties, std::size_t building) {
        ASSERT_TRUE(properties.contains("style")) << building;
        EXPECT_EQ(properties["style"], m_library.styles.at(m_drawn[building].style).name);
        ASSERT_TRUE(properties["materials"].is_object());
        EXPECT_FALSE(properties["materials"].empty());
        for (const auto& [category, name] : properties["materials"].items()) {
            const auto parsed = materials::categoryFromName(category);
            ASSERT_TRUE(parsed.has_value()) << category;
            const auto index = m_library.findMaterial(name.get<std::string>());
            ASSERT_TRUE(index.has_value()) << name;
            EXPECT_EQ(*index, static_cast<std::uint32_t>(material(building, *parsed)));
        }
    };

    const json loa0 = readJson(m_directory / "loa0.geojson");
    ASSERT_EQ(loa0["features"].size(), m_city.buildings.size());
    for (const json& feature : loa0["features"]) {
        EXPECT_EQ(feature["properties"]["kind"], "building");
        EXPECT_EQ(feature["geometry"]["type"], "Polygon");
        const auto building = feature["properties"]["id"].get<std::size_t>();
        EXPECT_DOUBLE_EQ(feature["properties"]["height"].get<double>(), m_city.buildings.at(building).height_m);
        checkLook(feature["properties"], building);
    }
    std::size_t landmarks = 0;
    const json loa1 = readJson(m_directory / "loa1.geojson");
    for (const json& feature : loa1["features"]) {
        if (feature["properties"]["kind"] != "landmark") continue;
        ++landmarks;
        checkLook(feature["properties"], feature["properties"]["id"].get<std::size_t>());
    }
    EXPECT_GT(landmarks, 0u);

    // Without looks, nothing changes: no loa0.geojson, no style.
    fs::remove_all(m_directory);
    writeGeoJson(m_directory, m_city, m_generalized);
    EXPECT_FALSE(fs::exists(m_directory / "loa0.geojson"));
    const json plain = readJson(m_directory / "loa1.geojson");
    for (const json& feature : plain["features"]) {
        EXPECT_FALSE(feature["properties"].contains("style"));
    }
}

}  // namespace
}  // namespace cw::generalization
