#include <cw/tracking/AprilTagTracker.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <type_traits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cw/core/Error.h>

namespace cw::tracking {
namespace {

constexpr int kLargestTag36h11Id = kTag36h11Count - 1;
constexpr std::string_view kHeadTarget = "head";
// A pose whose corners reproject worse than this (RMS, pixels) is not published: a tag placed
// wrongly in body.json, a false detection with a body id, or motion blur.
constexpr double kDefaultMaxRms_px = 4.0;
// libapriltag's decision margins of real tags at head-tracking range are ~50-200; false quads in
// clutter mostly stay below 20.
constexpr float kDefaultMinDecisionMargin = 30.0f;

// --- spec options ------------------------------------------------------------------------------

std::optional<double> parseDouble(std::string_view text) {
    double value = 0.0;
    const auto [end, failure] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (failure != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
    return value;
}

std::optional<int> parseInt(std::string_view text) {
    int value = 0;
    const auto [end, failure] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (failure != std::errc() || end != text.data() + text.size()) return std::nullopt;
    return value;
}

std::optional<std::vector<int>> parseIdList(std::string_view text) {
    std::vector<int> ids;
    while (true) {
        const std::size_t comma = text.find(',');
        const auto id = parseInt(text.substr(0, comma));
        if (!id || *id < 0 || *id > kLargestTag36h11Id) return std::nullopt;
        ids.push_back(*id);
        if (comma == std::string_view::npos) return ids;
        text.remove_prefix(comma + 1);
    }
}

// An image sequence pattern has exactly one integer conversion (%d, %4d or %04d) and no other
// '%': it is handed to snprintf, so anything else would be undefined behaviour.
bool isSequencePattern(std::string_view location, bool& wellFormed) {
    const std::size_t percent = location.find('%');
    if (percent == std::string_view::npos) return false;
    std::size_t i = percent + 1;
    while (i < location.size() && location[i] >= '0' && location[i] <= '9') ++i;
    wellFormed = i < location.size() && location[i] == 'd' && i - percent <= 4 &&
                 location.find('%', i) == std::string_view::npos;
    return true;
}

std::string formatSequenceFile(const std::string& pattern, int index) {
    char name[4096];
    std::snprintf(name, sizeof name, pattern.c_str(), index);
    return name;
}

bool isAllDigits(std::string_view text) {
    return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// --- the device --------------------------------------------------------------------------------

enum class Source { CameraIndex, CameraPath, VideoFile, ImageSequence };

struct DeviceConfig {
    std::string specText;
    std::string location;
    Source source = Source::VideoFile;
    int cameraIndex = -1;  ///< N of /dev/videoN for Source::CameraIndex
    CameraIntrinsics intrinsics;
    AprilTagBody body;
    AprilTagDetectorSettings detectorSettings;
    double maxRms_px = kDefaultMaxRms_px;
};

class AprilTagDevice final : public TrackerDevice {
public:
    explicit AprilTagDevice(DeviceConfig config)
        : m_config(std::move(config)), m_detector(m_config.detectorSettings) {}

    void open() override;
    PollStatus poll(std::chrono::milliseconds timeout, SampleSink& sink) override;
    void close() noexcept override;

private:
    bool isCamera() const noexcept {
        return m_config.source == Source::CameraIndex || m_config.source == Source::CameraPath;
    }
    std::string cameraIndexPath() const { return "/dev/video" + std::to_string(m_config.cameraIndex); }
    /// "tracker 'SPEC'": where every message of the device says it is.
    std::string where() const { return "tracker '" + m_config.specText + "'"; }

    DeviceConfig m_config;
    AprilTagDetector m_detector;
    cv::VideoCapture m_capture;
    cv::Mat m_frame, m_gray;
    std::uint64_t m_frameIndex = 0;
    // The last published pose picks between IPPE's two mirror solutions when a frontal tag
    // makes them nearly equally good.
    std::optional<RigidTransform> m_lastPose;
};

void AprilTagDevice::open() {
    close();
    const std::string& location = m_config.location;
    // Checking for the file first keeps OpenCV from logging a warning on every reopen attempt
    // while the camera is unplugged.
    bool exists = true;
    switch (m_config.source) {
    case Source::CameraIndex: exists = std::filesystem::exists(cameraIndexPath()); break;
    case Source::CameraPath:
    case Source::VideoFile: exists = std::filesystem::exists(location); break;
    case Source::ImageSequence:
        exists = std::filesystem::exists(formatSequenceFile(location, 0)) ||
                 std::filesystem::exists(formatSequenceFile(location, 1));
        break;
    }
    if (!exists) {
        const std::string shown = m_config.source == Source::CameraIndex ? cameraIndexPath() : location;
        throw Error(where(), "\"" + shown + "\" not found");
    }
    std::string failure;  // what went wrong once the capture was opening; thrown after it is released
    try {
        switch (m_config.source) {
        case Source::CameraIndex: m_capture.open(m_config.cameraIndex, cv::CAP_V4L2); break;
        case Source::CameraPath: m_capture.open(location, cv::CAP_V4L2); break;
        case Source::VideoFile: m_capture.open(location, cv::CAP_ANY); break;
        case Source::ImageSequence: m_capture.open(location, cv::CAP_IMAGES); break;
        }
        if (!m_capture.isOpened()) throw Error(where(), "cannot open \"" + location + "\"");
        if (isCamera()) {
            // The calibration holds only at its own image size (640x480 for the head tracker).
            m_capture.set(cv::CAP_PROP_FRAME_WIDTH, m_config.intrinsics.width);
            m_capture.set(cv::CAP_PROP_FRAME_HEIGHT, m_config.intrinsics.height);
            const int width = static_cast<int>(m_capture.get(cv::CAP_PROP_FRAME_WIDTH));
            const int height = static_cast<int>(m_capture.get(cv::CAP_PROP_FRAME_HEIGHT));
            if (width != m_config.intrinsics.width || height != m_config.intrinsics.height)
                failure = "camera gives " + std::to_string(width) + "x" + std::to_string(height) +
                          " but camera.json is calibrated for " + std::to_string(m_config.intrinsics.width) + "x" +
                          std::to_string(m_config.intrinsics.height);
        }
    } catch (const cv::Exception& exception) {
        failure = "cannot open \"" + location + "\" (" + exception.what() + ")";
    }
    if (!failure.empty()) {
        close();
        throw Error(where(), failure);
    }
    m_frameIndex = 0;
    m_lastPose.reset();
}

PollStatus AprilTagDevice::poll(std::chrono::milliseconds /*timeout*/, SampleSink& sink) {
    // A camera read blocks until its next frame (<= 1/30 s), within any sensible poll timeout;
    // a file read does not block at all.
    if (!m_capture.isOpened()) return isCamera() ? PollStatus::Lost : PollStatus::Finished;
    bool haveFrame = false;
    try {
        // OpenCV counts an image sequence's files when opening it; stopping at that count spares
        // the warning it logs for reading past the last one.
        if (m_config.source == Source::ImageSequence &&
            m_capture.get(cv::CAP_PROP_POS_FRAMES) >= m_capture.get(cv::CAP_PROP_FRAME_COUNT))
            return PollStatus::Finished;
        haveFrame = m_capture.read(m_frame);
    } catch (const cv::Exception&) {
        haveFrame = false;
    }
    if (!haveFrame || m_frame.empty()) return isCamera() ? PollStatus::Lost : PollStatus::Finished;
    const double frameTime_s = sink.clock().now_s();
    const std::uint64_t frameIndex = m_frameIndex++;
    sink.countPacket();

    const CameraIntrinsics& intrinsics = m_config.intrinsics;
    if (m_frame.cols != intrinsics.width || m_frame.rows != intrinsics.height) {
        sink.countMalformed(where() + ": frame is " + std::to_string(m_frame.cols) + "x" + std::to_string(m_frame.rows) +
                            ", camera.json is " + std::to_string(intrinsics.width) + "x" +
                            std::to_string(intrinsics.height));
        return PollStatus::Ok;
    }
    const int channels = m_frame.channels();
    if (m_frame.depth() != CV_8U || (channels != 1 && channels != 3 && channels != 4)) {
        sink.countMalformed(where() + ": frame is not 8-bit grey or colour");
        return PollStatus::Ok;
    }
    const cv::Mat* gray = &m_frame;
    if (channels != 1) {
        cv::cvtColor(m_frame, m_gray, channels == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
        gray = &m_gray;
    }
    const GrayImageView view{gray->cols, gray->rows, static_cast<int>(gray->step[0]), gray->ptr<std::uint8_t>()};
    const std::vector<AprilTagDetection> detections = m_detector.detect(view);
    const auto pose = estimateBodyPose(detections, intrinsics, m_config.body, m_lastPose);
    if (!pose || pose->rms_px > m_config.maxRms_px) {
        m_lastPose.reset();  // the hint is for the next frame only
        return PollStatus::Ok;
    }

    TrackerSample sample;
    sample.time_s = frameTime_s;
    sample.frame = frameIndex;
    sample.pose = {pose->T_camera_body.translation_m, pose->T_camera_body.rotation};
    sample.hasPose = true;
    sample.quality = static_cast<float>(std::clamp(1.0 - pose->rms_px / m_config.maxRms_px, 0.0, 1.0));
    sink.publish(kHeadTarget, sample);
    m_lastPose = pose->T_camera_body;
    return PollStatus::Ok;
}

void AprilTagDevice::close() noexcept {
    try {
        m_capture.release();
    } catch (...) {
        // Releasing a capture whose device vanished may throw inside OpenCV; it is closed either way.
    }
    m_lastPose.reset();
}

// configFromSpec() and its parts read everything of an `apriltag:` spec; each throws cw::Error
// "tracker 'SPEC': ..." (`where`) naming the bad option.

/// What kind of source the spec's location is.
void readLocation(const TrackerSpec& spec, const std::string& where, DeviceConfig& config) {
    config.location = spec.location;
    if (config.location.empty()) throw Error(where, "needs a camera, video file or image sequence after \"apriltag:\"");
    bool wellFormedPattern = false;
    if (isAllDigits(config.location)) {
        const auto index = parseInt(config.location);
        if (!index) throw Error(where, "camera number " + config.location + " is out of range");
        config.source = Source::CameraIndex;
        config.cameraIndex = *index;
    } else if (config.location.starts_with("/dev/")) {
        config.source = Source::CameraPath;
    } else if (isSequencePattern(config.location, wellFormedPattern)) {
        if (!wellFormedPattern)
            throw Error(where, "image sequence \"" + config.location + "\" needs exactly one %d, %Nd or %0Nd");
        config.source = Source::ImageSequence;
    }
}

/// The tags to track: `body` (narrowed to `tags`) or the single tag of `tags` and `tag_size`.
AprilTagBody readBody(const TrackerSpec& spec, const std::string& where, double tagSize_m) {
    std::optional<std::vector<int>> ids;
    if (const auto text = spec.option("tags")) {
        ids = parseIdList(*text);
        if (!ids)
            throw Error(where, "tags must be comma-separated tag36h11 ids 0.." + std::to_string(kLargestTag36h11Id) +
                                   " (got \"" + *text + "\")");
    }
    if (const auto bodyPath = spec.option("body")) {
        // The file's message, with the spec that names it.
        AprilTagBody body = withContext(where, [&] { return readAprilTagBodyJson(*bodyPath, tagSize_m); });
        if (ids) {
            std::erase_if(body.tags, [&](const AprilTagOnBody& tag) {
                return std::find(ids->begin(), ids->end(), tag.id) == ids->end();
            });
            if (body.tags.empty()) throw Error(where, "none of tags=" + *spec.option("tags") + " is in " + *bodyPath);
        }
        return body;
    }
    if (tagSize_m <= 0.0) throw Error(where, "needs tag_size=METRES (the black border's edge) or body=body.json");
    if (ids && ids->size() != 1)
        throw Error(where, "tags=" + *spec.option("tags") + " names several tags: place them with body=body.json");
    return singleTagBody(ids ? ids->front() : 0, tagSize_m);
}

/// The option `key` as a number that `accept` takes, or `fallback` when absent; `what` says what
/// it must be ("an integer 1..64").
template <typename Number, typename Accept>
Number readNumberOption(const TrackerSpec& spec, const std::string& where, const char* key, Number fallback,
                        const char* what, Accept accept) {
    const auto text = spec.option(key);
    if (!text) return fallback;
    const std::optional<Number> value = [&]() -> std::optional<Number> {
        if constexpr (std::is_integral_v<Number>) return parseInt(*text);
        else return parseDouble(*text);
    }();
    if (!value || !accept(*value))
        throw Error(where, std::string(key) + " must be " + what + " (got \"" + *text + "\")");
    return *value;
}

DeviceConfig configFromSpec(const TrackerSpec& spec) {
    const std::string where = "tracker '" + spec.text + "'";
    static constexpr std::array<std::string_view, 8> kKnownOptions{
        "tag_size", "camera", "tags", "body", "threads", "decimate", "min_margin", "max_rms_px"};
    for (const auto& [key, value] : spec.options)
        if (std::find(kKnownOptions.begin(), kKnownOptions.end(), key) == kKnownOptions.end())
            throw Error(where, "unknown option \"" + key + "\"");

    DeviceConfig config;
    config.specText = spec.text;
    readLocation(spec, where, config);
    const double tagSize_m = readNumberOption(spec, where, "tag_size", 0.0, "a positive number of metres",
                                              [](double v) { return v > 0.0; });
    const auto cameraPath = spec.option("camera");
    if (!cameraPath) throw Error(where, "needs camera=camera.json (the calibrated intrinsics)");
    config.intrinsics = withContext(where, [&] { return readCameraJson(*cameraPath); });
    config.body = readBody(spec, where, tagSize_m);

    AprilTagDetectorSettings& detector = config.detectorSettings;
    detector = headTrackerDetectorSettings();
    detector.threads = readNumberOption(spec, where, "threads", detector.threads, "an integer 1..64",
                                        [](int v) { return v >= 1 && v <= 64; });
    const double decimate = readNumberOption(spec, where, "decimate", double{detector.quadDecimate}, "a number 1..8",
                                             [](double v) { return v >= 1.0 && v <= 8.0; });
    const double minMargin = readNumberOption(spec, where, "min_margin", double{detector.minDecisionMargin},
                                              "a number >= 0", [](double v) { return v >= 0.0; });
    detector.quadDecimate = static_cast<float>(decimate);
    detector.minDecisionMargin = static_cast<float>(minMargin);
    config.maxRms_px = readNumberOption(spec, where, "max_rms_px", kDefaultMaxRms_px, "a positive number of pixels",
                                        [](double v) { return v > 0.0; });
    return config;
}

}  // namespace

AprilTagDetectorSettings headTrackerDetectorSettings() noexcept {
    AprilTagDetectorSettings settings;
    settings.threads = 2;
    // 1.5 rather than the common 2: at 2 a 4 cm tag is lost beyond ~1.3 m and corners of tags
    // under ~25 px wobble by 0.2-0.5 px; 1.5 still runs at >100 Hz on two cores (640x480).
    settings.quadDecimate = 1.5f;
    settings.refineEdges = true;
    // libapriltag's 5 thresholds sensor noise on flat walls into thousands of specks it then
    // has to reject (17 ms a frame with noise of 3 grey levels); 20 costs nothing on printed
    // tags, whose black and white differ by 60 or more even in dim rooms.
    settings.minWhiteBlackDifference = 20;
    settings.maxHamming = 1;
    settings.minDecisionMargin = kDefaultMinDecisionMargin;
    return settings;
}

std::unique_ptr<TrackerDevice> makeAprilTagDevice(const TrackerSpec& spec) {
    return std::make_unique<AprilTagDevice>(configFromSpec(spec));
}

AprilTagRate measureAprilTagRate(std::span<const std::filesystem::path> images, const CameraIntrinsics& intrinsics,
                                 const AprilTagBody& body, const AprilTagDetectorSettings& settings, int repeats) {
    if (images.empty()) throw Error("measureAprilTagRate: no images");
    std::vector<cv::Mat> grays;
    for (const std::filesystem::path& path : images) {
        if (!std::filesystem::exists(path)) throw Error(path.string(), "image not found");
        cv::Mat gray = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
        if (gray.empty()) throw Error(path.string(), "cannot read image");
        grays.push_back(std::move(gray));
    }
    AprilTagDetector detector(settings);
    AprilTagRate rate;
    using Clock = std::chrono::steady_clock;
    Clock::duration detectTime{}, poseTime{};
    for (int repeat = 0; repeat < std::max(1, repeats); ++repeat) {
        for (const cv::Mat& gray : grays) {
            const auto start = Clock::now();
            const auto detections =
                detector.detect({gray.cols, gray.rows, static_cast<int>(gray.step[0]), gray.ptr<std::uint8_t>()});
            const auto detected = Clock::now();
            const auto pose = estimateBodyPose(detections, intrinsics, body);
            poseTime += Clock::now() - detected;
            detectTime += detected - start;
            ++rate.frames;
            rate.detections += detections.size();
            if (pose) ++rate.poses;
        }
    }
    const auto toMs = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
    rate.detect_ms = toMs(detectTime) / static_cast<double>(rate.frames);
    rate.pose_ms = toMs(poseTime) / static_cast<double>(rate.frames);
    rate.rate_hz = 1000.0 / std::max(1e-9, rate.detect_ms + rate.pose_ms);
    return rate;
}

}  // namespace cw::tracking
