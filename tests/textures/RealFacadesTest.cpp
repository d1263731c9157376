// Real photos through the texture graph (issue 14): three views of the Château de Sceaux's central
// facade (openMVG's Sceaux Castle images, their camera matrix) rectify and merge into one texture
// whose window rows are straight and whose views agree after registration; a photo taken looking
// up at a modern facade (lensfun's calibration tutorial) rectifies to vertical window columns.
//
// The corners were picked by hand on the photos (the pavilions' drainpipes or quoins left and
// right, the top of the dentil frieze under the roof, the top of the ground floor's sill band), so
// they are good to a few pixels: merge's registration takes up the rest.
#include <cw/textures/TextureGraph.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cw/tracking/CameraModel.h>

#include "TestData.h"

namespace {

namespace fs = std::filesystem;
using cw::textures::runTextureGraph;

constexpr double kPi = 3.14159265358979323846;

void writeText(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

struct Segment {
    double length_px;
    double angle_deg;  ///< from the image's x axis, in (-90, 90]
};

// Line segments (OpenCV's LSD) at least `minLength_px` long.
std::vector<Segment> segmentsOf(const cv::Mat& image, double minLength_px) {
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::Vec4f> lines;
    cv::createLineSegmentDetector()->detect(grey, lines);
    std::vector<Segment> segments;
    for (const cv::Vec4f& l : lines) {
        const double dx = l[2] - l[0], dy = l[3] - l[1];
        const double length = std::hypot(dx, dy);
        if (length < minLength_px) continue;
        double angle = std::atan2(dy, dx) * 180.0 / kPi;
        if (angle <= -90.0) angle += 180.0;
        if (angle > 90.0) angle -= 180.0;
        segments.push_back({length, angle});
    }
    return segments;
}

// How far the near-horizontal (|angle| < 20°) or near-vertical segments lean: median and largest, degrees.
struct Lean {
    std::size_t count = 0;
    double median_deg = 0.0, largest_deg = 0.0;
};
Lean leanOf(const std::vector<Segment>& segments, bool vertical);

// The lean of `image`'s long lines (printed, for the note), horizontal or vertical.
Lean measuredLean(const char* what, const cv::Mat& image, double minLength_px, bool vertical) {
    const Lean lean = leanOf(segmentsOf(image, minLength_px), vertical);
    std::printf("%s: %zu %s lines over %.0f px, lean median %.2f deg, largest %.2f deg\n", what, lean.count,
                vertical ? "vertical" : "horizontal", minLength_px, lean.median_deg, lean.largest_deg);
    return lean;
}

Lean leanOf(const std::vector<Segment>& segments, bool vertical) {
    std::vector<double> leans;
    for (const Segment& s : segments) {
        const double lean = vertical ? 90.0 - std::abs(s.angle_deg) : std::abs(s.angle_deg);
        if (lean < 20.0) leans.push_back(lean);
    }
    Lean lean;
    lean.count = leans.size();
    if (leans.empty()) return lean;
    std::sort(leans.begin(), leans.end());
    lean.median_deg = leans[leans.size() / 2];
    lean.largest_deg = leans.back();
    return lean;
}

std::string cornersJson(const std::array<cv::Point2d, 4>& corners) {
    std::string json = "[";
    for (const cv::Point2d& c : corners) json += (json.size() > 1 ? ", [" : "[") + std::to_string(c.x) + ", " + std::to_string(c.y) + "]";
    return json + "]";
}

TEST(RealFacades, ThreeViewsOfSceauxCastleMergeIntoOneFacadeWithStraightWindowRows) {
    const std::array<std::string, 3> names{"sceaux_castle_100_7103", "sceaux_castle_100_7100", "sceaux_castle_100_7107"};
    std::vector<fs::path> photos;
    for (const std::string& name : names) {
        CW_REQUIRE_TEST_DATA(photo, "facades/" + name + ".jpg");
        photos.push_back(photo);
    }
    CW_REQUIRE_TEST_DATA(matrixFile, "facades/sceaux_castle_K.txt");
    // The nearly frontal view first: the others are registered onto it.
    const std::array<std::array<cv::Point2d, 4>, 3> corners{{
        {{{652, 1021}, {2082, 1059}, {2107, 1633}, {630, 1619}}},
        {{{882, 961}, {2162, 1095}, {2185, 1677}, {864, 1673}}},
        {{{817, 1155}, {2305, 1103}, {2325, 1785}, {773, 1747}}},
    }};
    const fs::path dir = cw::test::scratchDirectory("RealFacades.Sceaux");
    // K.txt is the matrix alone: the camera of calibrate camera's format, without distortion.
    std::ifstream matrix(matrixFile);
    double K[9];
    for (double& k : K) ASSERT_TRUE(matrix >> k);
    cw::tracking::CameraIntrinsics camera;
    camera.width = 2832;
    camera.height = 2128;
    camera.fx = K[0];
    camera.fy = K[4];
    camera.cx = K[2];
    camera.cy = K[5];
    cw::tracking::writeCameraJson(dir / "camera.json", camera);

    std::string nodes, views;
    for (std::size_t i = 0; i < 3; ++i) {
        const std::string id = std::to_string(i);
        nodes += R"({"id": "p)" + id + R"(", "op": "load", "file": ")" + photos[i].string() + R"("},
            {"id": "u)" + id + R"(", "op": "undistort", "input": "p)" + id + R"(", "camera": "camera.json"},
            {"id": "r)" + id + R"(", "op": "rectify", "input": "u)" + id + R"(", "corners_px": )" + cornersJson(corners[i]) +
                 R"(, "size_m": [28, 12], "px_per_m": 50},
            {"id": "s)" + id + R"(", "op": "save", "input": "r)" + id + R"(", "file": "view)" + id + R"(.png"},)";
        views += (i ? ", \"r" : "\"r") + id + "\"";
    }
    writeText(dir / "graph.json", R"({"nodes": [)" + nodes + R"(
        {"id": "m", "op": "merge", "inputs": [)" + views + R"(]},
        {"id": "s", "op": "save", "input": "m", "file": "facade.png"}]})");
    const cw::textures::TextureGraphRun run = runTextureGraph(dir / "graph.json");

    // The views agree once registered: far better than as rectified from the hand-picked corners
    // (the correlation compared the way registration measures it, on grey copies of 1024 px, blurred).
    const auto merge = std::find_if(run.nodes.begin(), run.nodes.end(), [](const auto& n) { return n.id == "m"; });
    ASSERT_NE(merge, run.nodes.end());
    ASSERT_EQ(merge->registrationCorrelation.size(), 2u);
    const auto reduced = [&](int view) {
        cv::Mat grey = cv::imread((dir / ("view" + std::to_string(view) + ".png")).string(), cv::IMREAD_GRAYSCALE), small;
        cv::resize(grey, small, cv::Size(1024, 439), 0, 0, cv::INTER_AREA);
        small.convertTo(small, CV_32F);
        cv::GaussianBlur(small, small, cv::Size(0, 0), 1.0);
        return small;
    };
    const cv::Mat frontal = reduced(0);
    for (std::size_t i = 0; i < 2; ++i) {
        cv::Mat correlation;
        cv::matchTemplate(frontal, reduced(static_cast<int>(i) + 1), correlation, cv::TM_CCOEFF_NORMED);
        const double unregistered = correlation.at<float>(0, 0);
        std::printf("view %zu onto the frontal view: correlation %.3f as rectified, %.3f registered; gain %.3f\n", i + 1,
                    unregistered, merge->registrationCorrelation[i], merge->exposureGain[i + 1]);
        // The sun on the glass and the facade's relief (recessed windows, a projecting centre)
        // differ between the views, which no homography fits: the correlation stays moderate.
        EXPECT_GT(merge->registrationCorrelation[i], 0.55) << "view " << i + 1;
        EXPECT_GT(merge->registrationCorrelation[i], unregistered + 0.08) << "view " << i + 1;
    }

    const cv::Mat facade = cv::imread((dir / "facade.png").string(), cv::IMREAD_COLOR);
    ASSERT_EQ(facade.size(), cv::Size(1400, 600));
    // Window rows: the sills, lintels and string courses are long horizontal lines.
    const Lean rows = measuredLean("merged facade", facade, 100.0, false);
    EXPECT_GE(rows.count, 10u);
    EXPECT_LT(rows.median_deg, 0.5);
    EXPECT_LT(rows.largest_deg, 1.5);
    // The oblique photo itself, for comparison: its rows converge.
    const cv::Mat oblique = cv::imread(photos[1].string(), cv::IMREAD_COLOR);
    const Lean photoRows = measuredLean("oblique photo", oblique(cv::Rect(864, 961, 1321, 716)), 100.0, false);
    EXPECT_GT(photoRows.largest_deg, 4.0) << "the photo's rows must lean, or this proves nothing";
}

