#pragma once
// The MPI side of `citywall view --cluster` (issue 16): one process per node, each drawing its own
// screens of the wall, all from rank 0's frame state (FrameState.h). Rank 0 owns every input and
// the clock; the others only receive.
//
// Per frame, point to point with rank 0 (so that a missing rank is known by number):
//   rank 0 -> every rank: the frame state            (shareState)
//   every rank -> rank 0: ready, with the state's hash every 60 frames   (frameLock, after glFinish)
//   rank 0 -> every rank: go (swap), or stop with the reason            (frameLock)
// Every wait has a deadline (2 s by default) and MPI errors are returned, not fatal: a rank that
// dies or stalls (a lost node, a hung driver) ends the run on every other rank with one line that
// names it, instead of a hang. A rank that fails does not call MPI_Finalize (it would wait for the
// dead), so `mpirun` exits non-zero.
//
// Debian's OpenMPI, through its C API: the C++ bindings were deprecated by MPI-2.2 and removed
// by MPI-3.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <cw/core/Error.h>

namespace cw::app {

/// A fault of the cluster: a lost or stalled rank, state that diverged, ranks that disagree at
/// start. Its message is one line, the same on every rank that reports it.
class ClusterError : public Error {
public:
    /// Whether the rank has already printed it (it does at once: mpirun ends the job when any
    /// rank exits non-zero, so a rank that waits for main() to say it may be killed first).
    enum class Reported : bool { No, Yes };
    explicit ClusterError(const std::string& message, Reported reported = Reported::No) : Error(message), m_reported(reported) {}
    bool reported() const noexcept { return m_reported == Reported::Yes; }

private:
    Reported m_reported;
};

/// What the ranks must agree on before the first frame.
struct ClusterFingerprint {
    std::uint32_t sceneChecksum = 0;  ///< the scene file's own CRC-32
    std::uint64_t wallHash = 0;       ///< of the wall as parsed (formatWallConfig()), screens' nodes included
    std::uint64_t optionsHash = 0;    ///< of every command-line option that reaches the picture
    std::string version;              ///< the program's
    std::string scene;                ///< the scene file as named on that rank (for the message)
};

/// How often the ranks compare their states' hashes.
inline constexpr std::uint64_t kClusterHashInterval = 60;

/// Per-frame timings rank 0 keeps (bench cluster).
struct ClusterFrameTimes {
    double shareState_us = 0.0;
    double frameLock_us = 0.0;  ///< from this rank's ready to everyone's go
};

class ClusterLink {
public:
    /// Initialises MPI unless it is already (then the caller finalises it), on a communicator of
    /// its own; a process not started by mpirun is a cluster of one.
    /// \throws ClusterError when MPI cannot start.
    /// `hashInterval`: frames between two comparisons of the ranks' state hashes (frameLock).
    explicit ClusterLink(std::chrono::milliseconds deadline = std::chrono::milliseconds(2000),
                         std::uint64_t hashInterval = kClusterHashInterval);
    ~ClusterLink();
    ClusterLink(const ClusterLink&) = delete;
    ClusterLink& operator=(const ClusterLink&) = delete;

    int rank() const noexcept { return m_rank; }
    int size() const noexcept { return m_size; }
    bool root() const noexcept { return m_rank == 0; }

    /// Every rank's fingerprint against rank 0's. \throws ClusterError on every rank, naming the
    /// first rank and what differs, when one does not match.
    void agree(const ClusterFingerprint& mine);

    /// Rank 0 passes the frame's encoded state and gets it back; the others pass nothing and get
    /// rank 0's. \throws ClusterError when it does not come within the deadline.
    std::vector<std::uint8_t> shareState(std::uint64_t frame, std::vector<std::uint8_t> encoded, std::size_t expectedBytes);

    /// The frame lock, after this rank's glFinish(): returns once every rank has finished frame
    /// `frame`, so that all swap together. `stateHash`, sent on frames that are multiples of the
    /// hash interval, is compared with rank 0's. \throws ClusterError naming the rank that did not finish in
    /// time, or the frame whose states differ.
    void frameLock(std::uint64_t frame, std::uint64_t stateHash);

    const ClusterFrameTimes& lastTimes() const noexcept { return m_times; }
    /// Frames whose state hashes every rank compared and found equal (rank 0's count).
    std::uint64_t statesCompared() const noexcept { return m_statesCompared; }

    /// After a failure the process must not call MPI_Finalize: set by every throw of this class.
    bool failed() const noexcept { return m_failed; }

private:
    struct Impl;
    struct Control;
    /// Prints `message` on this rank's stderr at once.
    void say(const std::string& message);
    /// Says `message` and throws it (reported).
    [[noreturn]] void fail(const std::string& message);
    std::string messageOf(const Control& notice) const;
    /// Rank 0: tells every rank still there why the run stops, hears them say it, then fails.
    [[noreturn]] void stopAll(const Control& notice);
    /// Another rank: says rank 0's notice, acknowledges it, throws it.
    [[noreturn]] void stopOnNotice(const Control& notice);
    std::unique_ptr<Impl> m_impl;
    int m_rank = 0, m_size = 1;
    std::chrono::milliseconds m_deadline;
    std::uint64_t m_hashInterval;
    std::uint64_t m_statesCompared = 0;
    ClusterFrameTimes m_times;
    bool m_failed = false;
};

}  // namespace cw::app
