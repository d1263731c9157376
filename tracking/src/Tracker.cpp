#include <cw/tracking/Tracker.h>

#include <condition_variable>
#include <limits>
#include <mutex>

#include <cw/core/Error.h>

#include <cw/tracking/AprilTagTracker.h>
#include <cw/tracking/DTrack.h>
#include <cw/tracking/OpenTrack.h>
#include <cw/tracking/Replay.h>
#include <cw/tracking/SpaceMouse.h>

namespace cw::tracking {

struct Tracker::Counters {
    std::atomic<std::uint64_t> packets{0}, samples{0}, malformed{0}, truncated{0}, reordered{0}, dropped{0},
        reconnects{0};
    std::atomic<bool> connected{false}, finished{false};
    std::atomic<double> playedUpTo_s{-std::numeric_limits<double>::infinity()};
    mutable std::mutex errorMutex;  // guards lastError only; never taken on the render thread's hot path
    std::string lastError;
    // waitUntil(): taken by the device thread once per change, never by the render thread.
    mutable std::mutex changeMutex;
    mutable std::condition_variable changed;

    void notifyChange() {
        { const std::lock_guard lock(changeMutex); }  // a waiter is either before its check or waiting
        changed.notify_all();
    }

    void setError(std::string_view error) {
        const std::lock_guard lock(errorMutex);
        lastError = std::string(error);
    }

    // For the thread's last words, where nothing may throw: a message lost to a failing
    // allocation or lock is better than std::terminate().
    void setErrorNoexcept(std::string_view kind, std::string_view what) noexcept {
        try {
            setError(std::string(kind) + std::string(what));
        } catch (...) {
        }
    }
    void notifyChangeNoexcept() noexcept {
        try {
            notifyChange();
        } catch (...) {
        }
    }
};

/// What a device thread hands its samples to: into the wall frame, onto the board, to the listener.
class Tracker::Sink final : public SampleSink {
public:
    explicit Sink(Tracker& tracker) : m_tracker(tracker) {}

