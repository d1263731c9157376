#include <cw/tracking/SpaceMouse.h>

#include <cw/tracking/Tracker.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>

#include <cw/core/Error.h>

#include "HidRecording.h"
#include "HidReportSource.h"
#include "PlaybackClock.h"
#include "SpaceMouseDriver.h"

namespace cw::tracking {
namespace {

// The 0x046d ids are spacenavd's device table (FreeSpacenav/spacenavd src/dev.c, devid_list),
// which accepts every 0x256f device besides. The 0x256f product ids are those named by OCCT
// (src/WNT/WNT_HIDSpaceMouse.cxx) and pyspacemouse; 0xc636 (SpaceMouse Module) only by our notes.
constexpr std::array<SpaceMouseModel, 19> kKnownModels{{
    {0x046d, 0xc603, "SpaceMouse Plus XT"},
    {0x046d, 0xc605, "CADMan"},
    {0x046d, 0xc606, "SpaceMouse Classic"},
    {0x046d, 0xc621, "SpaceBall 5000"},
    {0x046d, 0xc623, "SpaceTraveler"},
    {0x046d, 0xc625, "SpacePilot"},
    {0x046d, 0xc626, "SpaceNavigator"},
    {0x046d, 0xc627, "SpaceExplorer"},
    {0x046d, 0xc628, "SpaceNavigator for Notebooks"},
    {0x046d, 0xc629, "SpacePilot Pro"},
    {0x046d, 0xc62b, "SpaceMouse Pro"},
    {0x256f, 0xc62e, "SpaceMouse Wireless (cable)"},
    {0x256f, 0xc62f, "SpaceMouse Wireless (receiver)"},
    {0x256f, 0xc631, "SpaceMouse Pro Wireless (cable)"},
    {0x256f, 0xc632, "SpaceMouse Pro Wireless (receiver)"},
    {0x256f, 0xc633, "SpaceMouse Enterprise"},
    {0x256f, 0xc635, "SpaceMouse Compact"},
    {0x256f, 0xc636, "SpaceMouse Module"},
    {0x256f, 0xc652, "3Dconnexion Universal Receiver"},
}};

constexpr std::uint8_t kTranslationReport = 1;
constexpr std::uint8_t kRotationReport = 2;
constexpr std::uint8_t kButtonReport = 3;
constexpr std::size_t kAxisReportSize = 7;     // id + 3 x int16
constexpr std::size_t kMotionReportSize = 13;  // id + 6 x int16
/// Reports taken in one poll at most, so a device streaming at 1 kHz cannot hold the
/// device thread past its timeout.
constexpr int kMaxReportsPerPoll = 256;

float scaledAxis(const std::uint8_t* bytes) noexcept {
    const auto raw = static_cast<std::int16_t>(static_cast<std::uint16_t>(bytes[0] | (bytes[1] << 8)));
    return static_cast<float>(std::clamp(raw / kSpaceMouseFullScale, -1.0, 1.0));
}

/// -value, but +0 for 0: a puck at rest reads 0 on every axis, not -0 (which a CSV shows).
float negated(float value) noexcept { return 0.0f - value; }

// Raw HID x right, y toward the user, z down -> puck frame x right, y up, z toward the user (see
// SpaceMouse.h for the sources).
void setTranslation(SpaceMouseState& state, const std::uint8_t* xyz) noexcept {
    state.axes[0] = scaledAxis(xyz);
    state.axes[1] = negated(scaledAxis(xyz + 4));
    state.axes[2] = scaledAxis(xyz + 2);
}

void setRotation(SpaceMouseState& state, const std::uint8_t* xyz) noexcept {
    state.axes[3] = scaledAxis(xyz);
    state.axes[4] = negated(scaledAxis(xyz + 4));
    state.axes[5] = scaledAxis(xyz + 2);
}

SpaceMouseReport classify(std::span<const std::uint8_t> report, SpaceMouseState& state) noexcept {
    if (report.empty()) return SpaceMouseReport::Truncated;
    const std::size_t size = report.size();
    switch (report[0]) {
    case kTranslationReport:
        if (size == kAxisReportSize) {
            setTranslation(state, report.data() + 1);
            return SpaceMouseReport::Translation;
        }
        if (size == kMotionReportSize) {
            setTranslation(state, report.data() + 1);
            setRotation(state, report.data() + 7);
            return SpaceMouseReport::Motion;
        }
        return size < kMotionReportSize ? SpaceMouseReport::Truncated : SpaceMouseReport::Malformed;
    case kRotationReport:
        if (size == kAxisReportSize) {
            setRotation(state, report.data() + 1);
            return SpaceMouseReport::Rotation;
        }
        return size < kAxisReportSize ? SpaceMouseReport::Truncated : SpaceMouseReport::Malformed;
    case kButtonReport: {
        if (size < 2) return SpaceMouseReport::Truncated;
        // The SpaceNavigator sends 2 bitmask bytes, the SpaceMouse Pro 4; TrackerSample has 32 bits.
        std::uint32_t buttons = 0;
        for (std::size_t i = std::min<std::size_t>(size - 1, 4); i > 0; --i) buttons = (buttons << 8) | report[i];
        state.buttons = buttons;
        return SpaceMouseReport::Buttons;
    }
    default:
        return SpaceMouseReport::Unknown;
    }
}

std::string describeFault(std::span<const std::uint8_t> report) {
    if (report.empty()) return "spacemouse: empty HID report";
    const unsigned id = report[0];
    const char* expected = id == kTranslationReport ? "7 or 13" : id == kRotationReport ? "7" : "2 or more";
    return "spacemouse: HID report " + std::to_string(id) + " has " + std::to_string(report.size()) +
           " bytes, expected " + expected;
}

/// One driver for live devices and recordings: a source of reports (made anew on every scan, so a
/// replugged device is found again), the decoder, optionally a recording of the reports, and the
/// hot-plug news that say when scanning is worth it (RescanSchedule.h).
class SpaceMouseDevice final : public TrackerDevice {
public:
    SpaceMouseDevice(detail::HidSourceFactory makeSource, detail::HotplugNews news,
                     std::optional<detail::HidRecordingWriter> recorder)
        : m_makeSource(std::move(makeSource)), m_news(std::move(news)), m_schedule(m_news.arrivals, m_news.timing),
          m_recorder(std::move(recorder)), m_recordingStart(std::chrono::steady_clock::now()) {}
    ~SpaceMouseDevice() override {
        if (!m_recorder) return;
        try {
            m_recorder->commit();
        } catch (const std::exception& failure) {
            // A destructor does not throw; there is no sink left to tell.
            std::fprintf(stderr, "spacemouse: recording lost: %s\n", failure.what());
        }
    }

