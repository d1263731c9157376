// Camera calibration: synthetic captures of a board by a camera of known intrinsics and
// distortion (rendered per pixel through the distorted projection, with blur and sensor noise),
// refusals when the photos cannot determine the intrinsics, bad input, and real photos (yac's
// D435i AprilGrid set, compared with OpenCV's calibrateCamera on the same detections).

#include <cw/calibration/CameraCalibration.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "SyntheticBoardCapture.h"
#include "TestData.h"
#include "ThrownError.h"

namespace {

using namespace cw::calibration;
using cw::tracking::CameraIntrinsics;
using ::testing::HasSubstr;
using namespace cw::test;

// --- synthetic captures ------------------------------------------------------------------------

CameraIntrinsics trueCamera() {
    CameraIntrinsics camera;
    camera.width = 640, camera.height = 480;
    camera.fx = 612.0, camera.fy = 608.5, camera.cx = 318.4, camera.cy = 243.1;
    camera.distortion = {-0.28, 0.09, 0.0008, -0.0006, 0.0};
    return camera;
}

BoardSpec spec(const char* text) { return parseBoardSpec(text); }

/// Eight poses that tilt the board up to ~35 degrees and move it about the image, at 0.35..0.55 m.
std::vector<BoardPose> calibrationPoses(const glm::dvec3& boardCentre) {
    return {poseLookingAt(boardCentre, {0.00, 0.00, 0.45}, 0, 0, 3),       poseLookingAt(boardCentre, {-0.06, -0.04, 0.42}, 30, -10),
            poseLookingAt(boardCentre, {0.07, 0.04, 0.44}, -30, 12, -5),  poseLookingAt(boardCentre, {0.05, -0.05, 0.40}, 12, 32),
            poseLookingAt(boardCentre, {-0.05, 0.05, 0.43}, -10, -33, 8), poseLookingAt(boardCentre, {0.00, 0.00, 0.36}, 22, 22, 30),
            poseLookingAt(boardCentre, {0.02, 0.02, 0.55}, -25, -20, -20), poseLookingAt(boardCentre, {-0.08, 0.0, 0.48}, 35, 5)};
}

const char* kTagBoard = "tags:5x7:0.03:0.3";

glm::dvec3 tagBoardCentre(const BoardSpec& board) {
    const double pitch = board.size * (1.0 + board.spacing);
    return {0.5 * (board.cols * pitch - board.spacing * board.size), 0.5 * (board.rows * pitch - board.spacing * board.size), 0.0};
}

// (Built in place: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.)
std::string numbered(const char* prefix, std::uint64_t number) {
    std::string name = prefix;
    name += std::to_string(number);
    return name;
}

/// Writes `image` as `name` under `directory`; returns its path.
std::filesystem::path saved(const std::filesystem::path& directory, const std::string& name, const cv::Mat& image) {
    const std::filesystem::path path = directory / name;
    EXPECT_TRUE(cv::imwrite(path.string(), image)) << path;
    return path;
}

/// What `citywall calibrate camera` does (calibrate, then write camera.json), for images it must
/// refuse: the message of the cw::Error it throws (a test failure when it does not throw).
std::string calibrationRefusal(std::span<const std::filesystem::path> images, const BoardSpec& board,
                               const std::filesystem::path& cameraJson) {
    return thrownMessage([&] { writeCameraCalibration(calibrateCameraFromImages(images, board, {}), cameraJson, {}); });
}

void expectNear(const CameraIntrinsics& truth, const CameraIntrinsics& found, const char* what) {
    const double fxError = std::abs(found.fx - truth.fx) / truth.fx, fyError = std::abs(found.fy - truth.fy) / truth.fy;
    std::printf("%s: fx %.2f (truth %.2f, %.3f %%)  fy %.2f (truth %.2f, %.3f %%)  cx %.2f (%.2f)  cy %.2f (%.2f)  k1 %.4f (%.4f) k2 %.4f (%.4f)\n",
                what, found.fx, truth.fx, 100 * fxError, found.fy, truth.fy, 100 * fyError, found.cx, truth.cx, found.cy, truth.cy,
                found.distortion[0], truth.distortion[0], found.distortion[1], truth.distortion[1]);
    EXPECT_LT(fxError, 0.005);
    EXPECT_LT(fyError, 0.005);
    EXPECT_NEAR(found.cx, truth.cx, 3.0);
    EXPECT_NEAR(found.cy, truth.cy, 3.0);
}

// The true camera and its pixel rays, computed once for all captures (a few hundred ms).
struct TrueCamera {
    CameraIntrinsics intrinsics = trueCamera();
    cv::Mat rays = pixelRays(intrinsics);
};

const TrueCamera& theTrueCamera() {
    static const TrueCamera camera;
    return camera;
}

class SyntheticCaptures : public ::testing::Test {
protected:
    const CameraIntrinsics& m_camera = theTrueCamera().intrinsics;
    const cv::Mat& m_rays = theTrueCamera().rays;
};

TEST_F(SyntheticCaptures, TagBoardRecoversTheFocalLength) {
    const BoardSpec board = spec(kTagBoard);
    const BoardTexture texture = tagBoardTexture(board);
    BoardDetector detector(board);
    std::vector<BoardView> views;
    std::vector<double> cornerErrors_px;
    std::uint64_t seed = 1;
    for (const BoardPose& pose : calibrationPoses(tagBoardCentre(board))) {
        const cv::Mat image = capture(m_rays, texture, pose, seed++);
        BoardView view = detector.detect({image.cols, image.rows, static_cast<int>(image.step[0]), image.data}, numbered("view", seed));
        EXPECT_GE(view.tagCount, 30) << view.name;
        for (const BoardCorner& corner : view.corners) {
            const auto truth = cw::tracking::projectToPixel(m_camera, pose.rotation_camera_board * corner.point.p_board + pose.translation_m);
            ASSERT_TRUE(truth);
            cornerErrors_px.push_back(glm::length(*truth - corner.pixel_px));
        }
        views.push_back(std::move(view));
    }
    std::sort(cornerErrors_px.begin(), cornerErrors_px.end());
    std::printf("tags board: %zu corners from the truth: median %.3f px, 95%% %.3f px, max %.3f px\n", cornerErrors_px.size(),
                cornerErrors_px[cornerErrors_px.size() / 2], cornerErrors_px[cornerErrors_px.size() * 95 / 100], cornerErrors_px.back());
    EXPECT_LT(cornerErrors_px[cornerErrors_px.size() * 95 / 100], 0.5);
    const CameraCalibrationResult result = calibrateCamera(views, {});
    std::printf("tags board: RMS %.3f px over %d views, k3 %s\n", result.rms_px, result.imagesUsed(),
                result.k3Estimated ? "estimated" : "fixed at 0");
    expectNear(m_camera, result.intrinsics, "tags board");
    EXPECT_LT(result.rms_px, 0.3);
    EXPECT_EQ(result.imagesRejected(), 0);
}

TEST_F(SyntheticCaptures, ChessboardRecoversTheFocalLength) {
    const BoardSpec board = spec("chessboard:9x6:0.025");
    const BoardTexture texture = chessboardTexture(board);
    const glm::dvec3 centre(4 * 0.025, 2.5 * 0.025, 0.0);
    BoardDetector detector(board);
    std::vector<BoardView> views;
    std::uint64_t seed = 100;
    for (const BoardPose& pose : calibrationPoses(centre)) {
        const cv::Mat image = capture(m_rays, texture, pose, seed++);
        BoardView view = detector.detect({image.cols, image.rows, static_cast<int>(image.step[0]), image.data}, numbered("chess", seed));
        EXPECT_EQ(view.corners.size(), 54u) << view.name;
        views.push_back(std::move(view));
    }
    const CameraCalibrationResult result = calibrateCamera(views, {});
    std::printf("chessboard: RMS %.3f px over %d views\n", result.rms_px, result.imagesUsed());
    expectNear(m_camera, result.intrinsics, "chessboard");
    EXPECT_LT(result.rms_px, 0.3);
}

// A wide-angle lens (about 95 degrees across) seen out to its edges: k3 is estimated.
TEST(SyntheticWideAngleCaptures, WideFieldEstimatesK3) {
    CameraIntrinsics camera;
    camera.width = 640, camera.height = 480;
    camera.fx = 300.0, camera.fy = 299.0, camera.cx = 321.0, camera.cy = 238.5;
    camera.distortion = {-0.18, 0.03, 0.0004, -0.0003, -0.002};
    const cv::Mat rays = pixelRays(camera);
    // Larger tags than kTagBoard's: the lens shrinks them towards the edges.
    const BoardSpec board = spec("tags:4x6:0.05:0.3");
    const BoardTexture texture = tagBoardTexture(board);
    const glm::dvec3 centre = tagBoardCentre(board);
    BoardDetector detector(board);
    std::vector<BoardView> views;
    std::vector<double> cornerErrors_px;
    std::uint64_t seed = 400;
    for (const BoardPose& pose :
         {poseLookingAt(centre, {0.0, 0.0, 0.28}, 0, 0, 2), poseLookingAt(centre, {-0.21, -0.15, 0.30}, 30, -20),
          poseLookingAt(centre, {0.21, 0.15, 0.30}, -30, 20), poseLookingAt(centre, {0.21, -0.15, 0.29}, -25, -25, 10),
          poseLookingAt(centre, {-0.21, 0.15, 0.29}, 25, 25, -10), poseLookingAt(centre, {0.25, 0.0, 0.31}, -35, 0),
          poseLookingAt(centre, {-0.25, 0.0, 0.31}, 35, 5), poseLookingAt(centre, {0.0, 0.19, 0.30}, 0, 35),
          poseLookingAt(centre, {0.0, -0.19, 0.30}, 5, -35)}) {
        const cv::Mat image = capture(rays, texture, pose, seed++);
        BoardView view = detector.detect({image.cols, image.rows, static_cast<int>(image.step[0]), image.data}, numbered("wide", seed));
        EXPECT_GE(view.tagCount, 10) << view.name;
        for (const BoardCorner& corner : view.corners) {
            const auto truth = cw::tracking::projectToPixel(camera, pose.rotation_camera_board * corner.point.p_board + pose.translation_m);
            ASSERT_TRUE(truth);
            cornerErrors_px.push_back(glm::length(*truth - corner.pixel_px));
        }
        views.push_back(std::move(view));
    }
    std::sort(cornerErrors_px.begin(), cornerErrors_px.end());
    std::printf("wide angle: %zu corners from the truth: median %.3f px, 95%% %.3f px, max %.3f px\n", cornerErrors_px.size(),
                cornerErrors_px[cornerErrors_px.size() / 2], cornerErrors_px[cornerErrors_px.size() * 95 / 100], cornerErrors_px.back());
    const CameraCalibrationResult result = calibrateCamera(views, {});
    std::printf("wide angle: RMS %.3f px over %d views, k3 %s: %.4f (truth %.4f)\n", result.rms_px, result.imagesUsed(),
                result.k3Estimated ? "estimated" : "fixed at 0", result.intrinsics.distortion[4], camera.distortion[4]);
    EXPECT_TRUE(result.k3Estimated);
    expectNear(camera, result.intrinsics, "wide angle");
    // Tags near the edges are small and squeezed, so their corners are found less well.
    EXPECT_LT(result.rms_px, 0.5);
}

TEST_F(SyntheticCaptures, OutlierViewIsNamedAndDropped) {
    const BoardSpec board = spec(kTagBoard);
    const BoardTexture texture = tagBoardTexture(board);
    BoardDetector detector(board);
    std::vector<BoardView> views;
    std::uint64_t seed = 200;
    for (const BoardPose& pose : calibrationPoses(tagBoardCentre(board))) {
        const cv::Mat image = capture(m_rays, texture, pose, seed++);
        BoardView view = detector.detect({image.cols, image.rows, static_cast<int>(image.step[0]), image.data}, numbered("v", seed));
        views.push_back(std::move(view));
    }
    // Corrupt one view as a moving board would (corners smeared along a direction by several px).
    for (std::size_t i = 0; i < views[3].corners.size(); ++i) views[3].corners[i].pixel_px += glm::dvec2(i % 2 ? 4.0 : -4.0, i % 3 ? 3.0 : 0.0);
    const CameraCalibrationResult result = calibrateCamera(views, {});
    EXPECT_EQ(result.imagesRejected(), 1);
    EXPECT_FALSE(result.images[3].used);
    EXPECT_THAT(result.images[3].rejection, HasSubstr("outlier: RMS "));
    EXPECT_GT(result.images[3].rms_px, 1.0);
    expectNear(m_camera, result.intrinsics, "with an outlier dropped");
}

TEST_F(SyntheticCaptures, RefusesOneView) {
    const BoardSpec board = spec(kTagBoard);
    const auto directory = cw::test::scratchDirectory("calibration-one-view");
    const std::vector<std::filesystem::path> images{
        saved(directory, "only.png", capture(m_rays, tagBoardTexture(board), calibrationPoses(tagBoardCentre(board))[1], 7))};
    EXPECT_EQ(calibrationRefusal(images, board, directory / "camera.json"),
              "camera calibration: 1 usable view of the board in 1 image, need at least 3 (a planar board gives the intrinsics "
              "only from several views at different angles)");
    EXPECT_FALSE(std::filesystem::exists(directory / "camera.json"));
}

TEST_F(SyntheticCaptures, RefusesViewsWithTooFewTags) {
    const BoardSpec board = spec(kTagBoard);
    const auto directory = cw::test::scratchDirectory("calibration-few-tags");
    const auto poses = calibrationPoses(tagBoardCentre(board));
    const BoardTexture full = tagBoardTexture(board), three = tagBoardTexture(board, {0, 1, 8});
    const std::vector<std::filesystem::path> images{saved(directory, "a.png", capture(m_rays, full, poses[1], 1)),
                                                    saved(directory, "b.png", capture(m_rays, full, poses[2], 2)),
                                                    saved(directory, "c.png", capture(m_rays, three, poses[3], 3))};
    EXPECT_EQ(calibrationRefusal(images, board, directory / "camera.json"),
              "camera calibration: 2 usable views of the board in 3 images, need at least 3 (a planar board gives the intrinsics "
              "only from several views at different angles); rejected: " + images[2].string() + " (3 tags, need 4)");
    EXPECT_FALSE(std::filesystem::exists(directory / "camera.json"));
}

TEST_F(SyntheticCaptures, RefusesParallelViews) {
    const BoardSpec board = spec(kTagBoard);
    const BoardTexture texture = tagBoardTexture(board);
    BoardDetector detector(board);
    std::vector<BoardView> views;
    const glm::dvec3 centre = tagBoardCentre(board);
    // The board slid about and moved nearer, never tilted: focal length and distance trade off.
    for (const glm::dvec3 at : {glm::dvec3(0, 0, 0.45), glm::dvec3(0.05, 0.03, 0.40), glm::dvec3(-0.05, -0.02, 0.50), glm::dvec3(0.02, -0.04, 0.38)}) {
        const cv::Mat image = capture(m_rays, texture, poseLookingAt(centre, at, 0, 0), 11);
        BoardView view = detector.detect({image.cols, image.rows, static_cast<int>(image.step[0]), image.data}, "p");
        views.push_back(std::move(view));
    }
    const std::string error = thrownMessage([&] { calibrateCamera(views, {}); });
    std::printf("parallel views: %s\n", error.c_str());
    EXPECT_THAT(error, ::testing::StartsWith("camera calibration: the 4 views see the board from one direction (normals within "));
    EXPECT_THAT(error, ::testing::EndsWith(" deg, need 5): tilt the board between photos"));
}

TEST_F(SyntheticCaptures, ReportAndCameraFileHoldTheResult) {
    const BoardSpec board = spec(kTagBoard);
    const auto directory = cw::test::scratchDirectory("calibration-files");
    const BoardTexture texture = tagBoardTexture(board);
    std::vector<std::filesystem::path> images;
    std::uint64_t seed = 300;
    for (const BoardPose& pose : calibrationPoses(tagBoardCentre(board)))
    {
        images.push_back(saved(directory, numbered("img", seed) + ".png", capture(m_rays, texture, pose, seed)));
        ++seed;
    }
    images.push_back(saved(directory, "empty.png", cv::Mat(480, 640, CV_8U, cv::Scalar(120))));
    const CameraCalibrationResult result = calibrateCameraFromImages(images, board, {});
    EXPECT_EQ(result.imagesUsed(), 8);
    EXPECT_EQ(result.images.back().rejection, "board not found");
    writeCameraCalibration(result, directory / "camera.json", directory / "report.json");
    const cw::tracking::CameraIntrinsics camera = cw::tracking::readCameraJson(directory / "camera.json");
    EXPECT_DOUBLE_EQ(camera.fx, result.intrinsics.fx);
    EXPECT_EQ(camera.width, 640);
    std::ifstream in(directory / "report.json");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_THAT(text.str(), HasSubstr("\"rms_px\""));
    EXPECT_THAT(text.str(), HasSubstr("\"images_used\": 8"));
    EXPECT_THAT(text.str(), HasSubstr("\"images_rejected\": 1"));
    EXPECT_THAT(text.str(), HasSubstr("\"rejection\": \"board not found\""));
    EXPECT_FALSE(std::filesystem::exists(directory / "report.json.tmp"));
}

// --- bad input ---------------------------------------------------------------------------------

TEST(CameraCalibrationInput, UnreadableImage) {
    const auto directory = cw::test::scratchDirectory("calibration-unreadable");
    std::ofstream(directory / "notes.png") << "not an image";
    const std::vector<std::filesystem::path> images{directory / "notes.png", directory / "absent.png"};
    EXPECT_EQ(calibrationRefusal(images, spec(kTagBoard), directory / "camera.json"), (directory / "notes.png").string() + ": cannot read image");
    const std::vector<std::filesystem::path> missing{directory / "absent.png"};
    EXPECT_EQ(calibrationRefusal(missing, spec(kTagBoard), directory / "camera.json"),
              (directory / "absent.png").string() + ": cannot read image (no such file)");
    EXPECT_FALSE(std::filesystem::exists(directory / "camera.json"));
}

TEST(CameraCalibrationInput, ImagesOfDifferentSizes) {
    const auto directory = cw::test::scratchDirectory("calibration-sizes");
    const std::vector<std::filesystem::path> images{saved(directory, "a.png", cv::Mat(480, 640, CV_8U, cv::Scalar(100))),
                                                    saved(directory, "b.png", cv::Mat(240, 320, CV_8U, cv::Scalar(100)))};
    EXPECT_EQ(calibrationRefusal(images, spec(kTagBoard), directory / "camera.json"),
              images[1].string() + ": image is 320x240 but " + images[0].string() + " is 640x480 (one camera mode per calibration)");
    EXPECT_FALSE(std::filesystem::exists(directory / "camera.json"));
}

TEST(CameraCalibrationInput, NoTagsVisible) {
    const auto directory = cw::test::scratchDirectory("calibration-no-tags");
    cv::Mat noise(480, 640, CV_8U);
    cv::RNG(5).fill(noise, cv::RNG::UNIFORM, 0, 255);
    const std::vector<std::filesystem::path> images{saved(directory, "a.png", noise),
                                                    saved(directory, "b.png", cv::Mat(480, 640, CV_8U, cv::Scalar(90)))};
    EXPECT_EQ(calibrationRefusal(images, spec(kTagBoard), directory / "camera.json"),
              std::string("camera calibration: board '") + kTagBoard + "' not found in any of the 2 images (wrong --board?)");
    EXPECT_FALSE(std::filesystem::exists(directory / "camera.json"));
}

TEST_F(SyntheticCaptures, DuplicateTagIds) {
    const BoardSpec board = spec(kTagBoard);
    const auto directory = cw::test::scratchDirectory("calibration-duplicate");
    CameraIntrinsics camera = m_camera;
    // Face-on, board in the upper right; tag 0's picture is then copied to the empty lower left.
    const BoardPose pose = poseLookingAt(tagBoardCentre(board), {0.04, -0.03, 0.6}, 0, 0);
    cv::Mat image = capture(m_rays, tagBoardTexture(board), pose, 3);
    std::vector<cv::Point2f> corners;
    for (const glm::dvec3 p : {glm::dvec3(-0.004, -0.004, 0), glm::dvec3(0.034, 0.034, 0)}) {
        const auto pixel = cw::tracking::projectToPixel(camera, pose.rotation_camera_board * p + pose.translation_m);
        ASSERT_TRUE(pixel);
        corners.emplace_back(static_cast<float>(pixel->x), static_cast<float>(pixel->y));
    }
    const cv::Rect tag0(corners[0], corners[1]);
    ASSERT_LT(tag0.br().x, 600);
    image(tag0).copyTo(image(cv::Rect(cv::Point(20, 400), tag0.size())));
    const std::vector<std::filesystem::path> images{saved(directory, "twice.png", image)};
    EXPECT_EQ(calibrationRefusal(images, board, directory / "camera.json"),
              images[0].string() + ": tag id 0 of board '" + kTagBoard + "' seen twice (a second board or a reflection in view?)");
    EXPECT_FALSE(std::filesystem::exists(directory / "camera.json"));
}

// --- real photos -------------------------------------------------------------------------------

std::vector<std::filesystem::path> imagesIn(const std::filesystem::path& directory, const std::string& extension) {
    std::vector<std::filesystem::path> images;
    for (const auto& entry : std::filesystem::directory_iterator(directory))
        if (entry.path().extension() == extension) images.push_back(entry.path());
    std::sort(images.begin(), images.end());
    return images;
}

TEST(CameraCalibrationRealPhotos, YacD435iAprilGridAgreesWithOpenCv) {
    CW_REQUIRE_TEST_DATA(directory, "apriltag/yac_mocap_d435i/cam0");
    const auto images = imagesIn(directory, ".jpg");
    ASSERT_EQ(images.size(), 30u);
    const BoardSpec board = spec("aprilgrid:6x6:0.088:0.3");
    BoardDetector detector(board);
    std::vector<BoardView> views;
    std::size_t tags = 0;
    for (const auto& path : images) {
        BoardView view = detector.detectFile(path);
        tags += static_cast<std::size_t>(view.tagCount);
        views.push_back(std::move(view));
    }
    std::printf("yac D435i: %zu grid tags found in %zu images\n", tags, images.size());
    EXPECT_GT(tags, 30u * 25u);
    // yac refines its AprilGrid corners with cornerSubPix too: ours should land on its corners.
    std::vector<double> distances_px;
    for (const BoardView& view : views) {
        const std::filesystem::path csv =
            directory.parent_path() / "grid0_detections" / (std::filesystem::path(view.name).stem().string() + ".csv");
        std::ifstream in(csv);
        std::string line;
        while (std::getline(in, line)) {
            // ts,tag_rows,tag_cols,tag_size,tag_spacing,kp_x,kp_y,p_x,p_y,p_z,tag_id,corner_idx
            std::replace(line.begin(), line.end(), ',', ' ');
            std::istringstream fields(line);
            double values[12];
            for (double& value : values) fields >> value;
            if (!fields) continue;
            for (const BoardCorner& corner : view.corners)
                if (corner.point.id == static_cast<int>(values[10]) && corner.point.corner == static_cast<int>(values[11]))
                    distances_px.push_back(glm::length(corner.pixel_px - glm::dvec2(values[5], values[6])));
        }
    }
    ASSERT_GT(distances_px.size(), 3000u);
    std::sort(distances_px.begin(), distances_px.end());
    std::printf("yac D435i: %zu corners beside yac's: median %.3f px, 95%% %.3f px, 99%% %.3f px, max %.3f px\n", distances_px.size(),
                distances_px[distances_px.size() / 2], distances_px[distances_px.size() * 95 / 100],
                distances_px[distances_px.size() * 99 / 100], distances_px.back());
    EXPECT_LT(distances_px[distances_px.size() * 95 / 100], 0.5);
    const CameraCalibrationResult result = calibrateCamera(views, {});
    const CameraIntrinsics& ours = result.intrinsics;
    for (const CalibrationImage& image : result.images)
        if (!image.used) std::printf("  rejected %s: %s\n", image.name.c_str(), image.rejection.c_str());
    std::printf("ours:   RMS %.3f px, %d used, %d rejected, fx %.2f fy %.2f cx %.2f cy %.2f k %.4f %.4f %.5f %.5f %.4f (k3 %s)\n",
                result.rms_px, result.imagesUsed(), result.imagesRejected(), ours.fx, ours.fy, ours.cx, ours.cy,
                ours.distortion[0], ours.distortion[1], ours.distortion[2], ours.distortion[3], ours.distortion[4],
                result.k3Estimated ? "estimated" : "fixed");
    EXPECT_LT(result.rms_px, 1.0);
    EXPECT_GE(result.imagesUsed(), 25);

    // OpenCV on the same detections (all views, its own initialisation, least squares).
    std::vector<std::vector<cv::Point3f>> objects;
    std::vector<std::vector<cv::Point2f>> pixels;
    for (const BoardView& view : views) {
        if (view.tagCount < 4) continue;
        auto& object = objects.emplace_back();
        auto& pixel = pixels.emplace_back();
        for (const BoardCorner& corner : view.corners) {
            object.emplace_back(static_cast<float>(corner.point.p_board.x), static_cast<float>(corner.point.p_board.y), 0.0f);
            pixel.emplace_back(static_cast<float>(corner.pixel_px.x), static_cast<float>(corner.pixel_px.y));
        }
    }
    cv::Mat K, distortion;
    std::vector<cv::Mat> rvecs, tvecs;
    const double opencvRms = cv::calibrateCamera(objects, pixels, cv::Size(640, 480), K, distortion, rvecs, tvecs,
                                                 result.k3Estimated ? 0 : cv::CALIB_FIX_K3);
    const double fx = K.at<double>(0, 0), fy = K.at<double>(1, 1);
    std::printf("OpenCV: RMS %.3f px, fx %.2f fy %.2f cx %.2f cy %.2f; ours differ by %.3f %% (fx), %.3f %% (fy)\n", opencvRms, fx, fy,
                K.at<double>(0, 2), K.at<double>(1, 2), 100 * (ours.fx - fx) / fx, 100 * (ours.fy - fy) / fy);
    EXPECT_NEAR(ours.fx, fx, 0.01 * fx);
    EXPECT_NEAR(ours.fy, fy, 0.01 * fy);
}

TEST(CameraCalibrationRealPhotos, EurocAprilGridThreeImages) {
    CW_REQUIRE_TEST_DATA(directory, "apriltag/euroc_cam_april");
    const auto images = imagesIn(directory, ".png");
    ASSERT_EQ(images.size(), 3u);
    const BoardSpec board = spec("aprilgrid:6x6:0.088:0.3");
    BoardDetector detector(board);
    std::vector<BoardView> views;
    for (const auto& path : images) {
        BoardView view = detector.detectFile(path);
        std::printf("EuRoC %s: %d grid tags\n", path.filename().c_str(), view.tagCount);
        EXPECT_GE(view.tagCount, 4) << path;
        views.push_back(std::move(view));
    }
    // Three views of two cameras (cam0, cam1 of a stereo rig: nearly the same lens): a result
    // must be sane, a refusal must say why.
    try {
        const CameraCalibrationResult result = calibrateCamera(views, {});
        std::printf("EuRoC: RMS %.3f px, fx %.1f fy %.1f cx %.1f cy %.1f\n", result.rms_px, result.intrinsics.fx,
                    result.intrinsics.fy, result.intrinsics.cx, result.intrinsics.cy);
        EXPECT_LT(result.rms_px, 2.0);
        EXPECT_GT(result.intrinsics.fx, 300.0);
        EXPECT_LT(result.intrinsics.fx, 700.0);
    } catch (const cw::Error& refusal) {
        std::printf("EuRoC: refused: %s\n", refusal.what());
        EXPECT_THAT(refusal.what(), ::testing::StartsWith("camera calibration: "));
    }
}

TEST(CameraCalibrationRealPhotos, SingleChessboardPhotoIsRefused) {
    CW_REQUIRE_TEST_DATA(image, "apriltag/chessboard_yac/img0.jpg");
    const BoardSpec board = spec("chessboard:7x6:0.028");
    BoardDetector detector(board);
    const BoardView view = detector.detectFile(image);
    std::printf("chessboard_yac: %zu corners\n", view.corners.size());
    EXPECT_EQ(view.corners.size(), 42u);
    const auto directory = cw::test::scratchDirectory("calibration-chessboard-yac");
    const std::vector<std::filesystem::path> images{image};
    EXPECT_EQ(calibrationRefusal(images, board, directory / "camera.json"),
              "camera calibration: 1 usable view of the board in 1 image, need at least 3 (a planar board gives the intrinsics "
              "only from several views at different angles)");
    EXPECT_FALSE(std::filesystem::exists(directory / "camera.json"));
}

}  // namespace
