// Screen registration on synthetic captures of a three-sided wall: the truth is cave.json's
// screens, the patterns are "displayed" on them and photographed by a distorting camera (rays
// cast per sub-pixel, then blur and sensor noise), and the wall file's side screens are off by
// a few centimetres and degrees.

#include <cw/calibration/WallRegistration.h>

#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "CitywallRunner.h"
#include "TestData.h"
#include "ThrownError.h"

namespace cw::calibration {
namespace {

tracking::CameraIntrinsics testCamera() {
    tracking::CameraIntrinsics camera;
    camera.width = 1280;
    camera.height = 960;
    camera.fx = 900.0;
    camera.fy = 902.0;
    camera.cx = 641.3;
    camera.cy = 478.6;
    camera.distortion = {-0.1, 0.02, 0.0005, -0.0003, 0.0};
    return camera;
}

ScreenToCalibrate screen(const std::string& name, glm::dvec3 pa, glm::dvec3 pb, glm::dvec3 pc, bool measured) {
    return {name, pa, pb, pc, 1280, 1024, measured};
}

/// cave.json's screens, the front one measured.
std::vector<ScreenToCalibrate> caveTruth() {
    return {screen("left", {-1.5, 0.0, 1.5}, {-1.5, 0.0, -1.5}, {-1.5, 2.4, 1.5}, false),
            screen("front", {-1.5, 0.0, -1.5}, {1.5, 0.0, -1.5}, {-1.5, 2.4, -1.5}, true),
            screen("right", {1.5, 0.0, -1.5}, {1.5, 0.0, 1.5}, {1.5, 2.4, -1.5}, false)};
}

/// A similarity about the screen's centre: what taping a screen's corners gets wrong.
ScreenToCalibrate perturbed(ScreenToCalibrate s, glm::dvec3 axis, double angle_deg, glm::dvec3 shift_m, double scale) {
    const glm::dvec3 centre = 0.5 * (s.pb_m + s.pc_m);
    const glm::dquat q = glm::angleAxis(glm::radians(angle_deg), glm::normalize(axis));
    for (glm::dvec3* p : {&s.pa_m, &s.pb_m, &s.pc_m}) *p = centre + shift_m + scale * (q * (*p - centre));
    return s;
}

/// Normalised undistorted rays of 2 x 2 sub-samples per pixel, inverted from OpenCV's model by
/// fixed-point iteration.
std::vector<glm::dvec2> subpixelRays(const tracking::CameraIntrinsics& c) {
    std::vector<glm::dvec2> rays;
    rays.reserve(static_cast<std::size_t>(c.width) * c.height * 4);
    for (int v = 0; v < c.height; ++v)
        for (int u = 0; u < c.width; ++u)
            for (const glm::dvec2 offset : {glm::dvec2(-0.25, -0.25), glm::dvec2(0.25, -0.25), glm::dvec2(-0.25, 0.25), glm::dvec2(0.25, 0.25)})
                rays.push_back(tracking::undistortedRay(c, glm::dvec2(u, v) + offset, 20));
    return rays;
}

struct CameraPlacement {
    glm::dvec3 position_m;
    glm::dvec3 target_m;
    double roll_deg;
};

/// The photo of the displayed patterns from `placement`: the nearest screen along each sub-pixel
/// ray, its pattern pixel (white 210, black 35, grey 90 off the screens), blur, noise.
GrayImage photograph(const std::vector<ScreenToCalibrate>& truth, const std::vector<GrayImage>& shown,
                     const tracking::CameraIntrinsics& camera, const std::vector<glm::dvec2>& rays,
                     const CameraPlacement& placement, unsigned seed) {
    const glm::dvec3 z = glm::normalize(placement.target_m - placement.position_m);
    const double roll = glm::radians(placement.roll_deg);
    const glm::dvec3 x = glm::normalize(glm::cross(z, glm::dvec3(std::sin(roll), std::cos(roll), 0.0)));
    const glm::dvec3 y = glm::cross(z, x);
    struct Plane {
        glm::dvec3 pc, e1, e2, normal;
        double e1Squared, e2Squared;
    };
    std::vector<Plane> planes;
    for (const ScreenToCalibrate& s : truth) {
        const glm::dvec3 e1 = (s.pb_m - s.pa_m) / double(s.width_px);
        const glm::dvec3 e2 = (s.pa_m - s.pc_m) / double(s.height_px);
        planes.push_back({s.pc_m, e1, e2, glm::normalize(glm::cross(e1, e2)), glm::dot(e1, e1), glm::dot(e2, e2)});
    }
    cv::Mat image(camera.height, camera.width, CV_32FC1);
    std::size_t next = 0;
    for (int v = 0; v < camera.height; ++v)
        for (int u = 0; u < camera.width; ++u) {
            float sum = 0.0f;
            for (int k = 0; k < 4; ++k, ++next) {
                const glm::dvec3 d = rays[next].x * x + rays[next].y * y + z;
                double nearest = 1e9;
                float value = 90.0f;
                for (std::size_t s = 0; s < planes.size(); ++s) {
                    const Plane& p = planes[s];
                    const double t = glm::dot(p.normal, p.pc - placement.position_m) / glm::dot(p.normal, d);
                    if (!(t > 0.0) || t >= nearest) continue;
                    const glm::dvec3 onPlane = placement.position_m + t * d - p.pc;
                    const double sx = glm::dot(onPlane, p.e1) / p.e1Squared;
                    const double sy = glm::dot(onPlane, p.e2) / p.e2Squared;
                    if (sx < 0.0 || sy < 0.0 || sx >= shown[s].width_px || sy >= shown[s].height_px) continue;
                    nearest = t;
                    const std::uint8_t pixel = shown[s].pixels[static_cast<std::size_t>(sy) * shown[s].width_px + static_cast<std::size_t>(sx)];
                    value = 35.0f + (210.0f - 35.0f) * pixel / 255.0f;
                }
                sum += value;
            }
            image.at<float>(v, u) = sum / 4.0f;
        }
    cv::GaussianBlur(image, image, cv::Size(0, 0), 0.7);
    cv::Mat noise(image.size(), CV_32FC1);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
    image += noise;
    cv::Mat bytes;
    image.convertTo(bytes, CV_8UC1);  // rounds and saturates
    GrayImage out{camera.width, camera.height, std::vector<std::uint8_t>(bytes.datastart, bytes.dataend)};
    return out;
}

/// Photos from about 2 m, each showing two or three screens; the first three never show "right".
const std::vector<CameraPlacement>& placements() {
    static const std::vector<CameraPlacement> all = {
        {{0.3, 1.2, 0.6}, {-1.5, 1.2, -1.5}, 0.0},   {{0.5, 0.8, 0.3}, {-1.5, 1.5, -1.0}, 5.0},
        {{0.2, 1.0, 1.0}, {-1.5, 1.2, 0.0}, -4.0},   {{-0.3, 1.2, 0.6}, {1.5, 1.2, -1.5}, 3.0},
        {{-0.5, 1.6, 0.3}, {1.5, 0.9, -1.0}, -6.0},  {{-0.2, 1.4, 1.0}, {1.5, 1.2, 0.0}, 2.0},
        {{0.0, 1.3, 1.2}, {0.0, 1.1, -1.5}, 1.0},
    };
    return all;
}

class WallRegistrationCapture : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        const std::vector<ScreenToCalibrate> truth = caveTruth();
        std::vector<GrayImage> shown;
        for (const ScreenPattern& pattern : planWallPatterns(truth)) shown.push_back(renderPattern(pattern));
        const std::vector<glm::dvec2> rays = subpixelRays(testCamera());
        s_photos = new std::vector<WallPhoto>();
        for (std::size_t i = 0; i < placements().size(); ++i)
            s_photos->push_back({"photo" + std::to_string(i) + ".png",
                                 photograph(truth, shown, testCamera(), rays, placements()[i], 17u + unsigned(i))});
    }
    static void TearDownTestSuite() {
        delete s_photos;
        s_photos = nullptr;
    }

