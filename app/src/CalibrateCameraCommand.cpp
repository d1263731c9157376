// `citywall calibrate camera IMAGE... -o camera.json --board SPEC [--report R.json]`: a camera's
// intrinsics from photos of a calibration board, written as the camera.json the AprilTag head
// tracker reads. Nothing is written when the photos cannot determine the intrinsics.

#include "Commands.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <cw/calibration/Board.h>
#include <cw/calibration/CameraCalibration.h>
#include <cw/core/Error.h>

namespace cw::app {
namespace {

}  // namespace

CommandRunner addCalibrateCameraCommand(CLI::App& calibrate) {
    CLI::App* command = calibrate.add_subcommand("camera", "Camera intrinsics (pinhole, k1 k2 p1 p2 k3) from photos of a board");
    struct Raw {
        std::vector<std::string> images;
        std::string output;
        std::string board;
        std::string report;
    };
    auto raw = std::make_shared<Raw>();
    command->add_option("images", raw->images, "Photos of the board from several angles (10 to 30 recommended), one camera mode")
        ->required();
    command->add_option("-o,--output", raw->output, "camera.json to write (width, height, fx, fy, cx, cy, distortion)")->required();
    command
        ->add_option("--board", raw->board,
                     "aprilgrid:ROWSxCOLS:TAG_M:SPACING (Kalibr), tags:ROWSxCOLS:TAG_M:SPACING[:FIRST_ID] "
                     "(citywall's), or chessboard:COLSxROWS:SQUARE_M (inner corners)")
        ->required();
    command->add_option("--report", raw->report, "Also write a JSON report: rms_px, images_used, images_rejected, per-image RMS");
    return [raw] {
        const calibration::BoardSpec board = withContext("--board", [&] { return calibration::parseBoardSpec(raw->board); });
        const std::vector<std::filesystem::path> images(raw->images.begin(), raw->images.end());
        const calibration::CameraCalibrationResult result = calibration::calibrateCameraFromImages(images, board, {});
        calibration::writeCameraCalibration(result, raw->output, raw->report);

        const tracking::CameraIntrinsics& camera = result.intrinsics;
        for (const calibration::CalibrationImage& image : result.images)
            if (!image.used) std::printf("rejected %s: %s\n", image.name.c_str(), image.rejection.c_str());
        std::printf("RMS %.3f px over %d images (%d rejected)\n", result.rms_px, result.imagesUsed(), result.imagesRejected());
        std::printf("fx %.2f  fy %.2f  cx %.2f  cy %.2f px  (%dx%d)\n", camera.fx, camera.fy, camera.cx, camera.cy, camera.width,
                    camera.height);
        std::printf("k1 %.5f  k2 %.5f  p1 %.5f  p2 %.5f  k3 %.5f%s\n", camera.distortion[0], camera.distortion[1],
                    camera.distortion[2], camera.distortion[3], camera.distortion[4], result.k3Estimated ? "" : " (fixed)");
        std::printf("wrote %s%s%s\n", raw->output.c_str(), raw->report.empty() ? "" : " and ", raw->report.c_str());
        return 0;
    };
}

}  // namespace cw::app
