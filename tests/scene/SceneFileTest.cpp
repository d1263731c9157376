#include <cw/scene/SceneFile.h>

#include <algorithm>
#include <cstring>
#include <iterator>
#include <fstream>

#include <gtest/gtest.h>

#include "TestData.h"
#include "ThrownError.h"

namespace cw::scene {
namespace {

using cw::test::thrownMessage;

scene::SceneData smallScene() {
    scene::SceneData data;
    data.crs = "EPSG:32633";
    data.origin[0] = 391000.0;
    data.origin[1] = 5820000.0;
    data.inputKey = "synthetic:tiny|k=2";
    for (std::uint32_t i = 0; i < 4; ++i) {
        data.vertices.push_back({{float(i), float(i % 2), 0.0f}, scene::packNormalAndFlags(0.0f, 0.0f, 1.0f, i == 0 ? scene::kVertexLandmark : 0u), 7u, {0.0f, 0.0f}, 0.0f, 0u});
    }
    data.indices = {0, 1, 2, 0, 2, 3};
    data.meshes.push_back({7u, scene::SceneKind::Landmark, 0b11u, 0u, 6u, 0, {0, 0, 0}, {3, 1, 0}, scene::SceneGroundClass::Open});
    data.features.push_back({7u, 0xffffffffu, scene::SceneKind::Landmark, 1u, 42.0f, {1.5f, 0.5f}, 2u});
    data.loas.push_back({1u, 1u, 10u, 4u, 3u, 1u, 0u, 0.5f});
    data.dynamicLandmarks.push_back({7u, {1.5f, 0.5f, 0.0f}, 42.0f, 2.0f, 2500.0f, 6000.0f, 2u, 0u, {}});
    data.dynamicLandmarkLabels.push_back("Musée Océanographique (wikipedia, museum)");
    data.hierarchy.push_back({0u, 7u});
    scene::SceneCadModel model{};
    model.featureId = 7u;
    model.T_city_model[0] = model.T_city_model[5] = model.T_city_model[10] = model.T_city_model[15] = 1.0f;
    data.cadModels.push_back(model);
    data.cadModelPaths.push_back("/data/models/castle.obj");
    return data;
}

void writeSceneFile(const std::filesystem::path& path, const scene::SceneData& data) {
    const std::vector<std::byte> bytes = scene::encodeScene(data);
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

TEST(SceneFile, RoundTripKeepsEverySection) {
    const scene::SceneData data = smallScene();
    const auto file = scene::SceneFile::fromBytes(scene::encodeScene(data), "memory");
    EXPECT_EQ(file.crs(), "EPSG:32633");
    EXPECT_EQ(file.origin()[0], 391000.0);
    EXPECT_EQ(file.inputKey(), data.inputKey);
    ASSERT_EQ(file.vertices().size(), 4u);
    EXPECT_EQ(scene::vertexFlags(file.vertices()[0].normalAndFlags), scene::kVertexLandmark);
    EXPECT_EQ(scene::vertexFlags(file.vertices()[1].normalAndFlags), 0u);
    EXPECT_EQ(file.vertices()[0].featureId, 7u);
    EXPECT_EQ(file.vertices()[3].position_m[0], 3.0f);
    ASSERT_EQ(file.indices().size(), 6u);
    EXPECT_EQ(file.indices()[5], 3u);
    ASSERT_EQ(file.meshes().size(), 1u);
    EXPECT_EQ(file.meshes()[0].loaMask, 0b11u);
    ASSERT_EQ(file.features().size(), 1u);
    EXPECT_EQ(file.features()[0].height_m, 42.0f);
    ASSERT_EQ(file.loas().size(), 1u);
    EXPECT_EQ(file.loas()[0].streets, 10u);
    ASSERT_EQ(file.dynamicLandmarks().size(), 1u);
    EXPECT_EQ(file.dynamicLandmarks()[0].dEnd_m, 6000.0f);
    EXPECT_EQ(file.label(file.dynamicLandmarks()[0]), "Musée Océanographique (wikipedia, museum)");
    ASSERT_EQ(file.hierarchy().size(), 1u);
    ASSERT_EQ(file.cadModels().size(), 1u);
    EXPECT_EQ(file.cadModelPath(file.cadModels()[0]), "/data/models/castle.obj");
}

TEST(SceneFile, ALandmarkWithoutALabelHasAnEmptyOne) {
    scene::SceneData data = smallScene();
    data.dynamicLandmarkLabels.clear();
    data.dynamicLandmarks.push_back(data.dynamicLandmarks[0]);
    const auto file = scene::SceneFile::fromBytes(scene::encodeScene(data), "memory");
    ASSERT_EQ(file.dynamicLandmarks().size(), 2u);
    EXPECT_EQ(file.label(file.dynamicLandmarks()[1]), "");
    scene::SceneDynamicLandmark foreign = file.dynamicLandmarks()[0];
    foreign.labelOffset = 0xffffffffu;
    EXPECT_EQ(file.label(foreign), "") << "an offset past the table names nothing";
}

TEST(SceneFile, SectionsAreAlignedForDirectUse) {
    const auto file = scene::SceneFile::fromBytes(scene::encodeScene(smallScene()), "memory");
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(file.vertices().data()) % 16, 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(file.meshes().data()) % 16, 0u);
}

TEST(SceneFile, MoveKeepsSpansValid) {
    auto file = scene::SceneFile::fromBytes(scene::encodeScene(smallScene()), "memory");
    const scene::SceneVertex* before = file.vertices().data();
    scene::SceneFile moved = std::move(file);
    EXPECT_EQ(moved.vertices().data(), before);
    EXPECT_EQ(moved.crs(), "EPSG:32633");
}

TEST(SceneFile, RejectsEveryFlippedByte) {
    const std::vector<std::byte> good = scene::encodeScene(smallScene());
    for (std::size_t i = 0; i < good.size(); ++i) {
        std::vector<std::byte> bad = good;
        bad[i] ^= std::byte{0x5a};
        SCOPED_TRACE("byte " + std::to_string(i));
        const std::string error = thrownMessage([&] { scene::SceneFile::fromBytes(bad, "bad.cwscene"); });
        EXPECT_NE(error.find("bad.cwscene"), std::string::npos);
    }
}

TEST(SceneFile, RejectsTruncatedAndForeignFiles) {
    std::vector<std::byte> bytes = scene::encodeScene(smallScene());
    bytes.resize(bytes.size() - 16);
    std::string error = thrownMessage([&] { scene::SceneFile::fromBytes(bytes, "short.cwscene"); });
    EXPECT_NE(error.find("truncated"), std::string::npos) << error;

    std::vector<std::byte> text(100, std::byte{'x'});
    error = thrownMessage([&] { scene::SceneFile::fromBytes(text, "text.cwscene"); });
    EXPECT_NE(error.find("not a citywall scene file"), std::string::npos) << error;

    thrownMessage([&] { scene::SceneFile::fromBytes({}, "empty.cwscene"); });
}

TEST(SceneFile, RejectsOtherMajorVersion) {
    std::vector<std::byte> bytes = scene::encodeScene(smallScene());
    const std::uint32_t version = scene::kSceneVersionMajor + 1;
    std::memcpy(bytes.data() + 8, &version, sizeof(version));
    const std::string error = thrownMessage([&] { scene::SceneFile::fromBytes(bytes, "future.cwscene"); });
    EXPECT_NE(error.find("version"), std::string::npos) << error;
}

TEST(SceneFile, OpenReadsFromDiskAndNamesMissingFiles) {
    const auto directory = cw::test::scratchDirectory("scene::SceneFile.Open");
    const auto path = directory / "scene.cwscene";
    writeSceneFile(path, smallScene());
    EXPECT_EQ(scene::SceneFile::open(path).meshes().size(), 1u);
    std::string error = thrownMessage([&] { scene::SceneFile::open(directory / "missing.cwscene"); });
    EXPECT_NE(error.find("missing.cwscene"), std::string::npos) << error;
    error = thrownMessage([&] { scene::SceneFile::open(directory); });
    EXPECT_NE(error.find("regular file"), std::string::npos) << "a directory: " << error;
    std::ofstream(directory / "empty.cwscene").flush();
    error = thrownMessage([&] { scene::SceneFile::open(directory / "empty.cwscene"); });
    EXPECT_NE(error.find("empty.cwscene"), std::string::npos) << error;
}

TEST(SceneFile, AnOpenSceneSurvivesItsFileBeingReplaced) {
    // preprocess renames a new file into place while a viewer may hold the old one mapped.
    const auto directory = cw::test::scratchDirectory("scene::SceneFile.Replace");
    const auto path = directory / "scene.cwscene";
    writeSceneFile(path, smallScene());
    const auto file = scene::SceneFile::open(path);
    std::ofstream(directory / "new.cwscene", std::ios::binary) << "replacement";
    std::filesystem::rename(directory / "new.cwscene", path);
    EXPECT_EQ(file.vertices()[3].position_m[0], 3.0f);
    EXPECT_EQ(file.crs(), "EPSG:32633");
}

TEST(SceneFile, NormalsAndFlagsPackIntoOneWord) {
    const float normals[][3] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-0.6f, 0.8f, 0}, {0.267f, -0.535f, 0.802f}};
    for (const auto& n : normals) {
        for (std::uint32_t flags = 0; flags < 4; ++flags) {
            const std::uint32_t packed = scene::packNormalAndFlags(n[0], n[1], n[2], flags);
            const auto unpacked = scene::unpackNormal(packed);
            for (int i = 0; i < 3; ++i) EXPECT_NEAR(unpacked[i], n[i], 1.0f / 511.0f) << i;
            EXPECT_EQ(scene::vertexFlags(packed), flags);
        }
    }
    // The packing is GL_INT_2_10_10_10_REV: +1 is 511, -1 is -511 (two's complement in 10 bits).
    EXPECT_EQ(scene::packNormalAndFlags(1, 0, 0, 0), 511u);
    EXPECT_EQ(scene::packNormalAndFlags(-1, 0, 0, 0), 0x3ffu - 510u);
}