    /// The wall file as taped: the side screens a few centimetres and degrees off, 1 % too big or small.
    static std::vector<ScreenToCalibrate> tapedWall() {
        std::vector<ScreenToCalibrate> wall = caveTruth();
        wall[0] = perturbed(wall[0], {0.3, 1.0, 0.2}, 2.0, {0.03, -0.02, 0.04}, 1.01);
        wall[2] = perturbed(wall[2], {-0.5, 0.2, 1.0}, 1.5, {-0.04, 0.03, -0.02}, 0.99);
        return wall;
    }

    static const std::vector<WallPhoto>& photos() { return *s_photos; }

private:
    static inline std::vector<WallPhoto>* s_photos = nullptr;  // rendered once: the suite's slow part
};

TEST_F(WallRegistrationCapture, RecoversEveryScreenCornerWithin2mm) {
    std::vector<WallPhoto> photos = WallRegistrationCapture::photos();
    photos.push_back({"blank.png", {1280, 960, std::vector<std::uint8_t>(1280 * 960, 90)}});
    const std::vector<ScreenToCalibrate> taped = tapedWall();
    const WallRegistrationResult result = registerWall(taped, testCamera(), photos);
    const std::vector<ScreenToCalibrate> truth = caveTruth();
    double worst_m = 0.0;
    for (std::size_t s = 0; s < truth.size(); ++s) {
        const RegisteredScreen& got = result.screens[s];
        EXPECT_EQ(got.name, truth[s].name);
        EXPECT_GE(got.photos, 2) << got.name;
        for (const auto& [estimate, expected] : {std::pair{got.pa_m, truth[s].pa_m}, std::pair{got.pb_m, truth[s].pb_m},
                                                  std::pair{got.pc_m, truth[s].pc_m}})
            worst_m = std::max(worst_m, glm::length(estimate - expected));
        EXPECT_NEAR(got.pitchX_m, 3.0 / 1280, 3.0 / 1280 * 1e-3) << got.name;
        EXPECT_NEAR(got.pitchY_m, 2.4 / 1024, 2.4 / 1024 * 1e-3) << got.name;
    }
    std::printf("worst screen corner error %.2f mm, reprojection RMS %.3f px over %d photos\n", worst_m * 1e3,
                result.rms_px, result.imagesUsed);
    for (const PhotoReport& photo : result.photos)
        std::printf("  %s: %s, %d tags, %.3f px%s%s\n", photo.name.c_str(), photo.used ? "used" : "rejected", photo.tags,
                    photo.rms_px, photo.rejection.empty() ? "" : ": ", photo.rejection.c_str());
    EXPECT_LT(worst_m, 2e-3);
    EXPECT_LT(result.rms_px, 0.5);
    // Each photo's camera pose in the wall frame: a tracking camera's photo gives its T_wall_device.
    double worstPosition_m = 0.0, worstAxis_deg = 0.0;
    for (std::size_t i = 0; i < placements().size(); ++i) {
        const auto& pose = result.photos[i].T_wall_camera;
        ASSERT_TRUE(pose) << result.photos[i].name;
        const CameraPlacement& truthPose = placements()[i];
        worstPosition_m = std::max(worstPosition_m, glm::length(pose->translation_m - truthPose.position_m));
        const glm::dvec3 forward = pose->rotation * glm::dvec3(0.0, 0.0, 1.0);
        const glm::dvec3 expected = glm::normalize(truthPose.target_m - truthPose.position_m);
        worstAxis_deg = std::max(worstAxis_deg, glm::degrees(std::acos(std::min(1.0, glm::dot(forward, expected)))));
    }
    std::printf("camera poses: worst position %.2f mm, worst viewing axis %.3f deg\n", worstPosition_m * 1e3, worstAxis_deg);
    EXPECT_LT(worstPosition_m, 3e-3);
    EXPECT_LT(worstAxis_deg, 0.1);
    EXPECT_EQ(result.imagesUsed, static_cast<int>(placements().size()));
    EXPECT_EQ(result.imagesRejected, 1);
    EXPECT_FALSE(result.photos.back().used);
    EXPECT_NE(result.photos.back().rejection.find("0 pattern tags decoded"), std::string::npos);
    EXPECT_EQ(result.screens[1].pa_m, truth[1].pa_m);  // measured: kept as given
    EXPECT_GT(result.tags.size(), 40u);
    for (const TagReport& tag : result.tags) EXPECT_EQ(tag.observations % 4, 0);
}