    void publish(std::string_view target, const TrackerSample& sample) override {
        Counters& counters = *m_tracker.m_counters;
        const std::optional<std::size_t> slot = m_tracker.m_board.slotFor(target);
        if (!slot) {
            counters.dropped.fetch_add(1, std::memory_order_relaxed);
            return;
        }
        TrackerSample wall = sample;
        if (wall.hasPose) wall.pose = m_tracker.m_options.T_wall_device.apply(sample.pose);
        m_tracker.m_board.publish(*slot, wall);
        counters.samples.fetch_add(1, std::memory_order_relaxed);
        if (m_tracker.m_options.onSample) m_tracker.m_options.onSample(target, wall);
        counters.notifyChange();
    }
    void countPacket() noexcept override { m_tracker.m_counters->packets.fetch_add(1, std::memory_order_relaxed); }
    void countMalformed(std::string_view what) noexcept override {
        m_tracker.m_counters->malformed.fetch_add(1, std::memory_order_relaxed);
        remember("malformed input", what);
    }
    void countTruncated(std::string_view what) noexcept override {
        m_tracker.m_counters->truncated.fetch_add(1, std::memory_order_relaxed);
        remember("truncated input", what);
    }
    void countReordered() noexcept override {
        m_tracker.m_counters->reordered.fetch_add(1, std::memory_order_relaxed);
    }
    const Clock& clock() const noexcept override { return *m_tracker.m_options.clock; }
    void playedUpTo(double clock_s) noexcept override {
        Counters& counters = *m_tracker.m_counters;
        if (clock_s <= counters.playedUpTo_s.load(std::memory_order_relaxed)) return;
        counters.playedUpTo_s.store(clock_s, std::memory_order_relaxed);
        counters.notifyChangeNoexcept();
    }

private:
    void remember(std::string_view kind, std::string_view what) noexcept {
        try {
            m_tracker.m_counters->setError(std::string(kind) + ": " + std::string(what));
        } catch (...) {
            // Out of memory while keeping a message: the counter still went up.
        }
    }
    Tracker& m_tracker;
};

namespace {

/// The device of `spec`; throws cw::Error naming the spec.
std::unique_ptr<TrackerDevice> makeDevice(const TrackerSpec& spec) {
    const std::string where = "tracker '" + spec.text + "'";
    using Factory = std::unique_ptr<TrackerDevice> (*)(const TrackerSpec&);
    Factory make = nullptr;
    if (spec.scheme == "dtrack") make = makeDTrackDevice;
    else if (spec.scheme == "opentrack") make = makeOpenTrackDevice;
    else if (spec.scheme == "spacemouse") make = makeSpaceMouseDevice;
    else if (spec.scheme == "apriltag") make = makeAprilTagDevice;
    else if (spec.scheme == "replay") make = makeReplayDevice;
    else throw Error(where, "unknown scheme '" + spec.scheme + "' (dtrack, opentrack, spacemouse, apriltag, replay)");
    return withContext(where, [&] { return make(spec); });  // the factory's message, with the spec it is about
}

}  // namespace

std::unique_ptr<Tracker> Tracker::open(std::string_view specText, TrackerOptions options) {
    const TrackerSpec spec = parseTrackerSpec(specText);
    return run(makeDevice(spec), spec.text, std::move(options));
}

std::unique_ptr<Tracker> Tracker::run(std::unique_ptr<TrackerDevice> device, std::string name,
                                      TrackerOptions options) {
    std::unique_ptr<Tracker> tracker(new Tracker(std::move(device), std::move(name), std::move(options)));
    tracker->m_thread = std::jthread([raw = tracker.get()] { raw->runLoop(); });
    return tracker;
}

Tracker::Tracker(std::unique_ptr<TrackerDevice> device, std::string name, TrackerOptions options)
    : m_device(std::move(device)), m_playsRecording(m_device->playsRecording()), m_name(std::move(name)), m_options(std::move(options)),
      m_counters(std::make_unique<Counters>()) {}

Tracker::~Tracker() {
    m_stop.store(true, std::memory_order_relaxed);
    if (m_thread.joinable()) m_thread.join();
}

void Tracker::runLoop() noexcept {
    // The thread's outer edge: what escapes the loop (out of memory, a device's waitForArrival()
    // throwing) ends the thread with its message kept, never std::terminate().
    Counters& counters = *m_counters;
    try {
        pollUntilStopped();
        return;
    } catch (const std::exception& e) {
        counters.setErrorNoexcept("device thread stopped: ", e.what());
    } catch (...) {
        counters.setErrorNoexcept("device thread stopped: ", "unknown exception");
    }
    m_device->close();
    counters.connected.store(false, std::memory_order_relaxed);
    counters.notifyChangeNoexcept();
}

bool Tracker::tryOpen() {
    // A failed open (cw::Error: the device is not there now) or a fault (any other exception)
    // is kept as lastError, as it was said, and retried by the caller.
    std::string failure;
    try {
        m_device->open();
        return true;
    } catch (const std::exception& e) {
        failure = e.what();
    } catch (...) {
        failure = "device fault: unknown exception in open()";
    }
    m_counters->setError(failure);
    return false;
}

void Tracker::pollUntilStopped() {
    Sink sink(*this);
    Counters& counters = *m_counters;
    // Between a failed open or a lost device and the next open: in short steps, so that the
    // destructor never waits a whole interval, and never not at all, so that a device that opens
    // and fails at once (a camera node that gives no frames) cannot spin the thread. A device that
    // hears it was plugged in ends the pause early (TrackerDevice::waitForArrival); not ending it
    // at once every time is then that device's duty. The interval itself is on the tracker's clock.
    const Clock& clock = *m_options.clock;
    const auto pauseBeforeReopening = [&] {
        const double reopenAt_s = clock.now_s() + std::chrono::duration<double>(kReopenInterval).count();
        while (!m_stop.load(std::memory_order_relaxed) && clock.now_s() < reopenAt_s) {
            if (m_device->waitForArrival(std::chrono::milliseconds(20))) break;
            clock.waitUntil(reopenAt_s, std::chrono::milliseconds(20));
        }
    };
    bool everOpened = false;
    while (!m_stop.load(std::memory_order_relaxed)) {
        if (!counters.connected.load(std::memory_order_relaxed)) {
            if (!tryOpen()) {
                counters.notifyChange();
                pauseBeforeReopening();
                continue;
            }
            if (everOpened) counters.reconnects.fetch_add(1, std::memory_order_relaxed);
            everOpened = true;
            counters.connected.store(true, std::memory_order_relaxed);
            counters.notifyChange();
        }
        PollStatus status = PollStatus::Lost;
        try {
            status = m_device->poll(kPollTimeout, sink);
        } catch (const std::exception& e) {
            counters.setError(std::string("device fault: ") + e.what());
        } catch (...) {
            counters.setError("device fault: unknown exception in poll()");
        }
        if (status != PollStatus::Ok) {
            m_device->close();
            counters.connected.store(false, std::memory_order_relaxed);
            if (status == PollStatus::Finished) counters.finished.store(true, std::memory_order_relaxed);
        }
        counters.notifyChange();  // faults counted during the poll, a loss, the end
        if (status == PollStatus::Ok) continue;
        if (status == PollStatus::Finished) return;
        pauseBeforeReopening();
    }
    m_device->close();
    counters.connected.store(false, std::memory_order_relaxed);
}

bool Tracker::connected() const noexcept { return m_counters->connected.load(std::memory_order_relaxed); }

bool Tracker::waitUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(m_counters->changeMutex);
    return m_counters->changed.wait_for(lock, timeout, done);
}

bool Tracker::awaitPlayback(double clock_s, std::chrono::milliseconds timeout) const {
    if (!m_playsRecording) return true;
    const Counters& c = *m_counters;
    return waitUntil([&] { return c.finished.load(std::memory_order_relaxed) || c.playedUpTo_s.load(std::memory_order_relaxed) >= clock_s; },
                     timeout);
}

TrackerStats Tracker::stats() const {
    const Counters& c = *m_counters;
    TrackerStats stats;
    stats.packets = c.packets.load(std::memory_order_relaxed);
    stats.samples = c.samples.load(std::memory_order_relaxed);
    stats.malformed = c.malformed.load(std::memory_order_relaxed);
    stats.truncated = c.truncated.load(std::memory_order_relaxed);
    stats.reordered = c.reordered.load(std::memory_order_relaxed);
    stats.dropped = c.dropped.load(std::memory_order_relaxed);
    stats.reconnects = c.reconnects.load(std::memory_order_relaxed);
    stats.connected = c.connected.load(std::memory_order_relaxed);
    stats.finished = c.finished.load(std::memory_order_relaxed);
    stats.playedUpTo_s = c.playedUpTo_s.load(std::memory_order_relaxed);
    const std::lock_guard lock(c.errorMutex);
    stats.lastError = c.lastError;
    return stats;
}

}  // namespace cw::tracking
