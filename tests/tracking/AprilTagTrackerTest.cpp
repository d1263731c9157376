// The AprilTag head tracker on synthetic images: the detector's corner convention, the device
// run over image sequences rendered at known poses (one tag, a three-tag body, frames without
// tags, the end of the sequence), and spec errors. Real photos: AprilTagRealImagesTest.cpp.

#include <cw/tracking/AprilTagTracker.h>
#include <cw/tracking/Tracker.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "SyntheticTagImage.h"
#include "RecordingSink.h"
#include "TestData.h"
#include "ThrownError.h"

namespace {

using cw::test::thrownMessage;

using namespace cw::tracking;
using cw::test::PlacedTag;
using cw::test::renderTags;
using cw::test::rotationFromYawPitchRoll;

// A 640x480 camera with a moderately wide lens: noticeable barrel and some tangential distortion.
CameraIntrinsics testCamera() {
    CameraIntrinsics intrinsics;
    intrinsics.width = 640;
    intrinsics.height = 480;
    intrinsics.fx = 602.5;
    intrinsics.fy = 600.0;
    intrinsics.cx = 322.3;
    intrinsics.cy = 236.8;
    intrinsics.distortion = {-0.18, 0.06, 0.0012, -0.0008, 0.0};
    return intrinsics;
}

using cw::test::RecordingSink;

double angleBetween_deg(const glm::dquat& a, const glm::dquat& b) {
    return glm::degrees(2.0 * std::acos(std::min(1.0, std::abs(glm::dot(a, b)))));
}

std::unique_ptr<TrackerDevice> makeDevice(const std::string& text) {
    return makeAprilTagDevice(parseTrackerSpec(text));
}

// Polls `device` until it finishes (or a bound is hit), returning the last status.
PollStatus runToEnd(TrackerDevice& device, RecordingSink& sink, int maxPolls = 100) {
    PollStatus status = PollStatus::Ok;
    for (int i = 0; i < maxPolls && status == PollStatus::Ok; ++i) status = device.poll(kPollTimeout, sink);
    return status;
}

std::filesystem::path writeTestCamera(const std::filesystem::path& directory,
                                      const CameraIntrinsics& intrinsics = testCamera()) {
    const auto path = directory / "camera.json";
    EXPECT_NO_THROW(writeCameraJson(path, intrinsics));
    return path;
}

GrayImageView viewOf(const cv::Mat& gray) {
    return {gray.cols, gray.rows, static_cast<int>(gray.step[0]), gray.ptr<std::uint8_t>()};
}

// --- the detector --------------------------------------------------------------------------------

TEST(AprilTagDetector, CornersRunCounterClockwiseFromBottomLeftOfAnUprightTag) {
    CameraIntrinsics camera = testCamera();
    camera.distortion = {};
    const PlacedTag tag{7, 0.10, {glm::dquat(1, 0, 0, 0), glm::dvec3(0.0, 0.0, 0.8)}};
    const cv::Mat image = renderTags(camera, std::span(&tag, 1), 1.0, 1);
    AprilTagDetector detector;
    const auto detections = detector.detect(viewOf(image));
    ASSERT_EQ(detections.size(), 1u);
    EXPECT_EQ(detections[0].id, 7);
    EXPECT_EQ(detections[0].hamming, 0);
    // In the tag frame (x right, y down): (-s/2, +s/2), (+s/2, +s/2), (+s/2, -s/2), (-s/2, -s/2),
    // i.e. bottom-left, bottom-right, top-right, top-left in the image.
    const double h = 0.05;
    const glm::dvec3 expected_tag[4] = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
    for (int i = 0; i < 4; ++i) {
        const auto expected = projectToPixel(camera, tag.T_camera_tag.apply(expected_tag[i]));
        EXPECT_NEAR(detections[0].corners_px[i].x, expected->x, 0.3) << "corner " << i;
        EXPECT_NEAR(detections[0].corners_px[i].y, expected->y, 0.3) << "corner " << i;
    }
    EXPECT_LT(detections[0].corners_px[0].x, detections[0].corners_px[1].x);  // bottom-left, bottom-right
    EXPECT_GT(detections[0].corners_px[0].y, detections[0].corners_px[3].y);  // below top-left
    EXPECT_NEAR(detections[0].centre_px.x, projectToPixel(camera, tag.T_camera_tag.translation_m)->x, 0.3);
}

TEST(AprilTagDetector, LeavesItsInputUnchangedEvenWhenItBlursWithoutDecimating) {
    const PlacedTag tag{3, 0.08, {rotationFromYawPitchRoll(20, 10, 5), glm::dvec3(0.05, 0.02, 0.9)}};
    const cv::Mat image = renderTags(testCamera(), std::span(&tag, 1), 2.0, 2);
    const cv::Mat before = image.clone();
    AprilTagDetector detector({.threads = 1, .quadDecimate = 1.0f, .quadSigma = 0.8f});
    EXPECT_EQ(detector.detect(viewOf(image)).size(), 1u);
    EXPECT_EQ(cv::norm(image, before, cv::NORM_INF), 0.0);
}

TEST(AprilTagDetector, EmptyViewGivesNothing) {
    AprilTagDetector detector;
    EXPECT_TRUE(detector.detect({}).empty());
}

TEST(CameraModel, ProjectionAgreesWithOpenCv) {
    const CameraIntrinsics camera = testCamera();
    const std::vector<cv::Point3d> points{{0.3, -0.2, 0.9}, {-0.4, 0.3, 1.1}, {0.01, 0.02, 2.0}};
    std::vector<cv::Point2d> expected;
    const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Mat(camera.distortion, true), expected);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const auto pixel = projectToPixel(camera, {points[i].x, points[i].y, points[i].z});
        EXPECT_NEAR(pixel->x, expected[i].x, 1e-9);
        EXPECT_NEAR(pixel->y, expected[i].y, 1e-9);
    }
}

