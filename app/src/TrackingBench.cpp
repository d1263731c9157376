// `citywall bench tracking`: how long a tracker packet takes from the socket to a pose the render
// thread can read (DTrack and OpenTrack over loopback UDP, through the real drivers, threads and
// lock-free hand-over), and how fast the AprilTag head tracker runs on 640x480 camera frames.

#include "Commands.h"


#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include <cw/core/Clock.h>
#include <cw/core/Error.h>
#include <cw/tracking/AprilTagBody.h>
#include <cw/tracking/AprilTagTracker.h>
#include <cw/tracking/CameraModel.h>
#include <cw/tracking/DTrackWriter.h>
#include <cw/tracking/Tracker.h>

namespace cw::app {
namespace {

constexpr double kTargetLatency_ms = 1.0;  // the target, median and 99th percentile
constexpr double kTargetAprilTag_hz = 60.0;

struct TrackingBenchOptions {
    int packets = 2000;
    double rate_hz = 250.0;  // DTrack's usual rates are 60 to 300 Hz
    std::string images;      // default: the real 640x480 captures in the shared data
    std::string camera;      // camera.json; default: nominal 640x480 intrinsics (the rate does not depend on them)
    int repeats = 3;
    int gridRows = 6, gridCols = 6;  // the tags in the frames, as an AprilGrid
    double tagSize_m = 0.088;
    double tagSpacing = 0.3;
    int borderCells = 2;
};


struct Latency {
    double median_ms = 0.0;
    double p99_ms = 0.0;
    double max_ms = 0.0;
    std::size_t seen = 0;
    std::size_t sent = 0;
};


Latency summarise(std::vector<double> samples, std::size_t sent) {
    Latency latency;
    latency.sent = sent;
    latency.seen = samples.size();
    if (samples.empty()) return latency;
    std::sort(samples.begin(), samples.end());
    const auto at = [&](double q) { return samples[std::min(samples.size() - 1, static_cast<std::size_t>(q * samples.size()))]; };
    latency.median_ms = at(0.5);
    latency.p99_ms = at(0.99);
    latency.max_ms = samples.back();
    return latency;
}

/// Sends `packets` datagrams made by `packet(i)` at `rate_hz` to a tracker on a free port while
/// this thread watches the tracker's board as a render thread would (spinning, not blocking) and
/// times each new frame from just before its sendto() to the moment latest() returned it.
template <typename MakePacket>
Latency measure(const std::string& scheme, const std::string& target, const TrackingBenchOptions& options,
                MakePacket packet) {
    const int port = tracking::freeLoopbackUdpPort();
    if (port == 0) throw Error("bench tracking: no free loopback UDP port");
    const std::string spec = scheme + ":udp://127.0.0.1:" + std::to_string(port);
    auto tracker = withContext("bench tracking", [&] { return tracking::Tracker::open(spec, {}); });
    for (int i = 0; i < 200 && !tracker->connected(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!tracker->connected()) throw Error("bench tracking: " + scheme + " did not bind port " + std::to_string(port));

    const std::size_t count = static_cast<std::size_t>(options.packets);
    std::vector<std::atomic<double>> sentAt(count + 1);
    std::atomic<bool> done{false};
    std::thread sender([&] {
        tracking::UdpSender udp(port);
        const double period_s = 1.0 / options.rate_hz;
        const double start_s = steadyClock().now_s();
        for (std::size_t i = 1; i <= count; ++i) {
            while (steadyClock().now_s() < start_s + i * period_s) std::this_thread::yield();
            const std::string datagram = packet(i);
            sentAt[i].store(steadyClock().now_s(), std::memory_order_release);
            udp.send(datagram);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        done = true;
    });
    std::vector<double> latencies_ms;
    latencies_ms.reserve(count);
    std::uint64_t lastFrame = 0;
    while (!done) {
        const auto sample = tracker->latest(target);
        if (!sample || sample->frame == lastFrame) {
            std::this_thread::yield();
            continue;
        }
        const double now_s = steadyClock().now_s();
        lastFrame = sample->frame;
        if (lastFrame >= 1 && lastFrame <= count) {
            const double sent_s = sentAt[lastFrame].load(std::memory_order_acquire);
            if (sent_s > 0.0) latencies_ms.push_back((now_s - sent_s) * 1e3);
        }
    }
    sender.join();
    return summarise(std::move(latencies_ms), count);
}

/// Prints one row; true when the row meets the target (median and 99th percentile, every packet seen).
bool printLatency(const char* name, const Latency& latency) {
    std::printf("| %-28s | %6.3f ms | %6.3f ms | %6.3f ms | %zu of %zu | < %.0f ms |\n", name, latency.median_ms,
                latency.p99_ms, latency.max_ms, latency.seen, latency.sent, kTargetLatency_ms);
    return latency.seen == latency.sent && latency.median_ms < kTargetLatency_ms && latency.p99_ms < kTargetLatency_ms;
}

}  // namespace

CommandRunner addTrackingBenchCommand(CLI::App& bench) {
    auto options = std::make_shared<TrackingBenchOptions>();
    CLI::App* command = bench.add_subcommand(
        "tracking", "Packet to pose latency (DTrack, OpenTrack over loopback) and the AprilTag head tracker's rate");
    command->add_option("--packets", options->packets, "Packets per protocol")->check(CLI::Range(10, 1000000))->capture_default_str();
    command->add_option("--rate", options->rate_hz, "Packets per second")->check(CLI::Range(1.0, 10000.0))->capture_default_str();
    command->add_option("--images", options->images,
                        "Directory of 640x480 camera frames with tag36h11 tags (default: apriltag/yac_mocap_d435i/cam0 "
                        "of $CITYWALL_TEST_DATA or ../shared/data)");
    command->add_option("--camera", options->camera, "camera.json of the images (default: nominal 640x480 intrinsics)");
    command->add_option("--grid-rows", options->gridRows, "AprilGrid rows in the frames")->capture_default_str();
    command->add_option("--grid-cols", options->gridCols, "AprilGrid columns in the frames")->capture_default_str();
    command->add_option("--tag-size", options->tagSize_m, "Tag edge, metres")->capture_default_str();
    command->add_option("--border-cells", options->borderCells, "Tag border width in cells: 2 for Kalibr grids, 1 for plain tags")
        ->capture_default_str();
    command->add_option("--repeats", options->repeats, "Passes over the images")->check(CLI::Range(1, 100))->capture_default_str();
    return [options] {
        std::printf("## Packet arrival to pose available (loopback UDP, render thread polling latest())\n\n");
        std::printf("| protocol | median | 99th percentile | max | frames seen | target |\n|---|---|---|---|---|---|\n");
        const Latency dtrack = measure("dtrack", "body0", *options, [](std::size_t i) {
            tracking::DTrackPacketRecord packet;
            packet.frame = static_cast<std::uint32_t>(i);
            packet.timestamp_s = static_cast<double>(i) / 250.0;
            packet.bodies.push_back({.id = 0, .quality = 1.0, .position_m = {0.1, 1.7, 0.5}, .R_room_body = glm::dmat3(1.0)});
            packet.flysticks.push_back({.id = 0, .quality = 1.0, .position_m = {0.3, 1.2, 0.4}, .controllers = {0.0, 0.5}});
            return tracking::formatDTrackPacket(packet);
        });
        bool met = printLatency("DTrack 6d + 6df2", dtrack);
        const Latency opentrack = measure("opentrack", "head", *options, [](std::size_t i) {
            const double values[6] = {1.0 + 1e-3 * static_cast<double>(i % 100), 2.0, 60.0, 5.0, -3.0, 1.0};
            return std::string(reinterpret_cast<const char*>(values), sizeof values);  // little-endian x86
        });
        met = printLatency("OpenTrack 6 doubles", opentrack) && met;

        std::string images = options->images;
        if (images.empty()) {
            const char* root = std::getenv("CITYWALL_TEST_DATA");
            images = std::string(root && *root ? root : "../shared/data") + "/apriltag/yac_mocap_d435i/cam0";
        }
        std::vector<std::filesystem::path> frames;
        std::error_code listError;
        for (const auto& entry : std::filesystem::directory_iterator(images, listError)) {
            const std::string extension = entry.path().extension().string();
            if (extension == ".jpg" || extension == ".png") frames.push_back(entry.path());
        }
        if (listError || frames.empty())
            throw Error("bench tracking: no .jpg or .png frames in " + images +
                                     (listError ? " (" + listError.message() + ")" : std::string()));
        std::sort(frames.begin(), frames.end());
        tracking::CameraIntrinsics intrinsics;
        if (!options->camera.empty()) {
            intrinsics = withContext("bench tracking", [&] { return tracking::readCameraJson(options->camera); });
        } else {
            intrinsics.width = 640;
            intrinsics.height = 480;
            intrinsics.fx = intrinsics.fy = 615.0;  // a RealSense D435i colour camera at 640x480
            intrinsics.cx = 320.0;
            intrinsics.cy = 240.0;
        }
        // The default frames show Kalibr's 6x6 AprilGrid of 88 mm tags (2-cell borders).
        const tracking::AprilTagBody body = tracking::aprilGridBody(options->gridRows, options->gridCols, options->tagSize_m,
                                                                    options->tagSpacing);
        tracking::AprilTagDetectorSettings settings = tracking::headTrackerDetectorSettings();
        settings.borderCells = options->borderCells;
        const tracking::AprilTagRate rate = withContext("bench tracking", 
            [&] { return tracking::measureAprilTagRate(frames, intrinsics, body, settings, options->repeats); });
        std::printf("\n## AprilTag head tracker (tag36h11 detection + pose; %d threads, decimate %.1f, %zu-tag body)\n\n",
                    settings.threads, settings.quadDecimate, body.tags.size());
        std::printf("| frames | tags per frame | detect | pose | rate | target |\n|---|---|---|---|---|---|\n");
        std::printf("| %zu from %s | %.1f | %.2f ms | %.3f ms | %.0f Hz | >= %.0f Hz |\n", rate.frames, images.c_str(),
                    static_cast<double>(rate.detections) / static_cast<double>(std::max<std::size_t>(rate.frames, 1)),
                    rate.detect_ms, rate.pose_ms, rate.rate_hz, kTargetAprilTag_hz);
        met = met && rate.rate_hz >= kTargetAprilTag_hz;
        std::printf("\ntargets %s\n", met ? "met" : "NOT met");
        return met ? 0 : 1;
    };
}

}  // namespace cw::app
