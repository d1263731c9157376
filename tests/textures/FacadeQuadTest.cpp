// The facade quad proposal (FacadeQuad.h) on synthetic facades with known corners and on real
// photos, where the test measures what the quad does: rectified through it, the building's
// verticals stand upright.
#include <cw/textures/FacadeQuad.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <glm/geometric.hpp>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "SyntheticFacade.h"
#include "TestData.h"

namespace {

using cw::textures::FacadeQuadProposal;
using cw::textures::PhotoPixels;
using cw::textures::proposeFacadeQuad;
using cw::textures::Quad_px;

PhotoPixels pixelsOf(const cv::Mat& bgr) {
    PhotoPixels photo;
    photo.width_px = bgr.cols;
    photo.height_px = bgr.rows;
    photo.rgba.resize(static_cast<std::size_t>(bgr.total()) * 4);
    cv::Mat rgba(bgr.rows, bgr.cols, CV_8UC4, photo.rgba.data());
    cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
    return photo;
}

double worstCornerError_px(const Quad_px& proposed, const std::array<cv::Point2d, 4>& truth) {
    double worst = 0.0;
    for (std::size_t i = 0; i < 4; ++i) worst = std::max(worst, std::hypot(proposed[i].x - truth[i].x, proposed[i].y - truth[i].y));
    return worst;
}

TEST(FacadeQuad, FindsASyntheticFacadeOnAClutteredBackground) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Facade005/Facade005_Color.jpg");
    const cw::test::SyntheticFacade facade =
        cw::test::drawSyntheticFacade(cv::imread(texture.string()), cv::Size(1600, 1200), cw::test::kLookingUpQuad_px);
    const std::optional<FacadeQuadProposal> proposal = proposeFacadeQuad(pixelsOf(facade.bgr));
    ASSERT_TRUE(proposal);
    const double error_px = worstCornerError_px(proposal->corners_px, facade.corners_px);
    std::cout << "synthetic Facade005: worst corner error " << error_px << " px, " << proposal->segmentCount << " segments\n";
    EXPECT_LT(error_px, 3.0);
    // Looking up: the verticals meet far above the image, the horizontals far to a side.
    ASSERT_NE(proposal->verticalVanishing_px.z, 0.0);
    EXPECT_LT(proposal->verticalVanishing_px.y / proposal->verticalVanishing_px.z, -2000.0);
}

TEST(FacadeQuad, OneClickOnAPlainFacadeFindsItsEdges) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Plaster002/Plaster002_Color.jpg");
    const cw::test::SyntheticFacade facade =
        cw::test::drawSyntheticFacade(cv::imread(texture.string()), cv::Size(1600, 1200), cw::test::kLookingUpQuad_px, 7);
    const std::optional<FacadeQuadProposal> proposal = proposeFacadeQuad(pixelsOf(facade.bgr), glm::dvec2(800.0, 600.0));
    ASSERT_TRUE(proposal);
    const double error_px = worstCornerError_px(proposal->corners_px, facade.corners_px);
    std::cout << "synthetic Plaster002, one click: worst corner error " << error_px << " px\n";
    EXPECT_LT(error_px, 3.0);
}

TEST(FacadeQuad, ABlankImageHasNoProposal) {
    const cv::Mat grey(300, 400, CV_8UC3, cv::Scalar::all(128));
    EXPECT_FALSE(proposeFacadeQuad(pixelsOf(grey)));
}

TEST(FacadeQuad, ConvexClockwiseQuadsOnly) {
    const Quad_px square{glm::dvec2(0, 0), glm::dvec2(10, 0), glm::dvec2(10, 10), glm::dvec2(0, 10)};
    EXPECT_TRUE(cw::textures::isClockwiseConvexQuad(square));
    EXPECT_FALSE(cw::textures::isClockwiseConvexQuad({square[0], square[3], square[2], square[1]}));  // anticlockwise
    EXPECT_FALSE(cw::textures::isClockwiseConvexQuad({square[0], square[2], square[1], square[3]}));  // crossed
}

