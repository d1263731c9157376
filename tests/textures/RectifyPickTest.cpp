// What `texture pick` reads from and writes into a graph (RectifyPick.h): the rectify node, the
// image its corners refer to (undistorted where its input is), and corners written back so that
// nothing else in the file changes and `texture run` takes it.
#include <cw/textures/RectifyPick.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cw/tracking/CameraModel.h>

#include "TestData.h"
#include "ThrownError.h"

namespace {

namespace fs = std::filesystem;
using cw::test::thrownMessage;
using cw::textures::Quad_px;

std::string readText(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// A 320 x 240 photo of a checkerboard (so undistortion visibly moves its edges), a camera with
// barrel distortion, and a graph load -> undistort -> rectify (no corners yet) -> save.
fs::path writeGraph(const fs::path& dir) {
    cv::Mat photo(240, 320, CV_8UC3);
    for (int y = 0; y < photo.rows; ++y)
        for (int x = 0; x < photo.cols; ++x) photo.at<cv::Vec3b>(y, x) = ((x / 20 + y / 20) % 2) ? cv::Vec3b(230, 230, 230) : cv::Vec3b(20, 40, 60);
    EXPECT_TRUE(cv::imwrite((dir / "photo.png").string(), photo));
    cw::tracking::CameraIntrinsics camera;
    camera.width = 320;
    camera.height = 240;
    camera.fx = camera.fy = 300.0;
    camera.cx = 160.0;
    camera.cy = 120.0;
    camera.distortion = {-0.25, 0.08, 0.0, 0.0, 0.0};
    cw::tracking::writeCameraJson(dir / "camera.json", camera);
    std::ofstream(dir / "graph.json") << R"({"nodes": [
        {"id": "photo", "op": "load", "file": "photo.png"},
        {"id": "straight", "op": "undistort", "input": "photo", "camera": "camera.json"},
        {"id": "front", "op": "rectify", "input": "straight", "size_m": [4, 3], "px_per_m": 20, "comment": "the shop"},
        {"id": "out", "op": "save", "input": "front", "file": "front.png"}]})";
    return dir / "graph.json";
}

const Quad_px kQuad{glm::dvec2(40.25, 30.5), glm::dvec2(280.0, 36.0), glm::dvec2(270.125, 200.0), glm::dvec2(50.0, 210.0)};

TEST(RectifyPick, ReadsTheNodeAndShowsItsUndistortedInput) {
    const fs::path dir = cw::test::scratchDirectory("RectifyPick.Read");
    const fs::path graph = writeGraph(dir);
    const cw::textures::RectifyPick pick = cw::textures::readRectifyPick(graph, "front");
    EXPECT_EQ(pick.inputId, "straight");
    EXPECT_FALSE(pick.corners_px);
    EXPECT_DOUBLE_EQ(pick.size_m[0], 4.0);
    ASSERT_EQ(pick.photos.size(), 1u);
    EXPECT_TRUE(fs::equivalent(pick.photos.front(), dir / "photo.png"));

    const cw::textures::PhotoPixels raw = cw::textures::loadPhoto(dir / "photo.png");
    const cw::textures::PhotoPixels shown = cw::textures::nodeResult(graph, pick.inputId);
    ASSERT_EQ(shown.width_px, 320);
    ASSERT_EQ(shown.height_px, 240);
    EXPECT_NE(shown.rgba, raw.rgba);  // undistorted, not the photo as taken
    // A second look comes from the cache, to the byte.
    EXPECT_EQ(cw::textures::nodeResult(graph, pick.inputId).rgba, shown.rgba);
    EXPECT_EQ(cw::textures::nodeResult(graph, "photo").rgba, raw.rgba);

    EXPECT_NE(thrownMessage([&] { cw::textures::readRectifyPick(graph, "straight"); }).find("is no rectify node"), std::string::npos);
    EXPECT_NE(thrownMessage([&] { cw::textures::readRectifyPick(graph, "nothing"); }).find("no node 'nothing'"), std::string::npos);
}

TEST(RectifyPick, WritesOnlyTheCornersAndTheGraphThenRuns) {
    const fs::path dir = cw::test::scratchDirectory("RectifyPick.Write");
    const fs::path graph = writeGraph(dir);
    // Unpicked, the graph does not run, and says what to do.
    EXPECT_NE(thrownMessage([&] { cw::textures::runTextureGraph(graph); }).find("missing \"corners_px\" (pick them"), std::string::npos);

    cw::textures::writeRectifyCorners(graph, "front", kQuad);
    const nlohmann::ordered_json written = nlohmann::ordered_json::parse(readText(graph));
    const nlohmann::ordered_json& front = written["nodes"][2];
    std::vector<std::string> keys;
    for (const auto& [key, value] : front.items()) keys.push_back(key);
    EXPECT_EQ(keys, (std::vector<std::string>{"id", "op", "input", "size_m", "px_per_m", "comment", "corners_px"}));
    EXPECT_EQ(front["corners_px"].dump(), "[[40.25,30.5],[280.0,36.0],[270.13,200.0],[50.0,210.0]]");
    EXPECT_EQ(written["nodes"][3].dump(), R"({"id":"out","op":"save","input":"front","file":"front.png"})");
    const cw::textures::RectifyPick reread = cw::textures::readRectifyPick(graph, "front");
    ASSERT_TRUE(reread.corners_px);
    EXPECT_DOUBLE_EQ((*reread.corners_px)[2].x, 270.13);

    const cw::textures::TextureGraphRun run = cw::textures::runTextureGraph(graph);
    EXPECT_EQ(run.written.size(), 1u);
    EXPECT_TRUE(fs::exists(dir / "front.png"));

    // A crossed quad is refused and the file stays as it was.
    const std::string before = readText(graph);
    const Quad_px crossed{kQuad[0], kQuad[2], kQuad[1], kQuad[3]};
    EXPECT_NE(thrownMessage([&] { cw::textures::writeRectifyCorners(graph, "front", crossed); }).find("node 'front' (rectify): corners_px must be a convex quad"),
              std::string::npos);
    EXPECT_EQ(readText(graph), before);
}

}  // namespace