// --- the device on synthetic sequences ----------------------------------------------------------

struct PoseCase {
    glm::dvec3 position_m;
    double yaw_deg, pitch_deg, roll_deg;
};

// Head poses over the working range: 0.7-1.5 m away, turned and tilted as a viewer would.
const PoseCase kHeadPoses[] = {
    {{0.00, 0.00, 0.70}, 25, 10, 0},   {{0.12, -0.05, 0.85}, -30, 5, 8}, {{-0.15, 0.08, 1.00}, 20, -15, -5},
    {{0.20, 0.10, 1.10}, -15, 25, 3},  {{-0.10, -0.12, 1.25}, 35, 0, 10}, {{0.05, 0.05, 1.40}, -25, -20, 0},
    {{-0.25, 0.00, 1.50}, 30, 15, -8},
};

struct Truth {
    std::uint64_t frame;
    RigidTransform T_camera_body;
};

struct Errors {
    double maxPosition_mm = 0.0, maxAngle_deg = 0.0;
};

Errors compare(const std::vector<Truth>& truths, const RecordingSink& sink) {
    Errors errors;
    EXPECT_EQ(sink.published.size(), truths.size());
    for (const Truth& truth : truths) {
        const auto found = std::find_if(sink.published.begin(), sink.published.end(),
                                        [&](const auto& p) { return p.sample.frame == truth.frame; });
        if (found == sink.published.end()) {
            ADD_FAILURE() << "no sample for frame " << truth.frame;
            continue;
        }
        EXPECT_EQ(found->target, "head");
        EXPECT_TRUE(found->sample.hasPose);
        EXPECT_GT(found->sample.quality, 0.8f);
        const double position_mm = 1000.0 * glm::length(found->sample.pose.position_m - truth.T_camera_body.translation_m);
        const double angle_deg = angleBetween_deg(found->sample.pose.orientation, truth.T_camera_body.rotation);
        errors.maxPosition_mm = std::max(errors.maxPosition_mm, position_mm);
        errors.maxAngle_deg = std::max(errors.maxAngle_deg, angle_deg);
    }
    return errors;
}

TEST(AprilTagTracker, SingleTagPosesAreRecoveredOverTheWorkingRange) {
    const auto directory = cw::test::scratchDirectory("AprilTagTracker.SingleTag");
    const auto cameraPath = writeTestCamera(directory);
    std::vector<Truth> truths;
    std::uint64_t frame = 0;
    for (const PoseCase& pose : kHeadPoses) {
        const PlacedTag tag{0, 0.06, {rotationFromYawPitchRoll(pose.yaw_deg, pose.pitch_deg, pose.roll_deg), pose.position_m}};
        cv::imwrite((directory / cv::format("%03d.png", static_cast<int>(frame))).string(),
                    renderTags(testCamera(), std::span(&tag, 1), 2.0, 100 + frame));
        truths.push_back({frame++, tag.T_camera_tag});
        if (frame == 3) {  // a frame without the tag publishes nothing
            cv::imwrite((directory / "003.png").string(), renderTags(testCamera(), {}, 2.0, 99));
            ++frame;
        }
    }
    auto device = makeDevice("apriltag:" + (directory / "%03d.png").string() + "?tag_size=0.06&camera=" +
                             cameraPath.string());
    ASSERT_TRUE(device);
    device->open();
    RecordingSink sink;
    EXPECT_EQ(runToEnd(*device, sink), PollStatus::Finished);
    EXPECT_EQ(sink.packets, static_cast<int>(frame));
    EXPECT_EQ(sink.malformed, 0);
    const Errors errors = compare(truths, sink);
    std::printf("single 6 cm tag at 0.7-1.5 m: max position error %.2f mm, max angle error %.2f deg\n",
                errors.maxPosition_mm, errors.maxAngle_deg);
    EXPECT_LT(errors.maxPosition_mm, 6.0);
    EXPECT_LT(errors.maxAngle_deg, 1.5);
    // Finished stays finished.
    EXPECT_EQ(device->poll(kPollTimeout, sink), PollStatus::Finished);
    device->close();
}

