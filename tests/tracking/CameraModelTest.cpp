// camera.json: a round trip keeps every number exactly, and each bad file fails with a message
// that names the file and the key.

#include <cw/tracking/CameraModel.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "TestData.h"
#include "ThrownError.h"

namespace {

using cw::test::thrownMessage;

using cw::tracking::CameraIntrinsics;
using cw::tracking::readCameraJson;
using cw::tracking::writeCameraJson;

CameraIntrinsics sampleIntrinsics() {
    CameraIntrinsics intrinsics;
    intrinsics.width = 640;
    intrinsics.height = 480;
    intrinsics.fx = 612.3456789012345;
    intrinsics.fy = 611.0987654321;
    intrinsics.cx = 319.5;
    intrinsics.cy = 241.25;
    intrinsics.distortion = {-0.123456789, 0.0456, 0.001, -0.0005, 1e-7};
    return intrinsics;
}

std::filesystem::path writeText(const std::filesystem::path& directory, const std::string& text) {
    const auto path = directory / "camera.json";
    std::ofstream(path) << text;
    return path;
}

// The error for a camera.json holding `text`; empty if it was read.
std::string readError(const std::string& scratchName, const std::string& text) {
    const auto path = writeText(cw::test::scratchDirectory(scratchName), text);
    std::string error;
    try {
        readCameraJson(path);
        return {};
    } catch (const cw::Error& failure) {
        error = failure.what();
    }
    EXPECT_NE(error.find(path.string()), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
    return error;
}

const std::string kValid =
    R"({"width": 640, "height": 480, "fx": 600, "fy": 601, "cx": 320, "cy": 240, "distortion": [0, 0, 0, 0, 0]})";

TEST(CameraModel, RoundTripKeepsEveryNumberExactly) {
    const auto directory = cw::test::scratchDirectory("CameraModel.RoundTrip");
    const auto path = directory / "camera.json";
    writeCameraJson(path, sampleIntrinsics(), {{"rms_px", 0.21}});
    const CameraIntrinsics read = readCameraJson(path);
    const CameraIntrinsics expected = sampleIntrinsics();
    EXPECT_EQ(read.width, expected.width);
    EXPECT_EQ(read.height, expected.height);
    EXPECT_EQ(read.fx, expected.fx);
    EXPECT_EQ(read.fy, expected.fy);
    EXPECT_EQ(read.cx, expected.cx);
    EXPECT_EQ(read.cy, expected.cy);
    EXPECT_EQ(read.distortion, expected.distortion);
    // The write is atomic: nothing but the file itself is left beside it.
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(directory), std::filesystem::directory_iterator()), 1);
}

TEST(CameraModel, OverwritesAnExistingFile) {
    const auto directory = cw::test::scratchDirectory("CameraModel.Overwrite");
    const auto path = writeText(directory, "old");
    writeCameraJson(path, sampleIntrinsics());
    EXPECT_NO_THROW(readCameraJson(path));
}

TEST(CameraModel, AcceptsUnknownExtraKeys) {
    EXPECT_EQ(readError("CameraModel.Extra", R"({"rms_px": 0.3, "model": "d435i", )" + kValid.substr(1)), "");
}

TEST(CameraModel, MissingFileNamesIt) {
    const auto path = cw::test::scratchDirectory("CameraModel.Missing") / "camera.json";
    EXPECT_EQ(thrownMessage([&] { readCameraJson(path); }), path.string() + ": cannot open camera file");
}

TEST(CameraModel, InvalidJsonIsAnError) {
    EXPECT_NE(readError("CameraModel.Json", "{\"width\": 640,").find("not valid JSON"), std::string::npos);
    EXPECT_NE(readError("CameraModel.Array", "[1, 2]").find("JSON object"), std::string::npos);
}

TEST(CameraModel, EachMissingKeyIsNamed) {
    for (const std::string key : {"width", "height", "fx", "fy", "cx", "cy", "distortion"}) {
        std::string text = kValid;
        const std::size_t at = text.find("\"" + key + "\"");
        ASSERT_NE(at, std::string::npos);
        // Renaming the key removes it while keeping the JSON valid.
        text.replace(at, key.size() + 2, "\"unused_" + key + "\"");
        const std::string error = readError("CameraModel.MissingKey", text);
        EXPECT_NE(error.find("\"" + key + "\" is missing"), std::string::npos) << error;
    }
}

