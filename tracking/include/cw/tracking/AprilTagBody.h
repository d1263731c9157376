#pragma once
/// \file
/// Tags fixed to one rigid body (a pair of glasses, a calibration grid) and the pose of that body
/// from detected tags. A body file `body.json` lists the tags:
///
///     {"tags": [{"id": 0, "size_m": 0.03, "position_m": [0, 0, 0]},
///               {"id": 1, "size_m": 0.03, "position_m": [0.07, 0, 0.02],
///                "orientation_wxyz": [0.966, 0, -0.259, 0]}]}
///
/// Each entry gives T_body_tag: the tag centre in body metres ("position_m", default the origin)
/// and the unit quaternion (w, x, y, z) turning tag axes into body axes ("orientation_wxyz",
/// default identity; normalised on reading). "size_m" is the edge of the black border (8 of
/// tag36h11's 10 cells). The tag frame: origin at its centre, x right and y down as printed, z
/// into the tag.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <cw/tracking/AprilTagDetector.h>
#include <cw/tracking/CameraModel.h>
#include <cw/tracking/Sample.h>

namespace cw::tracking {

/// One tag of a rigid body.
struct AprilTagOnBody {
    int id = 0;           ///< tag36h11 code index
    double size_m = 0.0;  ///< edge of the black border
    /// Maps the tag frame (origin at its centre, x right, y down, z into the tag) into the body frame.
    RigidTransform T_body_tag;
};

/// Tags fixed to each other (a pair of glasses), each id at most once.
struct AprilTagBody {
    std::vector<AprilTagOnBody> tags;
    /// The tag with `id`, nullptr when the body has none.
    const AprilTagOnBody* find(int id) const noexcept;
};

/// A body of one tag whose frame is the body frame.
AprilTagBody singleTagBody(int id, double size_m);

/// Kalibr's AprilGrid (`aprilgrid:ROWSxCOLS:TAG_M:SPACING`): rows x cols tags of edge tagSize_m,
/// spacingRatio * tagSize_m apart, ids row by row from 0. Grid frame: origin at the outer corner
/// of tag 0, x along its row, y along its column, z out of the board (the tags' y and z axes
/// flipped: their frames look into the board). Detect its frames with borderCells = 2.
AprilTagBody aprilGridBody(int rows, int cols, double tagSize_m, double spacingRatio);

/// Reads a body file (format in the file comment). Tags without "size_m" get `defaultSize_m`
/// (0: such a tag is an error). Throws cw::Error naming the file and the entry ("FILE: tags[2]:
/// ...") for a missing or bad value, a duplicate id, or no tags.
AprilTagBody readAprilTagBodyJson(const std::filesystem::path& path, double defaultSize_m);

/// The pose of a body seen by a camera.
struct AprilTagBodyPose {
    RigidTransform T_camera_body;  ///< body frame into camera frame
    double rms_px = 0.0;           ///< RMS reprojection error over the corners used (distorted pixels)
    int tagCount = 0;              ///< body tags the pose was solved from
};

/// Solves T_camera_body from the detections of the body's tags (others are ignored; of an id
/// seen twice the one with the larger decision margin is used). One tag: OpenCV's
/// SOLVEPNP_IPPE_SQUARE; several: SOLVEPNP_SQPNP refined by Levenberg-Marquardt, on corners
/// undistorted with `intrinsics`. A single tag seen nearly face-on has two mirror solutions of
/// near-equal error; `hint_T_camera_body` (the previous pose) then picks the one nearer to it.
/// std::nullopt when no body tag is seen or the solver fails.
std::optional<AprilTagBodyPose> estimateBodyPose(std::span<const AprilTagDetection> detections,
                                                 const CameraIntrinsics& intrinsics, const AprilTagBody& body,
                                                 const std::optional<RigidTransform>& hint_T_camera_body = std::nullopt);

}  // namespace cw::tracking
