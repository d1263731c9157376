// solveModel() on real photos (issue 15): the Château de Sceaux's central body in openMVG's three
// Sceaux Castle photos (../shared/data/facades/, K from sceaux_castle_K.txt, no distortion
// given). 100_7103 is near frontal, 100_7100 and 100_7107 oblique from the left and the right.
//
// The model (tests/photomodel/data/sceaux/project.json, how it was marked in its README.md): a box
// for the recessed body between the pavilions, from the water table (z = 0) to the lower edge of
// the cornice's fascia, and a hip roof on it with its own width (it overhangs the body). Only the
// body's front face and the roof's front slopes show; the body's depth is tied to the roof's, which
// its ridge fixes. body.width_m is fixed at 28 m: the scale is arbitrary, the ratio is measured.
//
// The lens: K.txt gives no distortion, but the water table in 100_7103 bows by about 4 px across
// the photo, so the solves refine k1, k2 (SolveOptions::refineDistortion). Measured (Release, one
// core): all three photos 2.00 px with the file's lens, 1.61 px with it refined (k1 -0.32, k2 0.60:
// the pair trades off, the curve is what the edges fix), width/height 2.4200 and 2.4204; 100_7103
// and 100_7107 together 2.29 px, 1.83 px refined. All within issue 15's 2 px.
// {7100, 7107} keeps the file's lens: its edges hold the body's height only through 100_7100's
// right water table and the cornices (100_7107 has no water table), and a lens, refined or the
// one all three photos give, moves its width/height by 2 % (2.4653, 2.4682) while its RMS stays
// below 1 px: that subset cannot tell the lens from the structure. With the file's lens it agrees
// within 0.1 % (0.93 px).
// What is left is the model: 100_7107's hips are distrusted (8.6 and 6.1 px). The `hip` primitive
// runs its hips at 45 degrees in plan, which ties the roof's end slopes to its front slopes; this
// roof's ends are steeper (the depth the front hips give, 8.3 m, is less than the body's), so the
// photo that sees the roof's east end obliquely cannot agree with the frontal one (apart, each fits:
// {7100, 7107} leaves 100_7107 at 1.2 px). The mark itself is on the hip (against the sky, the
// outer edge of its lead capping, a few pixels out from the slates' hip line); linking it to the
// back hip [2, 5] instead fits (0.8 px) but is wrong: 100_7107's solved pose does not see the east
// slope, so [1, 5] is the outline there.
#include <cw/photomodel/Project.h>
#include <cw/photomodel/Solver.h>

#include <chrono>
#include <cstdio>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "TestData.h"

namespace {

namespace fs = std::filesystem;
using cw::photomodel::Project;

const fs::path kProjectFile = fs::path(CW_SOURCE_DIR) / "tests/photomodel/data/sceaux/project.json";

/// The project restricted to `ids`: their photos, and the edges marked on them.
Project subsetOf(const Project& all, const std::set<std::string>& ids) {
    Project subset = all;
    subset.photos.clear();
    subset.edges.clear();
    std::vector<int> newIndex(all.photos.size(), -1);
    for (std::size_t p = 0; p < all.photos.size(); ++p)
        if (ids.contains(all.photos[p].id)) {
            newIndex[p] = static_cast<int>(subset.photos.size());
            subset.photos.push_back(all.photos[p]);
        }
    for (const auto& edge : all.edges)
        if (const int photo = newIndex[static_cast<std::size_t>(edge.photo)]; photo >= 0) {
            subset.edges.push_back(edge);
            subset.edges.back().photo = photo;
        }
    return subset;
}

struct Measured {
    double widthOverHeight = 0.0;
    double rms_px = 0.0;
    bool converged = false;
};

Measured solve(const Project& project, const std::string& label, bool refineLens) {
    const auto start = std::chrono::steady_clock::now();
    const cw::photomodel::ModelSolution solution = cw::photomodel::solveModel(project, {.refineDistortion = refineLens});
    const double elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    double width_m = 0.0, height_m = 0.0;
    for (const auto& parameter : solution.parameters) {
        if (parameter.name == "body.width_m") width_m = parameter.value_m;
        if (parameter.name == "body.height_m") height_m = parameter.value_m;
    }
    std::string perPhoto;
    for (const auto& photo : solution.photos) {
        char text[64];
        std::snprintf(text, sizeof text, " %s %.2f px", photo.id.c_str(), photo.rms_px);
        perPhoto += text;
    }
    std::printf("[sceaux] %-15s rms %.3f px (%s), width/height %.4f, lens k1 %.3f k2 %.3f%s, %d iterations, %.0f ms\n", label.c_str(),
                solution.edgeRms_px, perPhoto.c_str() + 1, width_m / height_m, solution.photos[0].k1, solution.photos[0].k2,
                refineLens ? " refined" : "", solution.iterations, elapsed_ms);
    return {width_m / height_m, solution.edgeRms_px, solution.converged};
}

TEST(PhotomodelRealSceaux, SubsetsOfThePhotosAgreeOnTheBodysProportions) {
    for (const char* photo : {"7100", "7103", "7107"}) {
        CW_REQUIRE_TEST_DATA(image, std::string("facades/sceaux_castle_100_") + photo + ".jpg");
    }
    const Project all = cw::photomodel::readProjectFile(kProjectFile);
    ASSERT_EQ(all.photos.size(), 3u);

    const Measured reference = solve(all, "all three", true);
    EXPECT_TRUE(reference.converged);
    EXPECT_LT(reference.rms_px, 2.0);

    struct Subset {
        std::set<std::string> ids;
        bool refineLens;
    };
    const std::vector<Subset> subsets = {
        {{"7100", "7103"}, true},
        {{"7103", "7107"}, true},
        {{"7100", "7107"}, false},  // cannot tell the lens from the structure: see the file comment
        {{"7103"}, true},  // the only photo that sees both corners, so the only one alone
    };
    for (const Subset& subset : subsets) {
        std::string label;
        for (const std::string& id : subset.ids) label += (label.empty() ? "" : "+") + id;
        SCOPED_TRACE(label);
        const Measured measured = solve(subsetOf(all, subset.ids), label, subset.refineLens);
        EXPECT_TRUE(measured.converged);
        EXPECT_LT(measured.rms_px, 2.0);
        EXPECT_NEAR(measured.widthOverHeight / reference.widthOverHeight, 1.0, 0.01);
    }
}

}  // namespace
