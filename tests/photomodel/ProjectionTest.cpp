// The model projected into a photo: from the true pose, every edge the synthetic photos show
// lies on the projected model edge it is linked to; a pose comes from the edges or the guess.

#include <gtest/gtest.h>

#include <cw/core/Error.h>
#include <cw/photomodel/Projection.h>

#include "SyntheticLandmark.h"

namespace cw::test {
namespace {

photomodel::PhotoPose poseOf(const TrueCamera& camera) {
    return {glm::quat_cast(camera.axes()), camera.centre_m};  // axes(): the camera's axes as columns, R_world_camera
}

// Worst distance of a synthetic (noise-free) observation's endpoints from its projected edge.
double worstOffset_px(const SyntheticScene& scene, photomodel::EdgeKind kind) {
    const std::vector<double> params = photomodel::initialParameters(scene.truth);
    double worst = 0.0;
    int checked = 0;
    for (std::size_t p = 0; p < scene.cameras.size(); ++p) {
        const auto edges = photomodel::projectModel(scene.truth, params, static_cast<int>(p), poseOf(scene.cameras[p]));
        for (const photomodel::EdgeObservation& observed : scene.truth.edges) {
            if (observed.photo != static_cast<int>(p) || observed.kind != kind) continue;
            const auto it = std::find_if(edges.begin(), edges.end(), [&](const auto& e) { return e.links(observed); });
            EXPECT_NE(it, edges.end()) << photomodel::edgeLabel(scene.truth, observed);
            if (it == edges.end()) continue;
            EXPECT_TRUE(it->facing);
            for (int i = 0; i < 2; ++i)
                worst = std::max(worst, photomodel::distanceTo(it->polyline_px, {observed.segment_px[2 * i], observed.segment_px[2 * i + 1]}));
            ++checked;
        }
    }
    EXPECT_GE(checked, 3);  // a top rim shows only from below, in a few photos
    return worst;
}

TEST(PhotomodelProjection, ObservedEdgesLieOnTheProjectedModelFromTheTruePose) {
    const SyntheticScene house = gableHouse(0.0);
    EXPECT_LT(worstOffset_px(house, photomodel::EdgeKind::Vertices), 1e-6);
    const SyntheticScene spire = hipWithSpire(0.0);
    EXPECT_LT(worstOffset_px(spire, photomodel::EdgeKind::Vertices), 1e-6);
    EXPECT_LT(worstOffset_px(spire, photomodel::EdgeKind::SilhouetteLeft), 1e-6);
    EXPECT_LT(worstOffset_px(spire, photomodel::EdgeKind::SilhouetteRight), 1e-6);
    // A rim is a polyline of chords: within a tenth of a pixel of the true arc.
    EXPECT_LT(worstOffset_px(spire, photomodel::EdgeKind::RimBottom), 0.1);
    EXPECT_LT(worstOffset_px(spire, photomodel::EdgeKind::RimTop), 0.1);
}

TEST(PhotomodelProjection, EveryEdgeOfEveryBlockIsThereOnce) {
    const SyntheticScene spire = hipWithSpire(0.0);
    const auto edges = photomodel::projectModel(spire.truth, photomodel::initialParameters(spire.truth), 0, poseOf(spire.cameras[0]));
    // Box 12 edges, hip 9, cylinder 2 silhouettes and 2 rims.
    ASSERT_EQ(edges.size(), 12u + 9u + 4u);
    int hidden = 0;
    for (const auto& e : edges) {
        EXPECT_GE(e.polyline_px.size(), 2u);
        hidden += e.facing ? 0 : 1;
    }
    EXPECT_GT(hidden, 0);  // the box's far edges
    const auto link = photomodel::linkTo(edges[1], 0, {1, 2, 3, 4});
    EXPECT_TRUE(edges[1].links(link));
    EXPECT_FALSE(edges[2].links(link));
}

TEST(PhotomodelProjection, TheStartingPoseComesFromTheEdgesOrTheGuess) {
    const SyntheticScene house = gableHouse(0.5);
    // No guess: Façade's pose from the photo's edges, near the true one.
    const photomodel::PhotoPose fromEdges = photomodel::startingPose(house.truth, 2);
    EXPECT_LT(glm::length(fromEdges.position_m - house.cameras[2].centre_m), 0.5);
    // No edges: the guess.
    photomodel::Project guessed = perturbedStart(house, 5);
    guessed.edges.clear();
    const photomodel::PhotoPose fromGuess = photomodel::startingPose(guessed, 1);
    EXPECT_EQ(fromGuess.position_m, guessed.photos[1].guess->position_m);
    const glm::dvec3 forward = fromGuess.R_world_camera * glm::dvec3(0, 0, 1);
    EXPECT_NEAR(glm::dot(forward, glm::normalize(guessed.photos[1].guess->look_at_m - fromGuess.position_m)), 1.0, 1e-9);
    // Neither: one line naming the photo.
    guessed.photos[1].guess.reset();
    try {
        photomodel::startingPose(guessed, 1);
        ADD_FAILURE() << "a pose from nothing";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("gable.json: photo 'p1' has no guess"), std::string::npos) << error.what();
    }
}

}  // namespace
}  // namespace cw::test