// The length-weighted median of how far the near-vertical LSD segments of `grey` lean, in degrees.
double medianLean_deg(const cv::Mat& grey) {
    std::vector<cv::Vec4f> segments;
    cv::createLineSegmentDetector(cv::LSD_REFINE_STD)->detect(grey, segments);
    std::vector<std::pair<double, double>> leans;  // degrees, length
    double total = 0.0;
    for (const cv::Vec4f& s : segments) {
        const double dx = s[2] - s[0], dy = s[3] - s[1], length = std::hypot(dx, dy);
        const double lean_deg = std::atan2(std::abs(dx), std::abs(dy)) * 180.0 / std::numbers::pi;
        if (length < 0.03 * std::max(grey.cols, grey.rows) || lean_deg > 20.0) continue;
        leans.emplace_back(lean_deg, length);
        total += length;
    }
    std::sort(leans.begin(), leans.end());
    double sum = 0.0;
    for (const auto& [lean_deg, length] : leans)
        if ((sum += length) >= 0.5 * total) return lean_deg;
    return 90.0;
}

// Real photos: a proposal whose sides follow the vertical vanishing point, and that makes the
// building's verticals upright when the photo is rectified through it.
void expectUprightThroughProposal(const std::filesystem::path& file) {
    const cv::Mat bgr = cv::imread(file.string());
    ASSERT_FALSE(bgr.empty()) << file;
    const std::optional<FacadeQuadProposal> proposal = proposeFacadeQuad(pixelsOf(bgr));
    ASSERT_TRUE(proposal) << file;
    const Quad_px& q = proposal->corners_px;
    // The left (LL to UL) and right (LR to UR) sides point at the vertical vanishing point.
    const glm::dvec3 v = proposal->verticalVanishing_px;
    double worstSide_deg = 0.0;
    for (const auto& [from, to] : {std::pair{q[3], q[0]}, std::pair{q[2], q[1]}}) {
        const glm::dvec2 side = to - from, mid = 0.5 * (from + to);
        const glm::dvec2 toward(v.x - mid.x * v.z, v.y - mid.y * v.z);
        const double sine = std::abs(side.x * toward.y - side.y * toward.x) / (glm::length(side) * glm::length(toward));
        worstSide_deg = std::max(worstSide_deg, std::asin(std::min(1.0, sine)) * 180.0 / std::numbers::pi);
    }
    const double area_px = 0.5 * std::abs((q[2].x - q[0].x) * (q[3].y - q[1].y) - (q[3].x - q[1].x) * (q[2].y - q[0].y));
    const double width_px = 0.5 * (glm::length(q[1] - q[0]) + glm::length(q[2] - q[3]));
    const double height_px = 0.5 * (glm::length(q[3] - q[0]) + glm::length(q[2] - q[1]));
    const cv::Size rectifiedSize(static_cast<int>(width_px), static_cast<int>(height_px));
    const cv::Point2f from[4] = {cv::Point2f(float(q[0].x), float(q[0].y)), cv::Point2f(float(q[1].x), float(q[1].y)),
                                 cv::Point2f(float(q[2].x), float(q[2].y)), cv::Point2f(float(q[3].x), float(q[3].y))};
    const cv::Point2f to[4] = {{0, 0}, {float(rectifiedSize.width), 0}, {float(rectifiedSize.width), float(rectifiedSize.height)},
                               {0, float(rectifiedSize.height)}};
    cv::Mat grey, rectified;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    cv::warpPerspective(grey, rectified, cv::getPerspectiveTransform(from, to), rectifiedSize, cv::INTER_AREA);
    const double before_deg = medianLean_deg(grey), after_deg = medianLean_deg(rectified);
    std::cout << file.filename().string() << ": quad covers " << 100.0 * area_px / double(bgr.total())
              << " % of the photo, sides off the vertical vanishing point by " << worstSide_deg
              << " deg at most; median lean of the verticals " << before_deg << " deg in the photo, " << after_deg
              << " deg rectified\n";
    EXPECT_LT(worstSide_deg, 0.5);
    EXPECT_GT(area_px, 0.05 * double(bgr.total()));
    EXPECT_LT(after_deg, 1.0);
}

TEST(FacadeQuad, LookingUpAtABuildingTheVerticalsComeOutUpright) {
    CW_REQUIRE_TEST_DATA(photo, "facades/lensfun_DSC03194.jpg");
    expectUprightThroughProposal(photo);
}

TEST(FacadeQuad, SceauxCastleTheVerticalsComeOutUpright) {
    CW_REQUIRE_TEST_DATA(photo, "facades/sceaux_castle_100_7100.jpg");
    expectUprightThroughProposal(photo);
}

}  // namespace