TEST(CameraModel, BadValuesAreNamed) {
    struct Case {
        std::string from, to, expected;
    };
    const Case cases[] = {
        {"\"width\": 640", "\"width\": 0", "\"width\" must be a positive integer"},
        {"\"width\": 640", "\"width\": 640.5", "\"width\" must be a positive integer"},
        {"\"height\": 480", "\"height\": -480", "\"height\" must be a positive integer"},
        {"\"fx\": 600", "\"fx\": 0", "\"fx\" must be a positive finite number"},
        {"\"fx\": 600", "\"fx\": \"600\"", "\"fx\" must be a number"},
        {"\"fy\": 601", "\"fy\": -1", "\"fy\" must be a positive finite number"},
        {"\"fy\": 601", "\"fy\": 1e999", "number overflow parsing '1e999'"},
        {"\"cx\": 320", "\"cx\": null", "\"cx\" must be a number"},
        {"\"cy\": 240", "\"cy\": false", "\"cy\" must be a number"},
        {"[0, 0, 0, 0, 0]", "[0, 0, 0, 0]", "\"distortion\" must be an array of 5 numbers"},
        {"[0, 0, 0, 0, 0]", "{\"k1\": 0}", "\"distortion\" must be an array of 5 numbers"},
        {"[0, 0, 0, 0, 0]", "[0, 0, \"x\", 0, 0]", "\"distortion\" p1 must be a number"},
        {"[0, 0, 0, 0, 0]", "[0, 0, 0, 0, [0]]", "\"distortion\" k3 must be a number"},
    };
    for (const Case& c : cases) {
        std::string text = kValid;
        const std::size_t at = text.find(c.from);
        ASSERT_NE(at, std::string::npos) << c.from;
        text.replace(at, c.from.size(), c.to);
        const std::string error = readError("CameraModel.BadValue", text);
        EXPECT_NE(error.find(c.expected), std::string::npos) << c.to << " gave: " << error;
    }
}

TEST(CameraModel, WriteRefusesWhatReadWouldReject) {
    const auto path = cw::test::scratchDirectory("CameraModel.WriteInvalid") / "camera.json";
    CameraIntrinsics intrinsics = sampleIntrinsics();
    intrinsics.fx = -1.0;
    EXPECT_EQ(thrownMessage([&] { writeCameraJson(path, intrinsics); }),
              path.string() + ": not written: \"fx\" must be a positive finite number");
    EXPECT_EQ(thrownMessage([&] { writeCameraJson(path, sampleIntrinsics(), {{"fx", 1.0}}); }),
              path.string() + ": not written: extra key \"fx\" is a standard key");
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(CameraModel, WriteIntoMissingDirectoryFailsNamingThePath) {
    const auto path = cw::test::scratchDirectory("CameraModel.WriteMissingDir") / "absent" / "camera.json";
    const std::string error = thrownMessage([&] { writeCameraJson(path, sampleIntrinsics()); });
    EXPECT_NE(error.find(path.string()), std::string::npos) << error;
}

TEST(CameraModel, ProjectionMatchesThePinholeModelWithoutDistortion) {
    CameraIntrinsics intrinsics = sampleIntrinsics();
    intrinsics.distortion = {};
    const auto pixel = cw::tracking::projectToPixel(intrinsics, {0.1, -0.2, 2.0});
    ASSERT_TRUE(pixel);
    EXPECT_DOUBLE_EQ(pixel->x, intrinsics.cx + intrinsics.fx * 0.05);
    EXPECT_DOUBLE_EQ(pixel->y, intrinsics.cy - intrinsics.fy * 0.1);
    EXPECT_FALSE(cw::tracking::projectToPixel(intrinsics, {0.0, 0.0, -1.0}));
}

TEST(CameraModel, BarrelDistortionPullsPointsTowardsTheCentre) {
    CameraIntrinsics intrinsics = sampleIntrinsics();
    intrinsics.distortion = {-0.2, 0.0, 0.0, 0.0, 0.0};
    const auto pixel = cw::tracking::projectToPixel(intrinsics, {0.5, 0.0, 1.0});
    ASSERT_TRUE(pixel);
    // x_d = x (1 + k1 r^2) = 0.5 * (1 - 0.2 * 0.25)
    EXPECT_NEAR(pixel->x, intrinsics.cx + intrinsics.fx * 0.475, 1e-9);
    EXPECT_DOUBLE_EQ(pixel->y, intrinsics.cy);
}

TEST(CameraModel, UndistortedRayInvertsTheProjection) {
    CameraIntrinsics intrinsics;
    intrinsics.width = 3000;
    intrinsics.height = 2000;
    intrinsics.fx = intrinsics.fy = 2200.0;
    intrinsics.cx = 1510.0;
    intrinsics.cy = 990.0;
    intrinsics.distortion = {-0.12, 0.05, 0.001, -0.0007, -0.01};
    for (const glm::dvec3 p : {glm::dvec3(0.0, 0.0, 1.0), glm::dvec3(0.5, -0.3, 1.0), glm::dvec3(-0.6, 0.4, 1.0)}) {
        const std::optional<glm::dvec2> pixel = projectToPixel(intrinsics, p);
        ASSERT_TRUE(pixel);
        const glm::dvec2 ray = undistortedRay(intrinsics, *pixel);
        EXPECT_NEAR(ray.x, p.x, 1e-9) << p.x;
        EXPECT_NEAR(ray.y, p.y, 1e-9) << p.y;
    }
}

}  // namespace
