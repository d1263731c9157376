#include <cw/scene/SceneFile.h>

#include <cstring>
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
        data.vertices.push_back({{float(i), float(i % 2), 0.0f}, scene::packNormalAndFlags(0.0f, 0.0f, 1.0f, i == 0 ? scene::kVertexLandmark : 0u), 7u});
    }
    data.indices = {0, 1, 2, 0, 2, 3};
    data.meshes.push_back({7u, scene::SceneKind::Landmark, 0b11u, 0u, 6u, 0, {0, 0, 0}, {3, 1, 0}, scene::SceneGroundClass::Open});
    data.features.push_back({7u, 0xffffffffu, scene::SceneKind::Landmark, 1u, 42.0f, {1.5f, 0.5f}, 2u});
    data.loas.push_back({1u, 1u, 10u, 4u, 3u, 1u, 0u, 0.5f});
    data.dynamicLandmarks.push_back({7u, {1.5f, 0.5f, 0.0f}, 42.0f, 2.0f, 2500.0f, 6000.0f, 2u, {}});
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
    ASSERT_EQ(file.hierarchy().size(), 1u);
    ASSERT_EQ(file.cadModels().size(), 1u);
    EXPECT_EQ(file.cadModelPath(file.cadModels()[0]), "/data/models/castle.obj");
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

TEST(SceneFile, RejectsVersionTwoFilesWithAVersionError) {
    // Version 2 meshes were 48 bytes, without a ground class: such a file must be baked again.
    static_assert(scene::kSceneVersionMajor == 3);
    std::vector<std::byte> bytes = scene::encodeScene(smallScene());
    const std::uint32_t version = 2;
    std::memcpy(bytes.data() + 8, &version, sizeof(version));
    const std::string error = thrownMessage([&] { scene::SceneFile::fromBytes(std::move(bytes), "old.cwscene"); });
    EXPECT_NE(error.find("old.cwscene: scene file version 2 is not supported (expected 3)"), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace cw::scene