TEST_F(WallRegistrationCapture, ScreenInNoPhotoFails) {
    const std::vector<WallPhoto> leftOnly(photos().begin(), photos().begin() + 3);
    EXPECT_EQ(test::thrownMessage([&] { registerWall(tapedWall(), testCamera(), leftOnly); }),
              "screen 'right' appears in no usable photo");
}

TEST_F(WallRegistrationCapture, NoMeasuredScreenFails) {
    std::vector<ScreenToCalibrate> wall = tapedWall();
    wall[1].measured = false;
    EXPECT_EQ(test::thrownMessage([&] { registerWall(wall, testCamera(), photos()); }),
              "nothing fixes the scale: mark a screen measured (\"measured\": true in the wall file)");
}

TEST_F(WallRegistrationCapture, TooFewTagsFails) {
    WallRegistrationSettings settings;
    settings.minTagsPerPhoto = 200;  // more than any photo shows
    const std::string error = test::thrownMessage([&] { registerWall(tapedWall(), testCamera(), photos(), settings); });
    EXPECT_NE(error.find("no photo shows at least 200 of the patterns' tags"), std::string::npos) << error;
}

TEST_F(WallRegistrationCapture, WrongCameraFailsOnItsResiduals) {
    tracking::CameraIntrinsics other = testCamera();  // another camera of the same size
    other.fx *= 1.1;
    other.fy *= 1.1;
    other.distortion = {};
    const std::string error = test::thrownMessage([&] { registerWall(tapedWall(), other, photos()); });
    EXPECT_NE(error.find("wall registration: the adjustment ends at"), std::string::npos) << error;
    EXPECT_NE(error.find("is camera.json this camera's"), std::string::npos) << error;
}

