// A CC0 facade drawn into a synthetic photo through a known camera (perspective and lens
// distortion) comes back through `undistort` and `rectify` (the texture graph's issue: within 0.5
// px at the corners, at least 30 dB PSNR against the original).
#include <cw/textures/TextureGraph.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cw/tracking/CameraModel.h>

#include "ImageMeasures.h"
#include "TestData.h"

namespace {

namespace fs = std::filesystem;

constexpr double kWidth_m = 12.0, kHeight_m = 9.0, kPxPerM = 80.0;

struct FacadePose {
    cv::Vec3d origin;  // upper-left corner, camera frame (x right, y down, z ahead), metres
    cv::Vec3d right;   // unit, along the facade's width
    cv::Vec3d down;    // unit, along its height
    cv::Vec3d at(double u_m, double v_m) const { return origin + u_m * right + v_m * down; }
};

// The photo `camera` takes of `texture` (kWidth_m x kHeight_m at kPxPerM) on the plane of `pose`,
// over a grey background: each photo pixel's ray through the lens model, intersected with the plane.
cv::Mat photograph(const cv::Mat& texture, const FacadePose& pose, const cw::tracking::CameraIntrinsics& camera) {
    std::vector<cv::Point2f> pixels;
    pixels.reserve(static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height));
    for (int y = 0; y < camera.height; ++y)
        for (int x = 0; x < camera.width; ++x) pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
    const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    std::vector<cv::Point2f> rays;
    cv::undistortPoints(pixels, rays, K, std::vector<double>(camera.distortion.begin(), camera.distortion.end()), cv::noArray(),
                        cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));
    const cv::Vec3d normal = pose.right.cross(pose.down);
    cv::Mat mapX(camera.height, camera.width, CV_32F), mapY(camera.height, camera.width, CV_32F);
    for (int y = 0; y < camera.height; ++y)
        for (int x = 0; x < camera.width; ++x) {
            const cv::Point2f ray = rays[static_cast<std::size_t>(y) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(x)];
            const cv::Vec3d direction(ray.x, ray.y, 1.0);
            const cv::Vec3d hit = direction * (normal.dot(pose.origin) / normal.dot(direction));
            const cv::Vec3d local = hit - pose.origin;
            mapX.at<float>(y, x) = static_cast<float>(local.dot(pose.right) * kPxPerM - 0.5);
            mapY.at<float>(y, x) = static_cast<float>(local.dot(pose.down) * kPxPerM - 0.5);
        }
    cv::Mat photo;
    cv::remap(texture, photo, mapX, mapY, cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar::all(128));
    return photo;
}

cv::Point2d pinholePixel(const cw::tracking::CameraIntrinsics& camera, const cv::Vec3d& p) {
    return {camera.fx * p[0] / p[2] + camera.cx, camera.fy * p[1] / p[2] + camera.cy};
}

TEST(RectifyRoundTrip, ACc0FacadeComesBackFromADistortedObliquePhoto) {
    CW_REQUIRE_TEST_DATA(source, "textures/Facade005/Facade005_Color.jpg");
    cv::Mat texture = cv::imread(source.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(texture.empty());
    cv::resize(texture, texture, cv::Size(static_cast<int>(kWidth_m * kPxPerM), static_cast<int>(kHeight_m * kPxPerM)), 0, 0,
               cv::INTER_AREA);

    cw::tracking::CameraIntrinsics camera;
    camera.width = 1600;
    camera.height = 1200;
    camera.fx = camera.fy = 1400.0;
    camera.cx = 803.0;
    camera.cy = 597.0;
    camera.distortion = {-0.16, 0.06, 0.0008, -0.0005, 0.0};
    // Seen from 14 m, turned 25 degrees and tilted back 8 (looking up at it).
    const double yaw = 25.0 * CV_PI / 180.0, pitch = 8.0 * CV_PI / 180.0;
    FacadePose pose;
    // The facade's axes: the camera's turned by yaw about y after pitch about x (orthonormal).
    pose.right = cv::Vec3d(std::cos(yaw), 0.0, -std::sin(yaw));
    pose.down = cv::Vec3d(std::sin(yaw) * std::sin(pitch), std::cos(pitch), std::cos(yaw) * std::sin(pitch));
    pose.origin = cv::Vec3d(0.0, 0.0, 14.0) - 0.5 * kWidth_m * pose.right - 0.5 * kHeight_m * pose.down;

    const fs::path dir = cw::test::scratchDirectory("RectifyRoundTrip");
    ASSERT_TRUE(cv::imwrite((dir / "photo.png").string(), photograph(texture, pose, camera)));
    cw::tracking::writeCameraJson(dir / "camera.json", camera);
    std::array<cv::Point2d, 4> corners{pinholePixel(camera, pose.at(0, 0)), pinholePixel(camera, pose.at(kWidth_m, 0)),
                                       pinholePixel(camera, pose.at(kWidth_m, kHeight_m)), pinholePixel(camera, pose.at(0, kHeight_m))};
    std::string quad;
    for (const cv::Point2d& c : corners) quad += (quad.empty() ? "[" : ", [") + std::to_string(c.x) + ", " + std::to_string(c.y) + "]";
    std::ofstream(dir / "graph.json") << R"({"nodes": [
        {"id": "photo", "op": "load", "file": "photo.png"},
        {"id": "straight", "op": "undistort", "input": "photo", "camera": "camera.json"},
        {"id": "facade", "op": "rectify", "input": "straight", "corners_px": [)" << quad << R"(],
         "size_m": [12, 9], "px_per_m": 80},
        {"id": "save", "op": "save", "input": "facade", "file": "facade.png"}]})";
    cw::textures::runTextureGraph(dir / "graph.json");

    const cv::Mat rectified = cv::imread((dir / "facade.png").string(), cv::IMREAD_COLOR);
    ASSERT_EQ(rectified.size(), texture.size());
    const double quality = cw::test::psnr(rectified, texture);
    EXPECT_GE(quality, 30.0);
    // Registration at each corner: the phase correlation of a patch there against the original.
    const int patch = 128, inset = 8;
    const std::array<cv::Point, 4> origins{cv::Point(inset, inset), cv::Point(texture.cols - patch - inset, inset),
                                           cv::Point(texture.cols - patch - inset, texture.rows - patch - inset),
                                           cv::Point(inset, texture.rows - patch - inset)};
    double worst_px = 0.0;
    for (const cv::Point& origin : origins) {
        cv::Mat a, b;
        cv::cvtColor(rectified(cv::Rect(origin, cv::Size(patch, patch))), a, cv::COLOR_BGR2GRAY);
        cv::cvtColor(texture(cv::Rect(origin, cv::Size(patch, patch))), b, cv::COLOR_BGR2GRAY);
        a.convertTo(a, CV_64F);
        b.convertTo(b, CV_64F);
        const cv::Point2d shift = cv::phaseCorrelate(a, b);
        worst_px = std::max(worst_px, std::hypot(shift.x, shift.y));
        EXPECT_LT(std::hypot(shift.x, shift.y), 0.5) << "at the corner patch " << origin << ": " << shift;
    }
    std::printf("round trip: %.1f dB PSNR, corners within %.3f px\n", quality, worst_px);
}

}  // namespace
