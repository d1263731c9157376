// `citywall model mark` as a user drives it: the real executable in a window under Xvfb on a
// rendered photo of a box from a known camera, with real X input events (XTest) drawing a segment
// along one of the box's edges, clicking the model edge, solving and writing or cancelling.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cw/photomodel/ProjectWriter.h>
#include <cw/photomodel/Projection.h>
#include <cw/tracking/CameraModel.h>

#include "CitywallRunner.h"
#include "SyntheticLandmark.h"
#include "XTestDriver.h"  // last: Xlib's macros

namespace cw::test {
namespace {

struct BoxScene {
    fs::path dir, photo, project;
    SyntheticScene scene;    // its truth holds the project's edges, without toMark
    EdgeObservation toMark;  // the true edge in p0 the tests draw (taken out of the project)
};

// The box's faces that face the camera, filled in greys over a sky and a ground.
cv::Mat renderPhoto(const SyntheticScene& scene, int photo) {
    const tracking::CameraIntrinsics k = syntheticCamera();
    const TrueCamera& camera = scene.cameras[static_cast<std::size_t>(photo)];
    cv::Mat bgr(k.height, k.width, CV_8UC3, cv::Scalar(235, 200, 160));
    const glm::dvec3 horizon = camera.toCamera(camera.centre_m + 1e4 * glm::normalize(glm::dvec3(glm::dvec2(camera.lookAt_m - camera.centre_m), 0.0)));
    const int horizon_px = std::clamp(static_cast<int>(pixelOf(k, horizon).y), 0, k.height);
    bgr(cv::Rect(0, horizon_px, k.width, k.height - horizon_px)) = cv::Scalar(90, 110, 100);
    const Project& truth = scene.truth;
    const std::vector<double> params = photomodel::initialParameters(truth);
    const std::vector<int> offsets = photomodel::parameterOffsets(truth);
    const auto frames = photomodel::blockFrames(truth, offsets, params.data());
    int shade = 0;
    for (const photomodel::Face& face : photomodel::primitiveFaces(PrimitiveType::Box)) {
        std::vector<glm::dvec3> world;
        for (int v : face) world.push_back(vec(photomodel::worldVertex(truth, offsets, frames, params.data(), 0, v)));
        const glm::dvec3 normal = glm::cross(world[1] - world[0], world[2] - world[0]);
        ++shade;
        if (glm::dot(normal, camera.centre_m - world[0]) <= 0.0) continue;
        std::vector<cv::Point> polygon;
        for (const glm::dvec3& p : world) {
            const glm::dvec2 q = pixelOf(k, camera.toCamera(p));
            // 8 bits of subpixel precision (OpenCV's pixel centres are at integers, as ours are).
            polygon.emplace_back(static_cast<int>(std::lround(q.x * 256.0)), static_cast<int>(std::lround(q.y * 256.0)));
        }
        cv::fillConvexPoly(bgr, polygon, cv::Scalar(60 + 30 * shade, 70 + 28 * shade, 80 + 25 * shade), cv::LINE_AA, 8);
    }
    return bgr;
}

// A 20 x 12 x 15 box seen by four cameras, its edges observed with 0.3 px of noise; p0 guessed at
// its true camera and rendered to p0.png, its longest edge taken out for the test to mark.
BoxScene writeBoxScene(const std::string& name) {
    BoxScene box;
    box.dir = scratchDirectory(name);
    box.scene = landmark((box.dir / "box.json").string(), ringOfCameras(40.0, 7.0, 4), {block("body", PrimitiveType::Box, {20, 12, 15})},
                         {}, {0, 0}, 0.3, 9);
    Project& project = box.scene.truth;
    for (std::size_t p = 0; p < project.photos.size(); ++p) {
        project.photos[p].image = "p" + std::to_string(p) + ".png";
        project.photos[p].guess = photomodel::PoseGuess{box.scene.cameras[p].centre_m, box.scene.cameras[p].lookAt_m};
    }
    const auto length = [](const EdgeObservation& e) { return std::hypot(e.segment_px[2] - e.segment_px[0], e.segment_px[3] - e.segment_px[1]); };
    const auto longest = std::max_element(project.edges.begin(), project.edges.end(), [&](const auto& a, const auto& b) {
        return (a.photo == 0 ? length(a) : 0.0) < (b.photo == 0 ? length(b) : 0.0);
    });
    box.toMark = *longest;
    project.edges.erase(longest);
    tracking::writeCameraJson(box.dir / "camera.json", syntheticCamera());
    box.photo = box.dir / "p0.png";
    EXPECT_TRUE(cv::imwrite(box.photo.string(), renderPhoto(box.scene, 0)));
    box.project = box.dir / "box.json";
    std::ofstream(box.project) << photomodel::projectJson(project);
    return box;
}

std::vector<std::string> markArguments(const BoxScene& box) {
    return {"model", "mark", box.photo.string(), box.project.string(), "--window-size", "1000x700"};
}

std::optional<ShownWindow> awaitMark(CitywallProcess& mark, XInput& x) { return awaitWindow(mark, x, "citywall model mark"); }

glm::dvec2 along(const EdgeObservation& e, double t) {
    return glm::mix(glm::dvec2(e.segment_px[0], e.segment_px[1]), glm::dvec2(e.segment_px[2], e.segment_px[3]), t);
}

// Draws along the true edge from 15 % to 85 % of it, then clicks its middle (where the model
// edge is too, the guess being the true camera); returns where the pointer pressed and let go.
std::array<glm::ivec2, 2> markTheEdge(XInput& x, const ShownWindow& shown, const EdgeObservation& edge) {
    const glm::ivec2 from = shown.view.screenOf(along(edge, 0.15)), to = shown.view.screenOf(along(edge, 0.85));
    drag(x, shown.window_px, from, to - from);
    x.moveTo(shown.window_px + shown.view.screenOf(along(edge, 0.5)));
    x.button(true);
    x.button(false);
    return {from, to};
}

glm::dvec2 photoOf(const ShownView& view, glm::ivec2 screen_px) { return (glm::dvec2(screen_px) - view.offset_px) / view.scale; }

TEST(ModelMarkCommand, ASegmentDrawnAlongAnEdgeAndLinkedIsWrittenIntoTheProject) {
    CW_REQUIRE_XTEST(x);
    const BoxScene box = writeBoxScene("ModelMark.Link");
    const nlohmann::json before = readJson(box.project);
    CitywallProcess mark(markArguments(box), box.dir / "mark.log");
    const std::optional<ShownWindow> shown = awaitMark(mark, x);
    ASSERT_TRUE(shown) << mark.log();
    const std::array<glm::ivec2, 2> pointer = markTheEdge(x, *shown, box.toMark);
    x.key(XK_Return);
    ASSERT_EQ(mark.awaitExit(), std::optional<int>(0)) << mark.log();

    const nlohmann::json after = readJson(box.project);
    for (const char* key : {"photos", "blocks", "fixed"}) EXPECT_EQ(after[key], before[key]) << key;
    ASSERT_EQ(after["edges"].size(), before["edges"].size() + 1) << mark.log();
    const nlohmann::json& added = after["edges"].back();
    EXPECT_EQ(added["photo"], "p0");
    EXPECT_EQ(added["block"], "body");
    EXPECT_EQ(added["edge"], nlohmann::json(box.toMark.vertices)) << added;
    for (int i = 0; i < 2; ++i) {
        const glm::dvec2 went = photoOf(shown->view, pointer[static_cast<std::size_t>(i)]);
        const glm::dvec2 written(added["segment_px"][2 * i].get<double>(), added["segment_px"][2 * i + 1].get<double>());
        EXPECT_LT(glm::length(written - went), 1.0) << added;
    }
    // And the project still solves, with the new edge in it.
    const RunResult solve = runCitywall("model solve " + quoted(box.project.string()) + " -o " + quoted((box.dir / "box.glb").string()) + " --untextured", box.dir);
    EXPECT_EQ(solve.exitCode, 0) << solve.output;
}

TEST(ModelMarkCommand, EscapeLeavesTheProjectByteForByte) {
    CW_REQUIRE_XTEST(x);
    const BoxScene box = writeBoxScene("ModelMark.Escape");
    const std::string before = readText(box.project);
    CitywallProcess mark(markArguments(box), box.dir / "mark.log");
    const std::optional<ShownWindow> shown = awaitMark(mark, x);
    ASSERT_TRUE(shown) << mark.log();
    markTheEdge(x, *shown, box.toMark);
    x.key(XK_Escape);
    EXPECT_EQ(mark.awaitExit(), std::optional<int>(2)) << mark.log();
    EXPECT_EQ(readText(box.project), before);
}

TEST(ModelMarkCommand, TheSolveKeyReportsTheNewEdgeRms) {
    CW_REQUIRE_XTEST(x);
    const BoxScene box = writeBoxScene("ModelMark.Solve");
    const std::string before = readText(box.project);
    CitywallProcess mark(markArguments(box), box.dir / "mark.log");
    const std::optional<ShownWindow> shown = awaitMark(mark, x);
    ASSERT_TRUE(shown) << mark.log();
    markTheEdge(x, *shown, box.toMark);
    x.key(XK_s);
    const std::optional<std::smatch> solved = mark.awaitLine(std::regex(R"(mark: solved: edge rms (\S+) px over (\d+) edges)"));
    ASSERT_TRUE(solved) << mark.log();
    EXPECT_LT(std::stod((*solved)[1]), 1.0) << mark.log();
    // The project's edges and the new one.
    EXPECT_EQ(std::stoi((*solved)[2]), static_cast<int>(box.scene.truth.edges.size()) + 1) << mark.log();
    x.key(XK_Escape);
    EXPECT_EQ(mark.awaitExit(), std::optional<int>(2)) << mark.log();
    EXPECT_EQ(readText(box.project), before);
}

TEST(ModelMarkCommand, APhotoNotInTheProjectIsOneLine) {
    const BoxScene box = writeBoxScene("ModelMark.OtherPhoto");
    const fs::path other = box.dir / "other.png";
    fs::copy_file(box.photo, other);
    const RunResult run = runCitywall("model mark " + quoted(other.string()) + " " + quoted(box.project.string()), box.dir);
    EXPECT_EQ(run.exitCode, 1) << run.output;
    EXPECT_NE(run.output.find("other.png: is no photo of"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("(its photos: p0.png, p1.png, p2.png, p3.png)"), std::string::npos) << run.output;
    EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
}

}  // namespace
}  // namespace cw::test