TEST(SceneFile, StreamedEncodingEqualsTheBuffer) {
    const scene::SceneData data = smallScene();
    std::vector<std::byte> streamed;
    std::size_t pieces = 0;
    scene::encodeScene(data, [&](std::span<const std::byte> piece) {
        ++pieces;
        streamed.insert(streamed.end(), piece.begin(), piece.end());
    });
    EXPECT_GT(pieces, 1u);
    EXPECT_EQ(streamed, scene::encodeScene(data));
}

TEST(SceneFile, EmptySceneRoundTrips) {
    scene::SceneData empty;
    const auto file = scene::SceneFile::fromBytes(scene::encodeScene(empty), "empty");
    EXPECT_TRUE(file.vertices().empty());
    EXPECT_TRUE(file.loas().empty());
}

}  // namespace
}  // namespace cw::scene

namespace cw::scene {
namespace {

TEST(SceneFile, TerrainMeshesKeepKindAndGroundClass) {
    scene::SceneData data = smallScene();
    const auto first = static_cast<std::uint32_t>(data.indices.size());
    for (std::uint32_t i : {0u, 1u, 2u}) data.indices.push_back(i);
    data.meshes.push_back({scene::kSceneNoFeature, scene::SceneKind::Terrain, 0b11u, first, 3u, -1, {0, 0, 0}, {2, 1, 0},
                           scene::SceneGroundClass::Street});
    const auto file = scene::SceneFile::fromBytes(scene::encodeScene(data), "memory");
    ASSERT_EQ(file.meshes().size(), 2u);
    EXPECT_EQ(file.meshes()[1].kind, scene::SceneKind::Terrain);
    EXPECT_EQ(file.meshes()[1].groundClass, scene::SceneGroundClass::Street);
    EXPECT_EQ(file.meshes()[1].featureId, scene::kSceneNoFeature);
    EXPECT_EQ(file.meshes()[0].groundClass, scene::SceneGroundClass::Open);
}

TEST(SceneFile, RejectsUnknownKindsAndGroundClasses) {
    scene::SceneData data = smallScene();
    data.meshes[0].kind = static_cast<scene::SceneKind>(static_cast<std::uint32_t>(scene::kLastSceneKind) + 1);
    std::string error = thrownMessage([&] { scene::SceneFile::fromBytes(scene::encodeScene(data), "bad.cwscene"); });
    EXPECT_NE(error.find("unknown kind"), std::string::npos) << error;

    data = smallScene();
    data.meshes[0].kind = scene::SceneKind::Terrain;
    data.meshes[0].groundClass = static_cast<scene::SceneGroundClass>(4u);
    error = thrownMessage([&] { scene::SceneFile::fromBytes(scene::encodeScene(data), "bad.cwscene"); });
    EXPECT_NE(error.find("unknown ground class"), std::string::npos) << error;
}

TEST(SceneFile, RejectsVersionThreeFilesWithAVersionError) {
    // Version 3 vertices were 20 bytes and its LOA masks started at LOA 1: such a file must be baked again.
    static_assert(scene::kSceneVersionMajor == 5);
    std::vector<std::byte> bytes = scene::encodeScene(smallScene());
    const std::uint32_t version = 3;
    std::memcpy(bytes.data() + 8, &version, sizeof(version));
    const std::string error = thrownMessage([&] { scene::SceneFile::fromBytes(std::move(bytes), "old.cwscene"); });
    EXPECT_NE(error.find("old.cwscene: scene file version 3 is not supported (expected 5)"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos);
}

// smallScene() with one facade, two materials in two 4 x 4 layers, and its vertices on the facade.
scene::SceneData texturedScene() {
    scene::SceneData data = smallScene();
    data.textures = {4u, 2u, 1u, 0u};
    data.albedoTexels.assign(2 * 4 * 4 * 4, 200u);
    data.normalTexels.assign(4 * 4 * 4, 128u);
    data.materials.push_back({0, 0, -1, SceneMaterialCategory::Wall, {2.0f, 2.0f}, {}, {1.0f, 0.9f, 0.8f, 1.0f}, {0.0f, 0.0f, 1.0f, 1.0f}});
    data.materials.push_back({1, -1, -1, SceneMaterialCategory::UpperWindow, {2.5f, 3.0f}, {}, {1.0f, 1.0f, 1.0f, 1.0f}, {0.2f, 0.2f, 0.8f, 0.8f}});
    SceneFacade facade{};
    std::fill(std::begin(facade.material), std::end(facade.material), kNoSceneMaterial);
    facade.material[0] = 0;
    facade.material[2] = 1;
    facade.doorColumn = 3;
    facade.groundFloor_m = 4.0f;
    facade.floorHeight_m = 3.0f;
    facade.wallTop_m = 16.0f;
    data.facades.push_back(facade);
    for (SceneVertex& vertex : data.vertices) {
        vertex.uv_m[0] = vertex.position_m[0];
        vertex.uv_m[1] = 2.0f;
        vertex.windowU = 0.5f * vertex.position_m[0];
        vertex.surface = packSurface(SurfaceKind::Wall, 0);
    }
    return data;
}

TEST(SceneFile, RoundTripKeepsFacadesMaterialsAndTextures) {
    const auto file = scene::SceneFile::fromBytes(scene::encodeScene(texturedScene()), "memory");
    EXPECT_EQ(file.textures().layerSize, 4u);
    EXPECT_EQ(file.textures().albedoLayers, 2u);
    EXPECT_EQ(file.albedoTexels().size(), 128u);
    EXPECT_EQ(file.normalTexels().size(), 64u);
    EXPECT_TRUE(file.ormTexels().empty());
    ASSERT_EQ(file.materials().size(), 2u);
    EXPECT_EQ(file.materials()[1].category, SceneMaterialCategory::UpperWindow);
    EXPECT_EQ(file.materials()[0].tint[2], 0.8f);
    ASSERT_EQ(file.facades().size(), 1u);
    EXPECT_EQ(file.facades()[0].doorColumn, 3u);
    EXPECT_EQ(file.facades()[0].material[2], 1u);
    EXPECT_EQ(surfaceKind(file.vertices()[2].surface), SurfaceKind::Wall);
    EXPECT_EQ(file.vertices()[2].windowU, 1.0f);
    // A scene without textures says so with zeros.
    EXPECT_EQ(scene::SceneFile::fromBytes(scene::encodeScene(smallScene()), "memory").textures().layerSize, 0u);
}

TEST(SceneFile, RejectsSurfacesAndMaterialsThatPointPastTheirTables) {
    const auto rejects = [](scene::SceneData data, std::string_view expected) {
        const std::string error = thrownMessage([&] { scene::SceneFile::fromBytes(scene::encodeScene(data), "bad.cwscene"); });
        EXPECT_EQ(error, "bad.cwscene: " + std::string(expected));
    };
    scene::SceneData data = texturedScene();
    data.vertices[1].surface = packSurface(SurfaceKind::Roof, 1);
    rejects(data, "a vertex names a missing facade or material");
    data = texturedScene();
    data.vertices[1].surface = packSurface(SurfaceKind::Textured, 2);
    rejects(data, "a vertex names a missing facade or material");
    data = texturedScene();
    data.vertices[1].surface = (9u << 24);
    rejects(data, "a vertex names a missing facade or material");
    data = texturedScene();
    data.materials[1].albedoLayer = 2;
    rejects(data, "material 1 names a missing texture layer or has a bad size");
    data = texturedScene();
    data.materials[0].size_m[1] = 0.0f;
    rejects(data, "material 0 names a missing texture layer or has a bad size");
    data = texturedScene();
    data.facades[0].material[4] = 2;
    rejects(data, "facade 0 names a missing material");
    data = texturedScene();
    data.albedoTexels.pop_back();
    rejects(data, "texture layers do not match their texel sections");
}

}  // namespace
}  // namespace cw::scene
