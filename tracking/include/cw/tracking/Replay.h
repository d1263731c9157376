#pragma once
/// \file
/// Recorded tracking sessions: reading and writing our CSV format, reading motion-capture pose
/// files, and playing either back as a tracker device (`replay:FILE.csv`).
///
///     auto writer = ReplayWriter::create("session.csv");        // records a run ...
///     writer.write("head", sample, sample.time_s);
///     writer.commit();                                          // ... whole or not at all
///     auto tracker = Tracker::open("replay:session.csv?speed=max", {});   // plays it back
///
/// Failures throw cw::Error with a one-line message naming the file (or the spec).
///
/// Our format (kReplayCsvHeader): one header line, then one row per sample:
///
///     time_s,target,x_m,y_m,z_m,qw,qx,qy,qz,buttons,axes
///     12.5,head,0.1,1.7,0.6,1,0,0,0,0,
///     12.5,spacemouse,,,,,,,,3,0.5 0 -1 0 0 0
///
///   - time_s: seconds on the device's clock (any origin); rows play in file order, and a row
///     earlier than the one before it plays at once;
///   - target: the target's name (no commas, not empty);
///   - x_m..qz: position in metres and orientation as a unit quaternion (w first); all seven
///     empty for a sample without a pose. Replay publishes them as device-frame poses, so a
///     recording of Tracker's onSample (already wall frame) plays back with an identity
///     T_wall_device;
///   - buttons: an unsigned bitmask (bit i: button i), empty meaning 0;
///   - axes: up to kMaxAxes space-separated values in [-1, 1], possibly none.
/// Numbers are written shortest-round-trip (std::to_chars), so doubles come back bit-exact.
/// Quaternions: a norm within 1e-3 of 1 is accepted and normalised (files written with 6 digits
/// are off by ~1e-6); one within 1e-12 is kept exactly as written; anything else is an error.
///
/// Motion-capture files, told apart by their header `timestamp [ns],x,y,z,qx,qy,qz,qw` (a leading
/// '#' allowed): integer nanoseconds, metres, a scalar-*last* quaternion; one target, named by the
/// `target` option or else the file stem.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>

#include <cw/core/AtomicFile.h>
#include <cw/core/Clock.h>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <cw/tracking/Sample.h>
#include <cw/tracking/TrackerDevice.h>
#include <cw/tracking/TrackerSpec.h>

namespace cw::tracking {

inline constexpr std::string_view kReplayCsvHeader = "time_s,target,x_m,y_m,z_m,qw,qx,qy,qz,buttons,axes";
inline constexpr std::string_view kMocapCsvHeader = "timestamp [ns],x,y,z,qx,qy,qz,qw";

/// One row of a replay file.
struct ReplayRecord {
    std::string target;
    /// deviceTime_s: the row's file time; frame: the row's index among the file's data rows; pose
    /// (device frame), hasPose, buttons, axisCount, axes as the row says; time_s 0, quality 1.
    TrackerSample sample;
};

enum class ReplayFormat {
    Citywall,  ///< kReplayCsvHeader
    Mocap,     ///< kMocapCsvHeader
};

/// A whole replay file, parsed and checked.
class ReplayReader {
public:
    /// Reads `path`. `mocapTarget` names the target of a motion-capture file (empty: the file
    /// stem); our format names its own. Throws cw::Error "FILE:LINE: column 'NAME': what" (or
    /// "FILE: what") for a missing file, an unknown header, a wrong column count, a bad number, a
    /// partial pose, a non-unit quaternion or an axis out of range.
    static ReplayReader read(const std::filesystem::path& path, std::string_view mocapTarget = {});
    /// The same for a file's contents `text` already in memory; `sourceName` (a path) stands for
    /// the file in messages, in path() and, for a motion-capture file, as the default target.
    static ReplayReader parse(std::string_view text, std::string_view sourceName, std::string_view mocapTarget = {});

    ReplayFormat format() const noexcept { return m_format; }
    const std::vector<ReplayRecord>& records() const noexcept { return m_records; }
    const std::filesystem::path& path() const noexcept { return m_path; }

private:
    ReplayReader() = default;
    std::filesystem::path m_path;
    ReplayFormat m_format = ReplayFormat::Citywall;
    std::vector<ReplayRecord> m_records;
};

/// Writes our format atomically: rows go to a temporary file beside the destination (flushed
/// every second or so, so a crash loses little of it), and commit() renames it over the
/// destination; a writer destroyed, or abort()ed, before commit() removes the temporary and leaves
/// the destination as it was. One thread at a time (Tracker's onSample runs on the device thread).
class ReplayWriter {
public:
    /// Starts a recording for `destination` (header written). Throws cw::Error naming the file
    /// when the temporary file cannot be created. `clock` times the flushes (it must outlive the
    /// writer).
    static ReplayWriter create(const std::filesystem::path& destination, const Clock& clock = steadyClock());

    ReplayWriter(ReplayWriter&& other) noexcept = default;
    ReplayWriter& operator=(ReplayWriter&& other) noexcept = default;
    ReplayWriter(const ReplayWriter&) = delete;
    ReplayWriter& operator=(const ReplayWriter&) = delete;
    ~ReplayWriter() = default;  ///< the file's temporary is removed unless committed

    /// Appends a row for `target` at file time `time_s` (pass sample.time_s to record on the
    /// monotonic clock that all trackers share). false, and the writer failed (commit() says why),
    /// for a target that is empty or holds a comma or line break, a non-finite time, or a write error.
    /// Per sample (it runs on a device thread), so it does not throw.
    bool write(std::string_view target, const TrackerSample& sample, double time_s);

    /// Flushes, syncs and renames the file into place. Throws cw::Error naming the destination
    /// when anything failed, since create() included; the temporary is then removed.
    void commit();
    /// Drops the recording: removes the temporary file. Safe to call twice.
    void abort() noexcept;

    const std::filesystem::path& destination() const noexcept { return m_file.path(); }
    std::size_t rowsWritten() const noexcept { return m_rows; }

private:
    ReplayWriter(AtomicFileWriter file, const Clock& clock) : m_file(std::move(file)), m_clock(&clock) {}
    void fail(std::string message);

    AtomicFileWriter m_file;
    const Clock* m_clock;
    std::string m_error;  // the first failure; empty while all is well
    std::size_t m_rows = 0;
    double m_lastFlush_s = 0.0;
    std::string m_line;   // reused row buffer
};

/// Makes the device for `replay:FILE.csv[?speed=1|2.5|max][&loop=1][&target=NAME]`: plays the
/// file's rows in real time relative to its first row (`speed` times faster; `max`: as fast as
/// possible), each sample with time_s = the tracker's clock, deviceTime_s = the file time and
/// frame = the row index (counting on across loops), its pose in the device frame. `loop=1` starts
/// over at the end instead of finishing. `target` names a motion-capture file's target, and in our
/// format keeps only that target's rows. poll() returns within its timeout however far ahead the
/// next row is, and PollStatus::Finished once the last row is out. Never null; throws cw::Error
/// with a one-line message for a bad option or a file ReplayReader refuses, or one without
/// (matching) rows.
std::unique_ptr<TrackerDevice> makeReplayDevice(const TrackerSpec& spec);

}  // namespace cw::tracking