TEST_F(WallRegistrationCapture, PhotoOfAnotherSizeFails) {
    std::vector<WallPhoto> photos = WallRegistrationCapture::photos();
    photos.push_back({"small.png", {640, 480, std::vector<std::uint8_t>(640 * 480, 90)}});
    EXPECT_EQ(test::thrownMessage([&] { registerWall(tapedWall(), testCamera(), photos); }),
              "photo 'small.png': 640x480 px, but the camera is calibrated for 1280x960 px");
}

TEST(WallRegistration, DuplicateTagIdsInAPhotoFail) {
    // The first screen's pattern twice side by side: every tag of it is seen twice.
    const std::vector<ScreenToCalibrate> wall = {screen("front", {-1.5, 0.0, -1.5}, {1.5, 0.0, -1.5}, {-1.5, 2.4, -1.5}, true)};
    std::vector<ScreenToCalibrate> small = wall;
    small[0].width_px = 640;
    small[0].height_px = 480;
    const GrayImage pattern = renderPattern(planWallPatterns(small).front());
    GrayImage twice{1280, 960, std::vector<std::uint8_t>(1280 * 960, 255)};
    for (int y = 0; y < pattern.height_px; ++y)
        for (int copy = 0; copy < 2; ++copy)
            std::copy_n(pattern.pixels.data() + y * pattern.width_px, pattern.width_px,
                        twice.pixels.data() + (y + 200) * 1280 + copy * 640);
    const std::vector<WallPhoto> photos = {{"twice.png", twice}};
    const std::string error = test::thrownMessage([&] { registerWall(small, testCamera(), photos); });
    EXPECT_NE(error.find("photo 'twice.png': tag 0 is seen twice"), std::string::npos) << error;
}

