#pragma once
/// \file
/// The interface every driver implements (DTrack, OpenTrack, SpaceMouse, AprilTag camera, replay)
/// and the sink it hands samples and faults to. A Tracker runs one device on its own thread:
/// open(), then poll() in a loop; a poll that reports the device lost closes it, and open() is
/// retried until the device is back (hot-plug). Between attempts the tracker waits through the
/// device's waitForArrival(), so a device that hears of its own arrival (USB hot-plug) ends the
/// wait at once. Nothing a device does can block the render thread, and the device thread is the
/// edge where a device's exceptions stop: nothing open() or poll() throws reaches another thread.

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include <cw/core/Clock.h>
#include <cw/tracking/Sample.h>

namespace cw::tracking {

/// Where a device thread puts what it received. Implemented by Tracker (which maps poses into the
/// wall frame, publishes them on its SampleBoard, records them and counts faults).
class SampleSink {
public:
    virtual ~SampleSink() = default;
    /// A sample of `target`, its pose (if any) in the *device* frame.
    virtual void publish(std::string_view target, const TrackerSample& sample) = 0;
    /// One packet, report or frame arrived and was parsed (whether or not it held samples).
    virtual void countPacket() noexcept = 0;
    /// Input that could not be parsed (garbage, a wrong size), skipped; `what` says why (one line).
    virtual void countMalformed(std::string_view what) noexcept = 0;
    /// Input that ended early (a cut-off packet or line), skipped.
    virtual void countTruncated(std::string_view what) noexcept = 0;
    /// A packet older than one already used (its frame counter went back), skipped.
    virtual void countReordered() noexcept = 0;
    /// The clock that stamps samples (TrackerSample::time_s) and paces recorded input: a device
    /// never reads the time any other way, so that tests can drive it.
    virtual const Clock& clock() const noexcept = 0;
    /// Recorded input only (TrackerDevice::playsRecording()): everything due at or before clock
    /// time `clock_s` has been published, so that an offline run that drives the clock can wait
    /// for the playback to catch up instead of racing it (Tracker::awaitPlayback()).
    virtual void playedUpTo(double /*clock_s*/) noexcept {}
};

enum class PollStatus {
    Ok,        ///< polled (with or without input); poll again
    Lost,      ///< the device went away (unplugged, socket error): close, then reopen until it is back
    Finished,  ///< the input has ended for good (a replay file played to its end)
};

class TrackerDevice {
public:
    virtual ~TrackerDevice() = default;
    /// Opens the device (binds the socket, opens the HID device or camera). Throws cw::Error with
    /// a one-line message when it is not there now; the tracker's device thread catches it, keeps
    /// the message as TrackerStats::lastError and retries.
    virtual void open() = 0;
    /// Waits at most `timeout` for input and hands everything that arrived to `sink`.
    virtual PollStatus poll(std::chrono::milliseconds timeout, SampleSink& sink) = 0;
    /// Releases the device; open() may follow.
    virtual void close() noexcept = 0;
    /// Waits, while the device is not open, at most `timeout` (real time) for a sign that open()
    /// is worth calling now; true when one came (the tracker then calls open() at once), false
    /// otherwise. The tracker calls it in short slices between a failed open() or a lost device and
    /// the next open(), and waits out the rest of each slice on its clock. The default has no such
    /// sign and returns false at once, so open() is retried every kReopenInterval (Tracker.h).
    virtual bool waitForArrival(std::chrono::milliseconds /*timeout*/) { return false; }
    /// Whether the device plays recorded input paced on the sink's clock (a replay file), and so
    /// reports SampleSink::playedUpTo(); a live device does not.
    virtual bool playsRecording() const noexcept { return false; }
};

}  // namespace cw::tracking