    void open() override {
        const auto now = std::chrono::steady_clock::now();
        // Nothing arrived since the last scan found nothing: it would find nothing again.
        if (!m_schedule.scanDue(now)) throw Error(m_lastScanError);
        try {
            m_source = m_makeSource();
        } catch (const Error& failure) {
            m_schedule.scanned(false, now);
            m_lastScanError = failure.what() + m_news.waitingNote;
            throw Error(m_lastScanError);
        }
        m_schedule.scanned(true, now);
        m_location = m_source->usbLocation();
        if (m_news.arrivals) m_news.arrivals->discardDepartures();
        m_decoder.resetState();
    }

    PollStatus poll(std::chrono::milliseconds timeout, SampleSink& sink) override {
        if (!m_source) return PollStatus::Lost;
        if (m_location && m_news.arrivals && m_news.arrivals->takeDeparture(*m_location)) return lose(sink);
        PollStatus status = PollStatus::Ok;
        detail::HidRead read = m_source->read(m_buffer, timeout, sink.clock());
        for (int taken = 1;; ++taken) {
            if (read.status == detail::HidRead::Status::Timeout) break;
            if (read.status == detail::HidRead::Status::Finished) {
                status = PollStatus::Finished;
                break;
            }
            if (read.status == detail::HidRead::Status::Lost) {
                status = lose(sink);
                break;
            }
            handle(std::span<const std::uint8_t>(m_buffer.data(), read.length), read.recordedTime_us, sink);
            if (taken == kMaxReportsPerPoll) break;
            read = m_source->read(m_buffer, std::chrono::milliseconds(0), sink.clock());
        }
        flushRecording();
        return status;
    }

    void close() noexcept override {
        if (m_source) m_schedule.lost(std::chrono::steady_clock::now());
        m_source.reset();
        m_location.reset();
    }

    bool waitForArrival(std::chrono::milliseconds timeout) override { return m_schedule.waitUntilScanDue(timeout); }

private:
    PollStatus lose(SampleSink& sink) {
        // The last sample would otherwise hold the puck deflected for as long as it is away.
        m_decoder.resetState();
        publish(sink, std::nullopt);
        return PollStatus::Lost;
    }


private:
    void handle(std::span<const std::uint8_t> report, std::optional<std::uint64_t> recordedTime_us, SampleSink& sink) {
        record(report, recordedTime_us);
        const SpaceMouseReport kind = m_decoder.decode(report);
        switch (kind) {
        case SpaceMouseReport::Truncated: sink.countTruncated(describeFault(report)); return;
        case SpaceMouseReport::Malformed: sink.countMalformed(describeFault(report)); return;
        case SpaceMouseReport::Unknown: sink.countPacket(); return;
        default: break;
        }
        sink.countPacket();
        publish(sink, recordedTime_us);
    }

    void publish(SampleSink& sink, std::optional<std::uint64_t> recordedTime_us) {
        const SpaceMouseState& state = m_decoder.state();
        TrackerSample sample;
        sample.time_s = sink.clock().now_s();
        sample.deviceTime_s = recordedTime_us ? static_cast<double>(*recordedTime_us) * 1e-6
                                              : std::numeric_limits<double>::quiet_NaN();
        sample.frame = m_frame++;
        sample.hasPose = false;
        sample.buttons = state.buttons;
        sample.axisCount = static_cast<std::uint8_t>(state.axes.size());
        std::copy(state.axes.begin(), state.axes.end(), sample.axes.begin());
        sink.publish(kSpaceMouseTarget, sample);
    }