// Glasses: a tag in front and one on each temple, turned 30 degrees towards its side.
std::vector<AprilTagOnBody> glassesTags() {
    return {
        {0, 0.04, {glm::dquat(1, 0, 0, 0), glm::dvec3(0.0, 0.0, 0.0)}},
        {1, 0.04, {rotationFromYawPitchRoll(30, 0, 0), glm::dvec3(-0.075, 0.0, 0.025)}},
        {2, 0.04, {rotationFromYawPitchRoll(-30, 0, 0), glm::dvec3(0.075, 0.0, 0.025)}},
    };
}

std::filesystem::path writeBody(const std::filesystem::path& directory, const std::vector<AprilTagOnBody>& tags) {
    std::ostringstream json;
    json.precision(17);
    json << "{\"tags\": [";
    for (std::size_t i = 0; i < tags.size(); ++i) {
        const auto& q = tags[i].T_body_tag.rotation;
        const auto& p = tags[i].T_body_tag.translation_m;
        json << (i ? ", " : "") << "{\"id\": " << tags[i].id << ", \"size_m\": " << tags[i].size_m
             << ", \"position_m\": [" << p.x << ", " << p.y << ", " << p.z << "], \"orientation_wxyz\": [" << q.w
             << ", " << q.x << ", " << q.y << ", " << q.z << "]}";
    }
    json << "]}";
    const auto path = directory / "body.json";
    std::ofstream(path) << json.str();
    return path;
}

TEST(AprilTagTracker, ThreeTagBodyPosesAreRecovered) {
    const auto directory = cw::test::scratchDirectory("AprilTagTracker.Body");
    const auto cameraPath = writeTestCamera(directory);
    const auto tagsOnBody = glassesTags();
    const auto bodyPath = writeBody(directory, tagsOnBody);
    std::vector<Truth> truths;
    std::uint64_t frame = 0;
    for (const PoseCase& pose : kHeadPoses) {
        const RigidTransform T_camera_body{rotationFromYawPitchRoll(pose.yaw_deg * 0.6, pose.pitch_deg, pose.roll_deg),
                                           pose.position_m};
        std::vector<PlacedTag> placed;
        for (const AprilTagOnBody& tag : tagsOnBody) {
            const RigidTransform T_camera_tag{glm::normalize(T_camera_body.rotation * tag.T_body_tag.rotation),
                                              T_camera_body.apply(tag.T_body_tag.translation_m)};
            placed.push_back({tag.id, tag.size_m, T_camera_tag});
        }
        cv::imwrite((directory / cv::format("%03d.png", static_cast<int>(frame))).string(),
                    renderTags(testCamera(), placed, 2.0, 200 + frame));
        truths.push_back({frame++, T_camera_body});
    }
    // A tag_size does not override the body's sizes, and a stray tag id 5 is not part of the body.
    auto device = makeDevice("apriltag:" + (directory / "%03d.png").string() + "?tag_size=0.5&camera=" +
                             cameraPath.string() + "&body=" + bodyPath.string());
    ASSERT_TRUE(device);
    device->open();
    RecordingSink sink;
    EXPECT_EQ(runToEnd(*device, sink), PollStatus::Finished);
    const Errors errors = compare(truths, sink);
    std::printf("three 4 cm tags at 0.7-1.5 m: max position error %.2f mm, max angle error %.2f deg\n",
                errors.maxPosition_mm, errors.maxAngle_deg);
    EXPECT_LT(errors.maxPosition_mm, 4.0);
    EXPECT_LT(errors.maxAngle_deg, 1.0);
}

