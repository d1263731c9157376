// `citywall calibrate camera`: camera.json and the report from yac's real AprilGrid photos, and
// a one-line error with nothing written when the photos cannot determine the intrinsics.

#include <gtest/gtest.h>

#include <cw/tracking/CameraModel.h>

#include "CitywallRunner.h"
#include "TestData.h"

namespace cw::test {
namespace {

TEST(CalibrateCameraCommand, WritesCameraAndReportFromAprilGridPhotos) {
    CW_REQUIRE_TEST_DATA(directory, "apriltag/yac_mocap_d435i/cam0");
    const fs::path scratch = scratchDirectory("calibrate-camera-yac");
    std::string images;
    for (const auto& entry : fs::directory_iterator(directory))
        if (entry.path().extension() == ".jpg") images += quoted(entry.path().string()) + " ";
    const RunResult run = runCitywall("calibrate camera " + images + "-o " + quoted((scratch / "camera.json").string()) +
                                          " --board aprilgrid:6x6:0.088:0.3 --report " + quoted((scratch / "report.json").string()),
                                      scratch);
    ASSERT_EQ(run.exitCode, 0) << run.output;
    EXPECT_NE(run.output.find("RMS "), std::string::npos) << run.output;
    const tracking::CameraIntrinsics camera = tracking::readCameraJson(scratch / "camera.json");
    EXPECT_EQ(camera.width, 640);
    EXPECT_NEAR(camera.fx, 607.0, 0.02 * 607.0);
    const nlohmann::json report = readJson(scratch / "report.json");
    EXPECT_LT(report.at("rms_px").get<double>(), 1.0);
    EXPECT_EQ(report.at("images_used").get<int>() + report.at("images_rejected").get<int>(), 30);
    EXPECT_EQ(report.at("images").size(), 30u);
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

TEST(CalibrateCameraCommand, OnePhotoFailsWithNothingWritten) {
    CW_REQUIRE_TEST_DATA(image, "apriltag/chessboard_yac/img0.jpg");
    const fs::path scratch = scratchDirectory("calibrate-camera-one");
    const RunResult run = runCitywall("calibrate camera " + quoted(image.string()) + " -o " + quoted((scratch / "camera.json").string()) +
                                          " --board chessboard:7x6:0.028 --report " + quoted((scratch / "report.json").string()),
                                      scratch);
    EXPECT_EQ(run.exitCode, 1);
    EXPECT_EQ(run.output,
              "citywall: camera calibration: 1 usable view of the board in 1 image, need at least 3 (a planar board gives the "
              "intrinsics only from several views at different angles)\n");
    EXPECT_FALSE(fs::exists(scratch / "camera.json"));
    EXPECT_FALSE(fs::exists(scratch / "report.json"));
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

TEST(CalibrateCameraCommand, BadBoardSpecIsNamed) {
    const fs::path scratch = scratchDirectory("calibrate-camera-board");
    const RunResult run = runCitywall("calibrate camera a.png -o " + quoted((scratch / "camera.json").string()) + " --board grid:6x6",
                                      scratch);
    EXPECT_EQ(run.exitCode, 1);
    EXPECT_NE(run.output.find("citywall: --board: board 'grid:6x6': unknown board 'grid'"), std::string::npos) << run.output;
    EXPECT_FALSE(fs::exists(scratch / "camera.json"));
}

}  // namespace
}  // namespace cw::test
