#pragma once
/// \file
/// The optical head tracker: a camera watching AprilTag tag36h11 markers on the user's glasses.
/// Made from a spec (TrackerSpec.h):
///
///     apriltag:LOCATION?tag_size=0.04&camera=camera.json[&tags=0,1,2][&body=body.json]
///              [&threads=2][&decimate=1.5][&min_margin=30][&max_rms_px=4]
///
/// LOCATION is a V4L2 device (`/dev/video0` or its number `0`), a video file, or an image sequence
/// (`frames/%04d.png`, numbered from 0 or 1). Each frame gives at most one sample of target "head":
/// the pose T_camera_body of the tag body in the *camera* frame (CameraModel.h: x right, y down,
/// z forward, metres), so the wall file's T_wall_device is T_wall_camera.
///
/// The body frame: with no body file it is the frame of the single tag (id `tags`, default 0,
/// edge `tag_size`): origin at the tag centre, x right and y down as the tag is printed, z into
/// the tag (away from a camera that sees it). `body=body.json` places several tags on one rigid
/// body (AprilTagBody.h); tags without "size_m" there get `tag_size`, and `tags` keeps only the
/// listed ids.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include <cw/tracking/AprilTagBody.h>
#include <cw/tracking/AprilTagDetector.h>
#include <cw/tracking/CameraModel.h>
#include <cw/tracking/TrackerDevice.h>
#include <cw/tracking/TrackerSpec.h>

namespace cw::tracking {

/// The detector settings the head tracker uses unless its spec overrides them (threads,
/// decimate, min_margin).
AprilTagDetectorSettings headTrackerDetectorSettings() noexcept;

/// Makes the device for an `apriltag:` spec, never null; it reads camera.json and body.json now
/// (throws cw::Error naming the spec when they or an option are bad). Opening the camera or file
/// waits for open(), which throws cw::Error naming the spec while it is not there. Requests the calibration's
/// image size (camera.json) from a V4L2 device; frames of another size are counted malformed.
/// poll() reads one frame (a camera read blocks up to one frame period) and returns Finished
/// when a file or sequence ends, Lost when a camera read fails. Samples: target "head", frame =
/// index of the frame since open(), quality falls linearly from 1 at 0 px RMS reprojection error
/// to 0 at max_rms_px (worse poses are not published).
std::unique_ptr<TrackerDevice> makeAprilTagDevice(const TrackerSpec& spec);

/// Timing of detection and pose estimation on decoded frames (`citywall bench tracking`).
struct AprilTagRate {
    std::size_t frames = 0;        ///< images × repeats
    std::size_t detections = 0;    ///< tags found over all frames
    std::size_t poses = 0;         ///< frames that gave a body pose
    double detect_ms = 0.0;        ///< mean detection time per frame
    double pose_ms = 0.0;          ///< mean pose time per frame
    double rate_hz = 0.0;          ///< frames per second of detection + pose
};

/// Loads `images` as grey (not timed), then detects and solves each `repeats` times. Throws
/// cw::Error naming the image that cannot be read, or for no images.
AprilTagRate measureAprilTagRate(std::span<const std::filesystem::path> images, const CameraIntrinsics& intrinsics,
                                 const AprilTagBody& body, const AprilTagDetectorSettings& settings, int repeats);

}  // namespace cw::tracking