TEST(AprilTagTracker, FramesOfAnotherSizeAreMalformedAndPublishNothing) {
    const auto directory = cw::test::scratchDirectory("AprilTagTracker.WrongSize");
    CameraIntrinsics small = testCamera();
    small.width = 320;
    small.height = 240;
    const auto cameraPath = writeTestCamera(directory, small);
    const PlacedTag tag{0, 0.06, {glm::dquat(1, 0, 0, 0), glm::dvec3(0, 0, 1)}};
    cv::imwrite((directory / "frame_1.png").string(), renderTags(testCamera(), std::span(&tag, 1), 2.0, 5));
    auto device = makeDevice("apriltag:" + (directory / "frame_%d.png").string() + "?tag_size=0.06&camera=" +
                             cameraPath.string());
    ASSERT_TRUE(device);
    device->open();
    RecordingSink sink;
    EXPECT_EQ(runToEnd(*device, sink), PollStatus::Finished);
    EXPECT_EQ(sink.packets, 1);
    EXPECT_EQ(sink.malformed, 1);
    EXPECT_TRUE(sink.published.empty());
}

TEST(AprilTagTracker, RunsInsideATracker) {
    const auto directory = cw::test::scratchDirectory("AprilTagTracker.InTracker");
    const auto cameraPath = writeTestCamera(directory);
    const PlacedTag tag{4, 0.06, {rotationFromYawPitchRoll(20, 0, 0), glm::dvec3(0.1, 0, 1.0)}};
    for (int i = 0; i < 3; ++i)
        cv::imwrite((directory / cv::format("%02d.png", i)).string(), renderTags(testCamera(), std::span(&tag, 1), 2.0, i));
    auto tracker = Tracker::open(
        "apriltag:" + (directory / "%02d.png").string() + "?tag_size=0.06&tags=4&camera=" + cameraPath.string(), {});
    ASSERT_TRUE(tracker);
    // Awaited by condition; the deadline only bounds a failing test.
    tracker->waitUntil([&] { return tracker->stats().finished; }, std::chrono::seconds(60));
    EXPECT_TRUE(tracker->stats().finished);
    EXPECT_EQ(tracker->stats().samples, 3u);
    const auto head = tracker->latest("head");
    ASSERT_TRUE(head);
    EXPECT_NEAR(head->pose.position_m.x, 0.1, 0.005);
    EXPECT_EQ(head->frame, 2u);
}

// --- spec and open errors ----------------------------------------------------------------------

TEST(AprilTagTracker, BadSpecsFailWithOneLineNamingTheProblem) {
    const auto directory = cw::test::scratchDirectory("AprilTagTracker.BadSpecs");
    const std::string camera = writeTestCamera(directory).string();
    std::ofstream(directory / "broken.json") << "{\"tags\": [{\"id\": 1}]}";
    std::ofstream(directory / "twice.json") << R"({"tags": [{"id": 1, "size_m": 0.03}, {"id": 1, "size_m": 0.03}]})";
    std::ofstream(directory / "badq.json") << R"({"tags": [{"id": 1, "size_m": 0.03, "orientation_wxyz": [0, 0, 0, 0]}]})";
    const std::string body = writeBody(directory, glassesTags()).string();
    struct Case {
        std::string spec, expected;
    };
    const Case cases[] = {
        {"apriltag:?tag_size=0.04&camera=" + camera, "needs a camera, video file or image sequence"},
        {"apriltag:0?tag_size=0.04", "needs camera=camera.json"},
        {"apriltag:0?tag_size=0.04&camera=" + (directory / "absent.json").string(), "absent.json: cannot open"},
        {"apriltag:0?camera=" + camera, "needs tag_size=METRES"},
        {"apriltag:0?tag_size=-1&camera=" + camera, "tag_size must be a positive number"},
        {"apriltag:0?tag_size=4cm&camera=" + camera, "tag_size must be a positive number"},
        {"apriltag:0?tag_size=0.04&camera=" + camera + "&tags=0,x", "tags must be comma-separated"},
        {"apriltag:0?tag_size=0.04&camera=" + camera + "&tags=587", "tags must be comma-separated"},
        {"apriltag:0?tag_size=0.04&camera=" + camera + "&tags=0,1", "place them with body="},
        {"apriltag:0?tag_size=0.04&camera=" + camera + "&threads=0", "threads must be"},
        {"apriltag:0?tag_size=0.04&camera=" + camera + "&decimate=0.5", "decimate must be"},
        {"apriltag:0?tag_size=0.04&camera=" + camera + "&min_margin=-3", "min_margin must be"},
        {"apriltag:0?tag_size=0.04&camera=" + camera + "&max_rms_px=0", "max_rms_px must be"},
        {"apriltag:0?tag_size=0.04&camera=" + camera + "&tagsize=1", "unknown option \"tagsize\""},
        {"apriltag:f%s.png?tag_size=0.04&camera=" + camera, "needs exactly one %d"},
        {"apriltag:f%d_%d.png?tag_size=0.04&camera=" + camera, "needs exactly one %d"},
        {"apriltag:0?camera=" + camera + "&body=" + (directory / "broken.json").string(), "tags[0]: \"size_m\" is missing"},
        {"apriltag:0?camera=" + camera + "&body=" + (directory / "twice.json").string(), "tags[1]: id 1 is listed twice"},
        {"apriltag:0?camera=" + camera + "&body=" + (directory / "badq.json").string(), "non-zero quaternion"},
        {"apriltag:0?camera=" + camera + "&body=" + body + "&tags=9", "none of tags=9"},
    };
    for (const Case& c : cases) {
        const std::string error = thrownMessage([&] { makeDevice(c.spec); });
        EXPECT_NE(error.find(c.expected), std::string::npos) << c.spec << "\n gave: " << error;
        EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    }
}

