// meshModel(): closed blocks with outward faces (the divergence theorem gives their volume back).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <cw/photomodel/Mesh.h>

#include "SyntheticLandmark.h"

namespace cw::test {
namespace {

/// Signed volume: positive only when every triangle winds counter-clockwise seen from outside.
double volumeOf(const photomodel::ModelMesh& mesh) {
    double volume = 0.0;
    for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
        const glm::dvec3 a = mesh.positions_m[mesh.indices[i]], b = mesh.positions_m[mesh.indices[i + 1]],
                         c = mesh.positions_m[mesh.indices[i + 2]];
        volume += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    return volume;
}

TEST(PhotomodelMesh, BlocksAreClosedAndFaceOutward) {
    const SyntheticScene gable = gableHouse(0.0);
    const auto meshes = photomodel::meshModel(gable.truth, photomodel::initialParameters(gable.truth));
    ASSERT_EQ(meshes.size(), 2u);
    EXPECT_NEAR(volumeOf(meshes[0]), 20.0 * 12.0 * 15.0, 1e-3);
    EXPECT_NEAR(volumeOf(meshes[1]), 20.0 * 12.0 * 5.0 / 2.0, 1e-3);
    float top = 0.0f;
    for (const glm::vec3& p : meshes[1].positions_m) top = std::max(top, p.z);
    EXPECT_FLOAT_EQ(top, 20.0f);

    const SyntheticScene hip = hipWithSpire(0.0);
    const auto hipMeshes = photomodel::meshModel(hip.truth, photomodel::initialParameters(hip.truth), 32);
    ASSERT_EQ(hipMeshes.size(), 3u);
    // Hip roof (a prismatoid): h d (2 w + ridge) / 6, the ridge w - d long.
    EXPECT_NEAR(volumeOf(hipMeshes[1]), 4.0 * 10.0 * (2.0 * 16.0 + 6.0) / 6.0, 1e-3);
    const double polygon = 32.0 / 2.0 * 1.5 * 1.5 * std::sin(2.0 * std::numbers::pi / 32.0);
    EXPECT_NEAR(volumeOf(hipMeshes[2]), polygon * 12.0, 1e-3);
    for (const glm::vec3& p : hipMeshes[2].positions_m) {
        EXPECT_NEAR(std::hypot(p.x - 2.0, p.y), 1.5, 1e-5);
        EXPECT_TRUE(std::abs(p.z - 14.0f) < 1e-4f || std::abs(p.z - 26.0f) < 1e-4f) << p.z;
    }
}

TEST(PhotomodelMesh, AConeClosesAtItsApex) {
    Project project;
    project.blocks = {block("cone", PrimitiveType::Cone, {2.0, 6.0})};
    const auto meshes = photomodel::meshModel(project, {2.0, 6.0}, 64);
    const double polygon = 64.0 / 2.0 * 4.0 * std::sin(2.0 * std::numbers::pi / 64.0);
    EXPECT_NEAR(volumeOf(meshes[0]), polygon * 6.0 / 3.0, 1e-3);
}

}  // namespace
}  // namespace cw::test