TEST(WallRegistration, ImpossibleScreenGeometryFails) {
    std::vector<ScreenToCalibrate> wall = caveTruth();
    wall[2].pc_m = wall[2].pa_m + glm::dvec3(0.0, 2.4, 0.5);  // 12 degrees off a right angle
    EXPECT_EQ(test::thrownMessage([&] { registerWall(wall, testCamera(), {}); }),
              "screen 'right': impossible geometry: pb - pa and pc - pa are not at a right angle");
    wall[2].pb_m = wall[2].pa_m;
    EXPECT_EQ(test::thrownMessage([&] { registerWall(wall, testCamera(), {}); }),
              "screen 'right': impossible geometry: an edge is shorter than 1 mm");
}

TEST(WallRegistration, UnreadableImageIsAnError) {
    const std::filesystem::path directory = test::scratchDirectory("WallRegistration.UnreadableImage");
    const std::filesystem::path garbage = directory / "garbage.png";
    std::ofstream(garbage) << "not a PNG";
    EXPECT_EQ(test::thrownMessage([&] { loadWallPhoto(garbage); }), garbage.string() + ": cannot read image");
    EXPECT_EQ(test::thrownMessage([&] { loadWallPhoto(directory / "missing.png"); }),
              (directory / "missing.png").string() + ": cannot read image (no such file)");

    const cv::Mat grey(48, 64, CV_8UC1, cv::Scalar(77));
    ASSERT_TRUE(cv::imwrite((directory / "grey.png").string(), grey));
    const WallPhoto photo = loadWallPhoto(directory / "grey.png");
    EXPECT_EQ(photo.name, "grey.png");
    EXPECT_EQ(photo.image.width_px, 64);
    EXPECT_EQ(photo.image.height_px, 48);
    EXPECT_EQ(photo.image.pixels.at(100), 77);
}