TEST(AprilTagTracker, AbsentCameraOrSequenceFailsToOpenNamingIt) {
    const auto directory = cw::test::scratchDirectory("AprilTagTracker.Absent");
    const std::string camera = writeTestCamera(directory).string();
    for (const std::string& location : {std::string("/dev/video97"), std::string("97"),
                                       (directory / "none_%03d.png").string(), (directory / "none.mp4").string()}) {
        auto device = makeDevice("apriltag:" + location + "?tag_size=0.04&camera=" + camera);
        ASSERT_TRUE(device);
        const std::string error = thrownMessage([&] { device->open(); });
        EXPECT_NE(error.find(location.starts_with("97") ? "/dev/video97" : location), std::string::npos) << error;
        RecordingSink sink;
        EXPECT_NE(device->poll(kPollTimeout, sink), PollStatus::Ok);
    }
}

TEST(AprilTagBody, SingleTagPoseIsTheTagPose) {
    const CameraIntrinsics camera = testCamera();
    const PlacedTag tag{11, 0.05, {rotationFromYawPitchRoll(-20, 15, 30), glm::dvec3(-0.05, 0.03, 0.8)}};
    const cv::Mat image = renderTags(camera, std::span(&tag, 1), 1.0, 7);
    AprilTagDetector detector;
    const auto detections = detector.detect(viewOf(image));
    EXPECT_FALSE(estimateBodyPose(detections, camera, singleTagBody(12, 0.05)));  // a tag of another body
    const auto pose = estimateBodyPose(detections, camera, singleTagBody(11, 0.05));
    ASSERT_TRUE(pose);
    EXPECT_EQ(pose->tagCount, 1);
    EXPECT_LT(pose->rms_px, 0.3);
    EXPECT_LT(1000.0 * glm::length(pose->T_camera_body.translation_m - tag.T_camera_tag.translation_m), 3.0);
    EXPECT_LT(angleBetween_deg(pose->T_camera_body.rotation, tag.T_camera_tag.rotation), 1.0);
}

TEST(AprilTagBody, PreviousPoseResolvesTheMirrorAmbiguityOfAFaceOnTag) {
    const CameraIntrinsics camera = testCamera();
    const PlacedTag tag{0, 0.06, {rotationFromYawPitchRoll(4, -3, 0), glm::dvec3(0.02, -0.01, 1.0)}};
    const cv::Mat image = renderTags(camera, std::span(&tag, 1), 2.0, 11);
    AprilTagDetector detector(headTrackerDetectorSettings());
    const auto detections = detector.detect(viewOf(image));
    const AprilTagBody body = singleTagBody(0, 0.06);
    const auto alone = estimateBodyPose(detections, camera, body);
    const auto hinted = estimateBodyPose(detections, camera, body, tag.T_camera_tag);
    ASSERT_TRUE(alone && hinted);
    const double aloneError_deg = angleBetween_deg(alone->T_camera_body.rotation, tag.T_camera_tag.rotation);
    const double hintedError_deg = angleBetween_deg(hinted->T_camera_body.rotation, tag.T_camera_tag.rotation);
    std::printf("face-on 6 cm tag at 1 m: %.2f deg alone, %.2f deg with the previous pose\n", aloneError_deg,
                hintedError_deg);
    EXPECT_LE(hintedError_deg, aloneError_deg + 1e-9);
    // A previous pose from elsewhere is no hint.
    RigidTransform farAway = tag.T_camera_tag;
    farAway.translation_m.x += 0.3;
    const auto stale = estimateBodyPose(detections, camera, body, farAway);
    ASSERT_TRUE(stale);
    EXPECT_EQ(stale->T_camera_body.rotation, alone->T_camera_body.rotation);
}

}  // namespace
