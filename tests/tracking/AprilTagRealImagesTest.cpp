// The AprilTag detector and pose solver on real photos: libapriltag's own expected detections
// (NASA Swarmathon, tag36h11), yac's detections of a Kalibr-style AprilGrid (the calibration's
// target), and the detection rate `citywall bench tracking` reports.

#include <cw/tracking/AprilTagTracker.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "TestData.h"
#include "ThrownError.h"

namespace {

using cw::test::thrownMessage;

using namespace cw::tracking;

GrayImageView viewOf(const cv::Mat& gray) {
    return {gray.cols, gray.rows, static_cast<int>(gray.step[0]), gray.ptr<std::uint8_t>()};
}

struct ExpectedTag {
    int id;
    std::array<glm::dvec2, 4> corners_px;
};

std::vector<ExpectedTag> readExpected(const std::filesystem::path& path) {
    std::vector<ExpectedTag> tags;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        ExpectedTag tag{};
        double c[8];
        if (std::sscanf(line.c_str(), "%d, (%lf %lf), (%lf %lf), (%lf %lf), (%lf %lf)", &tag.id, &c[0], &c[1], &c[2],
                        &c[3], &c[4], &c[5], &c[6], &c[7]) != 9)
            continue;
        // The file has libapriltag's own pixel convention (pixel centres at +0.5); the detector
        // reports OpenCV's (centres at integers).
        for (int i = 0; i < 4; ++i) tag.corners_px[i] = {c[2 * i] - 0.5, c[2 * i + 1] - 0.5};
        tags.push_back(tag);
    }
    return tags;
}

glm::dvec2 centreOf(const std::array<glm::dvec2, 4>& corners) {
    return 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
}

class NasaSwarmathonPhotos : public ::testing::TestWithParam<const char*> {};

// The .detections.txt files are libapriltag's expected output (its test_detection.c: quad
// decimation 1, no edge refinement, 2 bits corrected) with the corners in the detector's order.
TEST_P(NasaSwarmathonPhotos, DetectionsMatchLibapriltagsExpectedCornersWithinOnePixel) {
    CW_REQUIRE_TEST_DATA(image, std::string("apriltag/nasa_swarmathon_") + GetParam() + ".jpg");
    CW_REQUIRE_TEST_DATA(expectedPath, std::string("apriltag/nasa_swarmathon_") + GetParam() + ".detections.txt");
    const std::vector<ExpectedTag> expected = readExpected(expectedPath);
    ASSERT_FALSE(expected.empty());
    const cv::Mat gray = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty());
    AprilTagDetector detector({.threads = 2, .quadDecimate = 1.0f, .refineEdges = false, .maxHamming = 2});
    const auto detections = detector.detect(viewOf(gray));
    double worst_px = 0.0;
    for (const ExpectedTag& tag : expected) {
        const AprilTagDetection* match = nullptr;
        for (const AprilTagDetection& detection : detections)
            if (detection.id == tag.id && glm::length(centreOf(detection.corners_px) - centreOf(tag.corners_px)) < 3.0)
                match = &detection;
        if (!match) {
            ADD_FAILURE() << "no detection of id " << tag.id << " near " << centreOf(tag.corners_px).x << ", "
                          << centreOf(tag.corners_px).y;
            continue;
        }
        for (int i = 0; i < 4; ++i) worst_px = std::max(worst_px, glm::length(match->corners_px[i] - tag.corners_px[i]));
    }
    EXPECT_LT(worst_px, 1.0);
    EXPECT_EQ(detections.size(), expected.size());
    std::printf("%s: %zu detections, %zu expected, worst corner %.3f px\n", GetParam(), detections.size(),
                expected.size(), worst_px);
}

INSTANTIATE_TEST_SUITE_P(Photos, NasaSwarmathonPhotos,
                         ::testing::Values("33369213973_9d9bb4cc96_c", "34085369442_304b6bafd9_c",
                                           "34139872896_defdb2f8d9_c"));

// yac's (Kalibr's) AprilGrid: 6x6 tags of 8.8 cm, 0.3 of that apart, ids row by row. Its grid
// frame has y up and the tag's corner 0 at its own origin, so each tag is turned half a turn
// about x against the grid.
struct GridCorner {
    int id, corner;
    glm::dvec2 p_px;
    glm::dvec3 p_grid;
};

// yac's detections: ts,tag_rows,tag_cols,tag_size,tag_spacing,kp_x,kp_y,p_x,p_y,p_z,tag_id,corner_idx
std::vector<GridCorner> readGridCorners(const std::filesystem::path& path) {
    std::vector<GridCorner> corners;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream fields(line);
        double values[12];
        for (double& value : values) fields >> value;
        if (!fields) continue;
        corners.push_back({static_cast<int>(values[10]), static_cast<int>(values[11]), {values[5], values[6]},
                           {values[7], values[8], values[9]}});
    }
    return corners;
}

std::vector<std::filesystem::path> yacFrames(const std::filesystem::path& directory) {
    std::vector<std::filesystem::path> images;
    for (const auto& entry : std::filesystem::directory_iterator(directory))
        if (entry.path().extension() == ".jpg") images.push_back(entry.path());
    std::sort(images.begin(), images.end());
    return images;
}