TEST(RealFacades, APhotoLookingUpRectifiesToVerticalWindowColumns) {
    CW_REQUIRE_TEST_DATA(photo, "facades/lensfun_DSC03194.jpg");
    const fs::path dir = cw::test::scratchDirectory("RealFacades.LookingUp");
    // One storey of glazing: between the band under the upper windows and the sill over the brick
    // ground floor, from the leftmost to the rightmost whole mullion (intersections of the lines
    // LSD finds along them).
    writeText(dir / "graph.json", R"({"nodes": [
        {"id": "p", "op": "load", "file": ")" + photo.string() + R"("},
        {"id": "r", "op": "rectify", "input": "p", "corners_px": [[27.1, 107.9], [332.7, 72.5], [365.7, 163.3], [12.0, 204.5]],
         "size_m": [16, 4], "px_per_m": 40},
        {"id": "s", "op": "save", "input": "r", "file": "storey.png"}]})");
    runTextureGraph(dir / "graph.json");
    const cv::Mat storey = cv::imread((dir / "storey.png").string(), cv::IMREAD_COLOR);
    ASSERT_EQ(storey.size(), cv::Size(640, 160));
    const Lean columns = measuredLean("rectified storey", storey, 40.0, true);
    EXPECT_GE(columns.count, 5u);
    EXPECT_LT(columns.median_deg, 1.0);
    EXPECT_LT(columns.largest_deg, 3.0);
    const cv::Mat original = cv::imread(photo.string(), cv::IMREAD_COLOR);
    const Lean photoColumns = measuredLean("the photo", original(cv::Rect(12, 72, 354, 133)), 40.0, true);
    EXPECT_GT(photoColumns.median_deg, 5.0) << "the photo's columns must lean, or this proves nothing";
}

}  // namespace