    void record(std::span<const std::uint8_t> report, std::optional<std::uint64_t> recordedTime_us) {
        if (!m_recorder) return;
        // A played-back report keeps its time, so re-recording a recording reproduces it.
        const std::uint64_t time_us =
            recordedTime_us ? *recordedTime_us
                            : static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                                             std::chrono::steady_clock::now() - m_recordingStart)
                                                             .count());
        try {
            m_recorder->append(time_us, report);
        } catch (const Error& failure) {
            stopRecording(failure);
        }
    }

    void flushRecording() {
        if (!m_recorder) return;
        try {
            m_recorder->flush();
        } catch (const Error& failure) {
            stopRecording(failure);
        }
    }

    void stopRecording(const Error& failure) {
        // The device goes on; only the recording stops, said once (there is no sink for it).
        std::fprintf(stderr, "spacemouse: recording stopped: %s\n", failure.what());
        m_recorder.reset();
    }

    detail::HidSourceFactory m_makeSource;
    detail::HotplugNews m_news;
    detail::RescanSchedule m_schedule;
    std::string m_lastScanError;
    std::optional<detail::UsbLocation> m_location;  // of the open device, when it is on the USB
    std::optional<detail::HidRecordingWriter> m_recorder;
    std::chrono::steady_clock::time_point m_recordingStart;
    std::unique_ptr<detail::HidReportSource> m_source;
    SpaceMouseDecoder m_decoder;
    std::array<std::uint8_t, detail::kMaxHidReportSize> m_buffer{};
    std::uint64_t m_frame = 0;
};

/// News from libusb when it can watch this machine's USB; otherwise none, and the open error says
/// that the tracker falls back to retrying by interval.
detail::HotplugNews usbHotplugNews(std::vector<detail::UsbId> ids) {
    detail::HotplugNews news;
    auto arrivals = std::make_shared<detail::DeviceArrivals>();
    auto monitor = std::make_unique<detail::UsbHotplugMonitor>(std::move(ids), arrivals);
    if (monitor->active()) {
        news.arrivals = std::move(arrivals);
        news.monitor = std::move(monitor);
        news.waitingNote = ", waiting for one to be plugged in (USB hot-plug)";
    } else {
        char interval[32];
        std::snprintf(interval, sizeof interval, "%g s", std::chrono::duration<double>(kReopenInterval).count());
        news.waitingNote = std::string(", retrying every ") + interval + " (no USB hot-plug: " +
                           monitor->unavailableReason() + ")";
    }
    return news;
}

}  // namespace

std::span<const SpaceMouseModel> knownSpaceMouseModels() noexcept { return kKnownModels; }

SpaceMouseReport SpaceMouseDecoder::decode(std::span<const std::uint8_t> report) noexcept {
    const SpaceMouseReport kind = classify(report, m_state);
    ++m_counts[static_cast<std::size_t>(kind)];
    return kind;
}

std::unique_ptr<TrackerDevice> makeSpaceMouseDevice(const TrackerSpec& spec) {
    const bool playback = !spec.location.empty();
    detail::checkKnownOptions(spec, playback ? std::initializer_list<std::string_view>{"speed", "record"}
                                             : std::initializer_list<std::string_view>{"serial", "path", "record"});

    detail::HidSourceFactory makeSource;
    std::optional<detail::HidSelector> live;
    if (playback) {
        const double speed = detail::parsePlaybackSpeed(spec);
        auto shared = std::make_shared<const std::vector<detail::HidRecord>>(detail::readHidRecording(spec.location));
        makeSource = [shared, speed]() -> std::unique_ptr<detail::HidReportSource> {
            return std::make_unique<detail::RecordedHidSource>(shared, speed);
        };
    } else {
        detail::HidSelector selector;
        selector.deviceKind = "SpaceMouse";
        for (const SpaceMouseModel& model : kKnownModels) selector.knownIds.push_back({model.vendorId, model.productId});
        selector.serial = spec.option("serial");
        selector.path = spec.option("path");
        if (selector.serial && selector.path) throw Error("give serial or path, not both");
        makeSource = [selector]() -> std::unique_ptr<detail::HidReportSource> {
            return detail::LiveHidSource::open(selector);
        };
        live = std::move(selector);
    }

    std::optional<detail::HidRecordingWriter> recorder;
    if (const std::optional<std::string> recordPath = spec.option("record"))
        recorder = detail::HidRecordingWriter::create(*recordPath);
    // A node given by path may hold any id, so then every USB arrival is news.
    detail::HotplugNews news;
    if (live) news = usbHotplugNews(live->path ? std::vector<detail::UsbId>{} : live->knownIds);
    return detail::makeSpaceMouseDriver(std::move(makeSource), std::move(news), std::move(recorder));
}

namespace detail {

std::unique_ptr<TrackerDevice> makeSpaceMouseDriver(HidSourceFactory makeSource, HotplugNews news,
                                                    std::optional<HidRecordingWriter> recorder) {
    return std::make_unique<SpaceMouseDevice>(std::move(makeSource), std::move(news), std::move(recorder));
}

}  // namespace detail

}  // namespace cw::tracking