// The calibration's use: Kalibr-style grid tags (2-cell border) found with yac's corners, in the
// same corner order, and the grid body reproducing yac's object points.
TEST(AprilTagDetector, AprilGridCornersMatchYacsDetections) {
    CW_REQUIRE_TEST_DATA(directory, "apriltag/yac_mocap_d435i/cam0");
    CW_REQUIRE_TEST_DATA(detectionsDirectory, "apriltag/yac_mocap_d435i/grid0_detections");
    const auto images = yacFrames(directory);
    ASSERT_EQ(images.size(), 30u);
    const AprilTagBody grid = aprilGridBody(6, 6, 0.088, 0.3);
    AprilTagDetector detector({.threads = 2, .quadDecimate = 1.0f, .borderCells = 2});
    std::size_t expectedTags = 0, matchedTags = 0;
    std::vector<double> distances_px;
    for (const auto& image : images) {
        const auto expected = readGridCorners(detectionsDirectory / (image.stem().string() + ".csv"));
        expectedTags += expected.size() / 4;
        EXPECT_FALSE(expected.empty()) << image;
        const cv::Mat gray = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
        const auto detections = detector.detect(viewOf(gray));
        for (const GridCorner& corner : expected) {
            const AprilTagOnBody* tag = grid.find(corner.id);
            if (!tag) {
                ADD_FAILURE() << "yac lists tag " << corner.id << ", not on a 6x6 grid";
                continue;
            }
            const auto cornerHalf = 0.5 * tag->size_m;
            const glm::dvec3 corners_tag[4] = {
                {-cornerHalf, cornerHalf, 0}, {cornerHalf, cornerHalf, 0}, {cornerHalf, -cornerHalf, 0}, {-cornerHalf, -cornerHalf, 0}};
            EXPECT_LT(glm::length(tag->T_body_tag.apply(corners_tag[corner.corner]) - corner.p_grid), 1e-6);
            const auto found = std::find_if(detections.begin(), detections.end(),
                                            [&](const AprilTagDetection& d) { return d.id == corner.id; });
            if (found == detections.end()) continue;
            distances_px.push_back(glm::length(found->corners_px[corner.corner] - corner.p_px));
            if (corner.corner == 0) ++matchedTags;
        }
    }
    ASSERT_FALSE(distances_px.empty());
    std::sort(distances_px.begin(), distances_px.end());
    const double median_px = distances_px[distances_px.size() / 2];
    const double p95_px = distances_px[distances_px.size() * 95 / 100];
    std::printf("AprilGrid: %zu of %zu tags found; corner distance to yac's: median %.2f px, 95%% %.2f px, max %.2f px\n",
                matchedTags, expectedTags, median_px, p95_px, distances_px.back());
    EXPECT_GT(matchedTags, expectedTags * 8 / 10);
    EXPECT_LT(median_px, 0.5);
    // A few corners differ by up to ~6 px: the grid's small black squares touch the tags'
    // corners, which bends libapriltag's border lines there, while yac refines each corner
    // with cv::cornerSubPix. Calibration should refine AprilGrid corners the same way.
    EXPECT_LT(p95_px, 1.5);
}

// The figure `citywall bench tracking` reports, here on the real 640x480 AprilGrid frames. Only
// correctness is asserted: timing on a shared machine is no test.
TEST(AprilTagTracker, RateMeasurementOnRealFrames) {
    CW_REQUIRE_TEST_DATA(directory, "apriltag/yac_mocap_d435i/cam0");
    const auto images = yacFrames(directory);
    ASSERT_EQ(images.size(), 30u);
    // The D435i colour camera's nominal 640x480 intrinsics (the data set gives none).
    CameraIntrinsics camera;
    camera.width = 640, camera.height = 480;
    camera.fx = camera.fy = 615.0, camera.cx = 320.0, camera.cy = 240.0;
    AprilTagDetectorSettings settings = headTrackerDetectorSettings();
    settings.borderCells = 2;
    const AprilTagRate rate = measureAprilTagRate(images, camera, aprilGridBody(6, 6, 0.088, 0.3), settings, 2);
    EXPECT_EQ(rate.frames, 60u);
    EXPECT_GT(rate.detections, 60u * 25u);  // most of the 36 grid tags in every frame
    EXPECT_EQ(rate.poses, 60u);
    std::printf("detect %.2f ms + pose %.3f ms per 640x480 frame: %.0f Hz (%.1f tags per frame)\n", rate.detect_ms,
                rate.pose_ms, rate.rate_hz, static_cast<double>(rate.detections) / static_cast<double>(rate.frames));
    const std::vector<std::filesystem::path> missing{directory / "absent.jpg"};
    EXPECT_EQ(thrownMessage([&] { measureAprilTagRate(missing, camera, aprilGridBody(6, 6, 0.088, 0.3), settings, 1); }),
              (directory / "absent.jpg").string() + ": image not found");
}

}  // namespace