// The command line end to end: the photos on disk, a taped wall file with an AprilTag head tracker,
// one photo from that tracker's camera: the written wall has the calibrated corners and the
// tracker's T_wall_device, and keeps every other key.
TEST_F(WallRegistrationCapture, TheCommandWritesTheCalibratedWallAndTiesTheTrackingCamera) {
    const std::filesystem::path scratch = test::scratchDirectory("calibrate-wall-command");
    std::string arguments;
    for (const WallPhoto& photo : photos()) {
        const std::filesystem::path path = scratch / photo.name;
        cv::Mat image(photo.image.height_px, photo.image.width_px, CV_8UC1, const_cast<std::uint8_t*>(photo.image.pixels.data()));
        ASSERT_TRUE(cv::imwrite(path.string(), image));
        if (photo.name != "photo3.png") arguments += " " + test::quoted(path.string());
    }
    tracking::writeCameraJson(scratch / "camera.json", testCamera());
    nlohmann::json wall;
    wall["window"] = {{"size", {3840, 1024}}};
    wall["default_head"] = {{"position_m", {0.0, 1.7, 0.0}}};
    wall["head_target"] = "head";
    wall["trackers"] = {{{"spec", "apriltag:/dev/video0?tag_size=0.04&camera=camera.json"}}};
    const std::vector<ScreenToCalibrate> taped = tapedWall();
    for (std::size_t i = 0; i < taped.size(); ++i) {
        nlohmann::json screen{{"name", taped[i].name},
                              {"pa", {taped[i].pa_m.x, taped[i].pa_m.y, taped[i].pa_m.z}},
                              {"pb", {taped[i].pb_m.x, taped[i].pb_m.y, taped[i].pb_m.z}},
                              {"pc", {taped[i].pc_m.x, taped[i].pc_m.y, taped[i].pc_m.z}},
                              {"viewport", {1280 * static_cast<int>(i), 0, 1280, 1024}}};
        if (taped[i].measured) screen["measured"] = true;
        wall["screens"].push_back(screen);
    }
    std::ofstream(scratch / "wall.json") << wall.dump(2);

    const test::RunResult result = test::runCitywall(
        "calibrate wall --wall " + test::quoted((scratch / "wall.json").string()) + " --camera " +
            test::quoted((scratch / "camera.json").string()) + arguments + " --tracking-camera " +
            test::quoted((scratch / "photo3.png").string()) + " -o " + test::quoted((scratch / "calibrated.json").string()) +
            " --report " + test::quoted((scratch / "report.json").string()),
        scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const nlohmann::json calibrated = test::readJson(scratch / "calibrated.json");
    const std::vector<ScreenToCalibrate> truth = caveTruth();
    for (std::size_t i = 0; i < truth.size(); ++i)
        for (const auto& [key, expected] : {std::pair{"pa", truth[i].pa_m}, std::pair{"pb", truth[i].pb_m}, std::pair{"pc", truth[i].pc_m}}) {
            const glm::dvec3 got(calibrated["screens"][i][key][0], calibrated["screens"][i][key][1], calibrated["screens"][i][key][2]);
            EXPECT_LT(glm::length(got - expected), 2e-3) << truth[i].name << " " << key;
        }
    const nlohmann::json& tracker = calibrated.at("trackers").at(0);
    EXPECT_EQ(tracker.at("spec"), "apriltag:/dev/video0?tag_size=0.04&camera=camera.json");
    const glm::dvec3 position(tracker["translation_m"][0], tracker["translation_m"][1], tracker["translation_m"][2]);
    EXPECT_LT(glm::length(position - placements()[3].position_m), 3e-3);
    EXPECT_EQ(calibrated.at("head_target"), "head") << "other keys kept";
    const nlohmann::json report = test::readJson(scratch / "report.json");
    EXPECT_EQ(report.at("images_used"), static_cast<int>(photos().size()));

    // Nothing is written when the tie cannot be made.
    const test::RunResult bad = test::runCitywall(
        "calibrate wall --wall " + test::quoted((scratch / "wall.json").string()) + " --camera " +
            test::quoted((scratch / "camera.json").string()) + arguments + " --tracking-camera " +
            test::quoted((scratch / "photo3.png").string()) + " --tracker dtrack:udp://:5000 -o " +
            test::quoted((scratch / "other.json").string()),
        scratch);
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.output.find("--tracker 'dtrack:udp://:5000'"), std::string::npos) << bad.output;
    EXPECT_FALSE(std::filesystem::exists(scratch / "other.json"));
}

// A wall whose screen cannot show a pattern: one line naming the wall file and the screen, and no
// pattern written.
TEST(CalibratePatternCommand, TooSmallViewportNamesTheWallFile) {
    const std::filesystem::path scratch = test::scratchDirectory("calibrate-pattern-small");
    nlohmann::json wall;
    wall["window"] = {{"size", {120, 100}}};
    wall["default_head"] = {{"position_m", {0.0, 1.2, 0.7}}};
    wall["screens"] = {{{"name", "monitor"}, {"pa", {-0.3, 1.0, 0.0}}, {"pb", {0.3, 1.0, 0.0}}, {"pc", {-0.3, 1.5, 0.0}}}};
    const std::string wallPath = (scratch / "wall.json").string();
    std::ofstream(wallPath) << wall.dump(2);
    const test::RunResult result = test::runCitywall(
        "calibrate pattern --wall " + test::quoted(wallPath) + " --out " + test::quoted((scratch / "patterns").string()), scratch);
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_EQ(result.output,
              "citywall: " + wallPath + ": screen 'monitor': the 120x100 px viewport is too small for 2 x 2 tags of 64 px\n");
    EXPECT_FALSE(std::filesystem::exists(scratch / "patterns"));
}

}  // namespace
}  // namespace cw::calibration
