// `citywall track SPEC [--count N] [--json]`: the poses a tracker receives, one line each, for
// setting up an installation (is the DTrack stream arriving? which body is the glasses? are the
// axes the wall's?).

#include "Commands.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cw/core/Clock.h>
#include <cw/render/WallConfig.h>
#include <cw/tracking/Tracker.h>

namespace cw::app {
namespace {

struct Printed {
    std::string target;
    tracking::TrackerSample sample;
};

std::string sampleLine(const Printed& printed, double start_s, bool asJson) {
    const tracking::TrackerSample& s = printed.sample;
    const double t = s.time_s - start_s;
    if (asJson) {
        nlohmann::json line{{"t", t}, {"target", printed.target}, {"frame", s.frame}, {"buttons", s.buttons}};
        if (s.hasPose) {
            line["p"] = {s.pose.position_m.x, s.pose.position_m.y, s.pose.position_m.z};
            line["q"] = {s.pose.orientation.w, s.pose.orientation.x, s.pose.orientation.y, s.pose.orientation.z};
            line["quality"] = s.quality;
        } else {
            line["p"] = nullptr;
            line["q"] = nullptr;
        }
        nlohmann::json axes = nlohmann::json::array();
        for (std::size_t i = 0; i < s.axisCount; ++i) axes.push_back(s.axes[i]);
        line["axes"] = std::move(axes);
        if (std::isfinite(s.deviceTime_s)) line["device_t"] = s.deviceTime_s;
        return line.dump();
    }
    char text[256];
    if (s.hasPose)
        std::snprintf(text, sizeof text, "%9.3f s  %-12s  p % .4f % .4f % .4f m  q % .4f % .4f % .4f % .4f  buttons %#x",
                      t, printed.target.c_str(), s.pose.position_m.x, s.pose.position_m.y, s.pose.position_m.z,
                      s.pose.orientation.w, s.pose.orientation.x, s.pose.orientation.y, s.pose.orientation.z, s.buttons);
    else
        std::snprintf(text, sizeof text, "%9.3f s  %-12s  (no pose)  buttons %#x", t, printed.target.c_str(), s.buttons);
    std::string out = text;
    if (s.axisCount > 0) {
        out += "  axes";
        for (std::size_t i = 0; i < s.axisCount; ++i) {
            char axis[16];
            std::snprintf(axis, sizeof axis, " % .3f", s.axes[i]);
            out += axis;
        }
    }
    return out;
}

}  // namespace

CommandRunner addTrackCommand(CLI::App& parent) {
    CLI::App* command = parent.add_subcommand("track", "Print the poses a tracker receives (wall frame), one line each");
    struct Raw {
        std::string spec;
        std::string wall;
        long long count = 0;
        double seconds = 0.0;
        bool json = false;
    };
    auto raw = std::make_shared<Raw>();
    command->add_option("spec", raw->spec,
                        "Tracker: dtrack:udp://:5000, opentrack:udp://:4242, spacemouse, "
                        "apriltag:/dev/video0?tag_size=0.04&camera=camera.json, replay:FILE.csv")
        ->required();
    command->add_option("--count", raw->count, "Stop after this many samples (default: until interrupted or the input ends)");
    command->add_option("--seconds", raw->seconds, "Stop after this many seconds");
    command->add_option("--wall", raw->wall, "Wall file whose tracker with this spec gives T_wall_device (default: identity)");
    command->add_flag("--json", raw->json, "One JSON object per line: t, target, frame, p [x,y,z], q [w,x,y,z], buttons, axes");
    return [raw] {
        tracking::TrackerOptions options;
        if (!raw->wall.empty()) {
            const render::WallConfig wall = render::loadWallConfig(raw->wall);
            for (const render::WallTracker& tracker : wall.trackers)
                if (tracker.spec == raw->spec) options.T_wall_device = {tracker.rotation, tracker.translation_m};
        }
        // The device thread queues, this thread prints: a slow terminal must not stall the device.
        std::mutex mutex;
        std::condition_variable arrived;
        std::deque<Printed> queue;
        options.onSample = [&](std::string_view target, const tracking::TrackerSample& sample) {
            {
                const std::lock_guard lock(mutex);
                queue.push_back({std::string(target), sample});
            }
            arrived.notify_one();
        };
        auto tracker = tracking::Tracker::open(raw->spec, options);
        const double start_s = steadyClock().now_s();
        long long printed = 0;
        std::string lastError;
        for (;;) {
            std::unique_lock lock(mutex);
            arrived.wait_for(lock, std::chrono::milliseconds(100), [&] { return !queue.empty(); });
            while (!queue.empty() && (raw->count <= 0 || printed < raw->count)) {
                const Printed next = std::move(queue.front());
                queue.pop_front();
                lock.unlock();
                std::printf("%s\n", sampleLine(next, start_s, raw->json).c_str());
                ++printed;
                lock.lock();
            }
            lock.unlock();
            std::fflush(stdout);
            const tracking::TrackerStats stats = tracker->stats();
            if (!stats.lastError.empty() && stats.lastError != lastError) {
                lastError = stats.lastError;
                std::fprintf(stderr, "citywall: track %s: %s\n", raw->spec.c_str(), lastError.c_str());
            }
            const bool enough = raw->count > 0 && printed >= raw->count;
            const bool late = raw->seconds > 0.0 && steadyClock().now_s() - start_s >= raw->seconds;
            const std::lock_guard check(mutex);
            if (enough || late || (stats.finished && queue.empty())) break;
        }
        const tracking::TrackerStats stats = tracker->stats();
        std::fprintf(stderr,
                     "citywall: track %s: %llu samples from %llu packets; %llu malformed, %llu truncated, %llu reordered, "
                     "%llu reconnects\n",
                     raw->spec.c_str(), static_cast<unsigned long long>(stats.samples),
                     static_cast<unsigned long long>(stats.packets), static_cast<unsigned long long>(stats.malformed),
                     static_cast<unsigned long long>(stats.truncated), static_cast<unsigned long long>(stats.reordered),
                     static_cast<unsigned long long>(stats.reconnects));
        return 0;
    };
}

}  // namespace cw::app
