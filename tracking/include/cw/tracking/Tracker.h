#pragma once
/// \file
/// A running tracker: one device on its own thread, its samples mapped into the wall frame and
/// handed over lock-free. Made from a spec string (TrackerSpec.h):
///
///     auto tracker = Tracker::open("dtrack:udp://:5000", {.T_wall_device = calibrated});
///                                                     // throws cw::Error for a bad spec; an
///                                                     // absent device is no error
///     if (auto head = tracker->latest("body0")) ...   // render thread, never blocks
///
/// An absent, unplugged or failing device never stalls anyone: the thread retries opening it every
/// kReopenInterval and the render thread just sees no new samples (TargetFilter then holds and
/// eases).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <cw/tracking/Sample.h>
#include <cw/tracking/SampleBoard.h>
#include <cw/tracking/TrackerDevice.h>
#include <cw/tracking/TrackerSpec.h>

namespace cw::tracking {

/// How long a device thread waits in one poll (real time: it bounds how late a stop request is
/// seen), and between attempts to reopen a lost device (on the tracker's clock).
inline constexpr std::chrono::milliseconds kPollTimeout{100};
inline constexpr std::chrono::milliseconds kReopenInterval{500};

/// Fault and traffic counters; a snapshot (Tracker::stats()).
struct TrackerStats {
    std::uint64_t packets = 0;    ///< packets, reports or frames parsed
    std::uint64_t samples = 0;    ///< samples published
    std::uint64_t malformed = 0;  ///< inputs skipped as unparseable
    std::uint64_t truncated = 0;  ///< inputs skipped as cut off
    std::uint64_t reordered = 0;  ///< inputs skipped as older than one already used
    std::uint64_t dropped = 0;    ///< samples of targets beyond kMaxTargets
    std::uint64_t reconnects = 0; ///< times the device was lost and opened again
    bool connected = false;       ///< the device is open now
    bool finished = false;        ///< the input has ended (a replay played out)
    /// A replay: every row due at or before this clock time is out (-infinity before the first).
    double playedUpTo_s = -std::numeric_limits<double>::infinity();
    std::string lastError;        ///< the newest open failure or fault, one line; empty if none
};

struct TrackerOptions {
    /// Device frame to wall frame (from the wall file; set by calibration).
    RigidTransform T_wall_device;
    /// Called on the device thread with every sample after it is published (wall frame): the
    /// recorder and `citywall track` listen here. Must not block for long.
    std::function<void(std::string_view target, const TrackerSample&)> onSample;
    /// Stamps samples, paces replays and times reopen attempts. Must outlive the tracker; tests pass
    /// a ManualClock and drive it.
    const Clock* clock = &steadyClock();
};

class Tracker {
public:
    /// Parses `spec`, makes the device and starts its thread; never null. Throws cw::Error naming
    /// the spec ("tracker 'SPEC': ...") for an unknown scheme or bad options; a device that is
    /// merely absent now is retried instead.
    static std::unique_ptr<Tracker> open(std::string_view spec, TrackerOptions options);
    /// Runs an already made device (tests, custom drivers). `name` appears in messages.
    static std::unique_ptr<Tracker> run(std::unique_ptr<TrackerDevice> device, std::string name,
                                        TrackerOptions options);
    ~Tracker();  ///< stops the thread (within kPollTimeout) and closes the device
    Tracker(const Tracker&) = delete;
    Tracker& operator=(const Tracker&) = delete;

    /// Any thread, lock-free: the newest sample of `target` (wall frame).
    std::optional<TrackerSample> latest(std::string_view target) const { return m_board.latest(target); }
    const SampleBoard& board() const noexcept { return m_board; }
    std::vector<std::string> targets() const { return m_board.targets(); }
    /// A snapshot of the counters (takes a mutex for lastError: not for every frame).
    TrackerStats stats() const;
    /// Any thread, lock-free: the device is open now.
    bool connected() const noexcept;
    /// Blocks until `done()` holds or `timeout` passes; true when it held. `done` is checked at
    /// once and again after everything the device thread does (a sample, a fault, an open attempt,
    /// the end of the input), so a tool or test waits for a condition instead of sleeping. Never
    /// on the render thread; `done` must not call waitUntil().
    bool waitUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout) const;
    /// For runs that drive the tracker's clock (headless views on a ManualClock): blocks until a
    /// replay has published every row due at or before clock time `clock_s`, or has finished;
    /// true at once for a live device. false when `timeout` (real time) passed first.
    bool awaitPlayback(double clock_s, std::chrono::milliseconds timeout) const;
    const std::string& name() const noexcept { return m_name; }

private:
    class Sink;
    Tracker(std::unique_ptr<TrackerDevice> device, std::string name, TrackerOptions options);
    /// The device thread: pollUntilStopped() inside the edge that catches whatever it throws.
    void runLoop() noexcept;
    void pollUntilStopped();
    /// open() of the device; false, with its message as lastError, when it threw.
    bool tryOpen();

    std::unique_ptr<TrackerDevice> m_device;
    bool m_playsRecording = false;
    std::string m_name;
    TrackerOptions m_options;
    SampleBoard m_board;
    struct Counters;
    std::unique_ptr<Counters> m_counters;
    std::atomic<bool> m_stop{false};
    std::jthread m_thread;  // last: stops and joins before the members it uses go
};

}  // namespace cw::tracking
