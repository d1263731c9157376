// The texture graph's `merge`: views of one CC0 facade, each with an occluder of its own (and
// with two views, one darker and out of register), come back as the clean facade.
#include <cw/textures/TextureGraph.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ImageMeasures.h"
#include "TestData.h"

namespace {

namespace fs = std::filesystem;

// Sensor noise (sigma 2 of 255) and an occluder drawn over a copy of `facade`.
cv::Mat viewWith(const cv::Mat& facade, const cv::Rect& occluder, const cv::Scalar& colour, int seed) {
    cv::Mat view = facade.clone(), noise(facade.size(), CV_16SC3);
    cv::RNG rng(static_cast<std::uint64_t>(seed));
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
    cv::Mat wide;
    view.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(view, CV_8UC3);
    cv::ellipse(view, (occluder.tl() + occluder.br()) / 2, occluder.size() / 2, 0.0, 0.0, 360.0, colour, cv::FILLED, cv::LINE_AA);
    return view;
}

TEST(MergeViews, TwoViewsWithDifferentOccludersMergeIntoTheCleanFacade) {
    CW_REQUIRE_TEST_DATA(source, "textures/Facade005/Facade005_Color.jpg");
    cv::Mat facade = cv::imread(source.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(facade.empty());
    cv::resize(facade, facade, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
    const cv::Rect tree(60, 150, 160, 260), car(400, 300, 200, 150);
    cv::Mat first = viewWith(facade, tree, cv::Scalar(40, 110, 50), 1);
    // The second view: another occluder, darker (exposure), and registered 1.4 px off.
    cv::Mat second = viewWith(facade, car, cv::Scalar(30, 30, 200), 2);
    second.convertTo(second, -1, 0.85);
    const cv::Matx23d shift(1.0, 0.0, 1.4, 0.0, 1.0, -0.6);
    cv::warpAffine(second, second, shift, second.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);

    const fs::path dir = cw::test::scratchDirectory("MergeViews");
    ASSERT_TRUE(cv::imwrite((dir / "first.png").string(), first));
    ASSERT_TRUE(cv::imwrite((dir / "second.png").string(), second));
    std::ofstream(dir / "graph.json") << R"({"nodes": [
        {"id": "a", "op": "load", "file": "first.png"}, {"id": "b", "op": "load", "file": "second.png"},
        {"id": "m", "op": "merge", "inputs": ["a", "b"]}, {"id": "s", "op": "save", "input": "m", "file": "merged.png"}]})";
    cw::textures::runTextureGraph(dir / "graph.json");
    const cv::Mat merged = cv::imread((dir / "merged.png").string(), cv::IMREAD_COLOR);
    ASSERT_EQ(merged.size(), facade.size());

    // The best a single view does is outside its own occluder (the first: it is registered).
    cv::Mat outsideTree(facade.size(), CV_8U, cv::Scalar(255));
    cv::ellipse(outsideTree, (tree.tl() + tree.br()) / 2, tree.size() / 2 + cv::Size(3, 3), 0.0, 0.0, 360.0, cv::Scalar(0), cv::FILLED);
    const double bestSingle = cw::test::psnr(first, facade, outsideTree);
    // Away from the border the registration's resampling cannot fill.
    cv::Mat inner(facade.size(), CV_8U, cv::Scalar(0));
    inner(cv::Rect(4, 4, facade.cols - 8, facade.rows - 8)).setTo(255);
    const double mergedQuality = cw::test::psnr(merged, facade, inner);
    EXPECT_GE(mergedQuality, bestSingle);
    // Neither occluder is left: the merged image matches the facade inside both.
    cv::Mat inTree(facade.size(), CV_8U, cv::Scalar(0)), inCar(facade.size(), CV_8U, cv::Scalar(0));
    cv::ellipse(inTree, (tree.tl() + tree.br()) / 2, tree.size() / 2, 0.0, 0.0, 360.0, cv::Scalar(255), cv::FILLED);
    cv::ellipse(inCar, (car.tl() + car.br()) / 2, car.size() / 2, 0.0, 0.0, 360.0, cv::Scalar(255), cv::FILLED);
    EXPECT_GE(cw::test::psnr(merged, facade, inTree), 30.0) << "the tree is gone";
    EXPECT_GE(cw::test::psnr(merged, facade, inCar), 30.0) << "the car is gone";
    std::printf("merge: %.1f dB (best single view outside its occluder %.1f dB)\n", mergedQuality, bestSingle);
}

TEST(MergeViews, ThreeViewsTakeTheMedianConsensus) {
    CW_REQUIRE_TEST_DATA(source, "textures/Facade005/Facade005_Color.jpg");
    cv::Mat facade = cv::imread(source.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(facade.empty());
    cv::resize(facade, facade, cv::Size(480, 360), 0, 0, cv::INTER_AREA);
    // One occluder per view, apart: every pixel is clean in at least two views.
    const std::array<cv::Rect, 3> occluders{cv::Rect(20, 100, 130, 200), cv::Rect(170, 60, 130, 200), cv::Rect(320, 140, 130, 180)};
    const fs::path dir = cw::test::scratchDirectory("MergeViews.Three");
    std::string loads;
    for (int k = 0; k < 3; ++k) {
        const std::string name = "view" + std::to_string(k) + ".png";
        ASSERT_TRUE(cv::imwrite((dir / name).string(), viewWith(facade, occluders[static_cast<std::size_t>(k)],
                                                                cv::Scalar(60.0 * k, 200.0 - 60.0 * k, 90), 10 + k)));
        loads += R"({"id": "v)" + std::to_string(k) + R"(", "op": "load", "file": ")" + name + R"("}, )";
    }
    std::ofstream(dir / "graph.json") << R"({"nodes": [)" << loads << R"(
        {"id": "m", "op": "merge", "inputs": ["v0", "v1", "v2"]}, {"id": "s", "op": "save", "input": "m", "file": "merged.png"}]})";
    cw::textures::runTextureGraph(dir / "graph.json");
    const cv::Mat merged = cv::imread((dir / "merged.png").string(), cv::IMREAD_COLOR);
    ASSERT_EQ(merged.size(), facade.size());
    for (const cv::Rect& occluder : occluders) {
        cv::Mat inside(facade.size(), CV_8U, cv::Scalar(0));
        cv::ellipse(inside, (occluder.tl() + occluder.br()) / 2, occluder.size() / 2, 0.0, 0.0, 360.0, cv::Scalar(255), cv::FILLED);
        EXPECT_GE(cw::test::psnr(merged, facade, inside), 30.0) << "occluder at " << occluder;
    }
}

}  // namespace
