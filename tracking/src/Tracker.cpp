#include <cw/tracking/Tracker.h>

#include <condition_variable>
#include <mutex>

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

std::unique_ptr<Tracker> Tracker::open(std::string_view specText, TrackerOptions options, std::string& error) {
    const std::optional<TrackerSpec> spec = parseTrackerSpec(specText, error);
    if (!spec) return nullptr;
    std::unique_ptr<TrackerDevice> device;
    std::string deviceError;
    if (spec->scheme == "dtrack") device = makeDTrackDevice(*spec, deviceError);
    else if (spec->scheme == "opentrack") device = makeOpenTrackDevice(*spec, deviceError);
    else if (spec->scheme == "spacemouse") device = makeSpaceMouseDevice(*spec, deviceError);
    else if (spec->scheme == "apriltag") device = makeAprilTagDevice(*spec, deviceError);
    else if (spec->scheme == "replay") device = makeReplayDevice(*spec, deviceError);
    else {
        error = "tracker '" + spec->text + "': unknown scheme '" + spec->scheme +
                "' (dtrack, opentrack, spacemouse, apriltag, replay)";
        return nullptr;
    }
    if (!device) {
        error = "tracker '" + spec->text + "': " + deviceError;
        return nullptr;
    }
    return run(std::move(device), spec->text, std::move(options));
}

std::unique_ptr<Tracker> Tracker::run(std::unique_ptr<TrackerDevice> device, std::string name,
                                      TrackerOptions options) {
    std::unique_ptr<Tracker> tracker(new Tracker(std::move(device), std::move(name), std::move(options)));
    tracker->m_thread = std::jthread([raw = tracker.get()] { raw->runLoop(); });
    return tracker;
}

Tracker::Tracker(std::unique_ptr<TrackerDevice> device, std::string name, TrackerOptions options)
    : m_device(std::move(device)), m_name(std::move(name)), m_options(std::move(options)),
      m_counters(std::make_unique<Counters>()) {}

Tracker::~Tracker() {
    m_stop.store(true, std::memory_order_relaxed);
    if (m_thread.joinable()) m_thread.join();
}

void Tracker::runLoop() {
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
            std::string error;
            bool opened = false;
            try {
                opened = m_device->open(error);
            } catch (const std::exception& e) {
                error = e.what();
            }
            if (!opened) {
                counters.setError(error);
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
        }
        counters.notifyChange();  // faults counted during the poll
        if (status == PollStatus::Ok) continue;
        m_device->close();
        counters.connected.store(false, std::memory_order_relaxed);
        if (status == PollStatus::Finished) counters.finished.store(true, std::memory_order_relaxed);
        counters.notifyChange();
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
    const std::lock_guard lock(c.errorMutex);
    stats.lastError = c.lastError;
    return stats;
}

}  // namespace cw::tracking
