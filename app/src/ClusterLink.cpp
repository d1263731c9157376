#include "ClusterLink.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <thread>

// The C API alone: without these, mpi.h in C++ declares the removed C++ bindings, which Debian
// ships in a library of their own.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

namespace cw::app {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kTagFingerprint = 11;
constexpr int kTagVerdict = 12;
constexpr int kTagState = 13;
constexpr int kTagReady = 14;
constexpr int kTagGo = 15;
constexpr int kTagAck = 16;
constexpr int kTagBye = 17;
// Rank 0's stop notice has a tag of its own: it may find a rank at any step of a frame (waiting
// for a state, or at the lock after it has one), and every wait of a rank also listens for it.
constexpr int kTagStop = 18;

// Start-up is slower than a frame (every rank maps and uploads its scene first): rank 0 waits
// this many frame deadlines for the others' fingerprints.
constexpr int kStartDeadlines = 60;

// A rank waits this many deadlines for rank 0's answer: rank 0 may reach the lock up to one
// deadline after it (it draws its own tiles and writes its own files first), then waits out one
// more for a lost rank before it can say who; the third is slack, so that a loaded machine does not
// make a rank blame rank 0 for a fault rank 0 is about to name (seen at two on 2 cores).
constexpr int kAnswerDeadlines = 3;

enum Code : std::uint64_t { kOk = 0, kLost = 1, kDiverged = 2, kOutOfStep = 3 };

constexpr std::size_t kTextBytes = 512;

struct FingerprintWire {
    std::uint32_t sceneChecksum = 0;
    std::uint64_t wallHash = 0;
    std::uint64_t optionsHash = 0;
    char version[64] = {};
    char scene[400] = {};
};

template <std::size_t N>
void copyText(char (&to)[N], const std::string& from) {
    std::snprintf(to, N, "%s", from.c_str());
}

std::string mpiError(int code) {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    return std::string(text, static_cast<std::size_t>(length));
}

std::string seconds(std::chrono::milliseconds deadline) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", deadline.count() / 1000.0);
    return text;
}

std::string hex(std::uint64_t value) {
    char text[32];
    std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(value));
    return text;
}

/// What rank `rank`'s fingerprint differs in from rank 0's, or "" when it matches.
std::string difference(const FingerprintWire& root, const FingerprintWire& other, int rank) {
    const std::string prefix = "cluster: rank " + std::to_string(rank) + " differs from rank 0 in ";
    if (std::strcmp(root.version, other.version) != 0)
        return prefix + "the program version (" + other.version + " against " + root.version + ")";
    if (root.sceneChecksum != other.sceneChecksum)
        return prefix + "the scene file (" + std::string(other.scene) + ", checksum " + hex(other.sceneChecksum) + ", against " +
               std::string(root.scene) + ", " + hex(root.sceneChecksum) + ")";
    if (root.wallHash != other.wallHash) return prefix + "the wall file (its screens, their viewports or nodes)";
    if (root.optionsHash != other.optionsHash) return prefix + "the view options (stereo, effects, size, camera, frames)";
    return "";
}

}  // namespace

/// A frame's control message; every rank runs the same binary, so it travels as raw bytes.
struct ClusterLink::Control {
    std::uint64_t frame = 0;
    std::uint64_t hash = 0;
    std::uint64_t code = 0;   // Code
    std::uint64_t rank = 0;   // the rank the code is about
    std::uint64_t other = 0;  // a mismatch: rank 0's hash; out of step: rank 0's frame
};

struct ClusterLink::Impl {
    MPI_Comm comm = MPI_COMM_NULL;
    bool initialisedHere = false;  // a test's main() may own MPI instead
    Control stopNotice;
    MPI_Request stopRequest = MPI_REQUEST_NULL;  // ranks other than 0: rank 0's stop notice, posted throughout

    enum class Waited { Done, Stopped, Late };

    /// Waits for `request` until `deadline`, or until rank 0's stop notice comes (then in
    /// `stopNotice`); a request not done is cancelled.
    Waited waitOrStop(MPI_Request& request, Clock::time_point deadline, MPI_Status* status = MPI_STATUS_IGNORE) {
        for (int round = 0;; ++round) {
            int done = 0;
            check(MPI_Test(&request, &done, status));
            if (done) return Waited::Done;
            int stopped = 0;
            if (stopRequest != MPI_REQUEST_NULL) check(MPI_Test(&stopRequest, &stopped, MPI_STATUS_IGNORE));
            const bool late = !stopped && Clock::now() >= deadline;
            if (stopped || late) {
                MPI_Cancel(&request);
                MPI_Request_free(&request);
                return stopped ? Waited::Stopped : Waited::Late;
            }
            backOff(round);
        }
    }

    /// Waits for `request` until `deadline`; false when it is still pending then (cancelled).
    bool wait(MPI_Request& request, Clock::time_point deadline, MPI_Status* status = MPI_STATUS_IGNORE) {
        for (int round = 0;; ++round) {
            int done = 0;
            check(MPI_Test(&request, &done, status));
            if (done) return true;
            if (Clock::now() >= deadline) {
                MPI_Cancel(&request);
                MPI_Request_free(&request);
                return false;
            }
            backOff(round);
        }
    }

    // Spin briefly (a frame lock on one machine answers within microseconds), then sleep in
    // growing steps: oversubscribed ranks must leave the cores to those still drawing.
    static void backOff(int round) {
        if (round > 200) std::this_thread::sleep_for(std::chrono::microseconds(std::min(1000, 20 * (round - 200))));
    }

    static void check(int result) {
        if (result != MPI_SUCCESS) throw ClusterError("cluster: " + mpiError(result));
    }
    MPI_Request send(const void* data, int bytes, int to, int tag) {
        MPI_Request request = MPI_REQUEST_NULL;
        check(MPI_Isend(data, bytes, MPI_BYTE, to, tag, comm, &request));
        return request;
    }
    MPI_Request receive(void* data, int bytes, int from, int tag) {
        MPI_Request request = MPI_REQUEST_NULL;
        check(MPI_Irecv(data, bytes, MPI_BYTE, from, tag, comm, &request));
        return request;
    }
};

ClusterLink::ClusterLink(std::chrono::milliseconds deadline, std::uint64_t hashInterval)
    : m_impl(std::make_unique<Impl>()), m_deadline(deadline), m_hashInterval(std::max<std::uint64_t>(hashInterval, 1)) {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
        int provided = 0;  // only the main thread talks MPI; trackers have threads of their own
        if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
            throw ClusterError("cluster: MPI does not start (run the ranks with mpirun)");
        m_impl->initialisedHere = true;
    }
    MPI_Comm_dup(MPI_COMM_WORLD, &m_impl->comm);
    // Errors come back as codes: a lost peer must end the run with a line naming it, not abort.
    MPI_Comm_set_errhandler(m_impl->comm, MPI_ERRORS_RETURN);
    MPI_Comm_rank(m_impl->comm, &m_rank);
    MPI_Comm_size(m_impl->comm, &m_size);
    if (!root()) m_impl->stopRequest = m_impl->receive(&m_impl->stopNotice, sizeof(Control), 0, kTagStop);
}

ClusterLink::~ClusterLink() {
    if (m_failed) return;  // freeing and finalising would wait for the rank that is gone
    if (m_impl->stopRequest != MPI_REQUEST_NULL) {
        MPI_Cancel(&m_impl->stopRequest);
        MPI_Request_free(&m_impl->stopRequest);
    }
    MPI_Comm_free(&m_impl->comm);
    if (m_impl->initialisedHere) MPI_Finalize();
}

void ClusterLink::say(const std::string& message) {
    m_failed = true;
    // Said at once, by this rank: mpirun tears the job down as soon as a rank exits non-zero, and
    // every rank that knows the fault should have said so by then.
    std::fprintf(stderr, "citywall: %s\n", message.c_str());
    std::fflush(stderr);
}

void ClusterLink::fail(const std::string& message) {
    say(message);
    throw ClusterError(message, ClusterError::Reported::Yes);
}

std::string ClusterLink::messageOf(const Control& c) const {
    const std::string frame = std::to_string(c.frame);
    switch (c.code) {
    case kLost:
        return "cluster: rank " + std::to_string(c.rank) + " did not finish frame " + frame + " within " + seconds(m_deadline) +
               " (a lost node or a hung driver); stopping";
    case kDiverged:
        return "cluster: frame " + frame + ": rank " + std::to_string(c.rank) + " drew from another state than rank 0 (hash " + hex(c.hash) +
               " against " + hex(c.other) + "); stopping";
    case kOutOfStep:
        return "cluster: rank " + std::to_string(c.rank) + " finished frame " + frame + " while rank 0 finished frame " +
               std::to_string(c.other) + " (their frames diverged); stopping";
    default: return "cluster: stopped";
    }
}

void ClusterLink::stopAll(const Control& notice) {
    // Say it here, tell every rank still there and hear each say it, then let them go: nobody exits
    // (which makes mpirun end the job, and may drop output not yet forwarded) before all have said it.
    const std::string message = messageOf(notice);
    say(message);
    std::vector<int> live;
    for (int r = 1; r < m_size; ++r)
        if (notice.code != kLost || static_cast<int>(notice.rank) != r) live.push_back(r);
    std::vector<Control> acks(live.size());
    std::vector<MPI_Request> sent, heard;
    try {
        for (std::size_t i = 0; i < live.size(); ++i) {
            sent.push_back(m_impl->send(&notice, sizeof notice, live[i], kTagStop));
            heard.push_back(m_impl->receive(&acks[i], sizeof(Control), live[i], kTagAck));
        }
        // A rank that is alive may still be drawing its frame (a loaded machine: over a second on
        // llvmpipe): hear it for as long as it would wait for rank 0.
        const Clock::time_point deadline = Clock::now() + kAnswerDeadlines * m_deadline;
        for (MPI_Request& request : heard) m_impl->wait(request, deadline);
        for (MPI_Request& request : sent) m_impl->wait(request, deadline);
        std::vector<MPI_Request> byes;
        for (const int r : live) byes.push_back(m_impl->send(&notice, sizeof notice, r, kTagBye));
        for (MPI_Request& request : byes) m_impl->wait(request, Clock::now() + m_deadline);
    } catch (const ClusterError&) {  // a second fault while stopping: the first is the news
    }
    throw ClusterError(message, ClusterError::Reported::Yes);
}

void ClusterLink::stopOnNotice(const Control& notice) {
    const std::string message = messageOf(notice);
    say(message);
    try {
        MPI_Request ack = m_impl->send(&notice, sizeof notice, 0, kTagAck);
        Control bye;
        MPI_Request request = m_impl->receive(&bye, sizeof bye, 0, kTagBye);
        // Rank 0 hears every live rank's ack, for up to as long, before it sends the byes.
        const Clock::time_point deadline = Clock::now() + kAnswerDeadlines * m_deadline;
        m_impl->wait(ack, deadline);
        m_impl->wait(request, deadline);
    } catch (const ClusterError&) {
    }
    throw ClusterError(message, ClusterError::Reported::Yes);
}

void ClusterLink::agree(const ClusterFingerprint& mine) {
    FingerprintWire wire;
    wire.sceneChecksum = mine.sceneChecksum;
    wire.wallHash = mine.wallHash;
    wire.optionsHash = mine.optionsHash;
    copyText(wire.version, mine.version);
    copyText(wire.scene, mine.scene);
    const Clock::time_point deadline = Clock::now() + kStartDeadlines * m_deadline;
    std::array<char, kTextBytes> verdict{};
    try {
        if (root()) {
            std::string problem;
            for (int r = 1; r < m_size; ++r) {
                FingerprintWire theirs;
                MPI_Request request = m_impl->receive(&theirs, sizeof theirs, r, kTagFingerprint);
                if (!m_impl->wait(request, deadline)) problem = "cluster: rank " + std::to_string(r) + " did not start within " + seconds(kStartDeadlines * m_deadline);
                else if (problem.empty()) problem = difference(wire, theirs, r);
                if (!problem.empty()) break;
            }
            std::snprintf(verdict.data(), verdict.size(), "%s", problem.c_str());
            std::vector<MPI_Request> sent;
            for (int r = 1; r < m_size; ++r) sent.push_back(m_impl->send(verdict.data(), kTextBytes, r, kTagVerdict));
            for (MPI_Request& request : sent) m_impl->wait(request, Clock::now() + m_deadline);
        } else {
            MPI_Request sent = m_impl->send(&wire, sizeof wire, 0, kTagFingerprint);
            MPI_Request request = m_impl->receive(verdict.data(), kTextBytes, 0, kTagVerdict);
            if (!m_impl->wait(request, deadline + m_deadline)) fail("cluster: rank 0 did not start within " + seconds(kStartDeadlines * m_deadline));
            m_impl->wait(sent, Clock::now() + m_deadline);
        }
    } catch (const ClusterError&) {
        m_failed = true;
        throw;
    }
    verdict.back() = '\0';
    if (verdict[0] != '\0') fail(verdict.data());
}

std::vector<std::uint8_t> ClusterLink::shareState(std::uint64_t frame, std::vector<std::uint8_t> encoded, std::size_t expectedBytes) {
    const Clock::time_point start = Clock::now();
    try {
        if (root()) {
            std::vector<MPI_Request> sent;
            for (int r = 1; r < m_size; ++r) sent.push_back(m_impl->send(encoded.data(), static_cast<int>(encoded.size()), r, kTagState));
            for (int r = 1; r < m_size; ++r)
                if (!m_impl->wait(sent[static_cast<std::size_t>(r - 1)], start + m_deadline))
                    stopAll({frame, 0, kLost, static_cast<std::uint64_t>(r), 0});
        } else {
            encoded.assign(expectedBytes, 0);
            MPI_Request request = m_impl->receive(encoded.data(), static_cast<int>(encoded.size()), 0, kTagState);
            MPI_Status status;
            switch (m_impl->waitOrStop(request, start + kAnswerDeadlines * m_deadline, &status)) {
            case Impl::Waited::Done: break;
            case Impl::Waited::Stopped: stopOnNotice(m_impl->stopNotice);
            case Impl::Waited::Late:
                fail("cluster: rank 0 sent no frame state within " + seconds(kAnswerDeadlines * m_deadline) +
                     " (a lost node or a hung driver); stopping");
            }
            int bytes = 0;
            MPI_Get_count(&status, MPI_BYTE, &bytes);
            encoded.resize(static_cast<std::size_t>(bytes));
        }
    } catch (const ClusterError&) {
        m_failed = true;
        throw;
    }
    m_times.shareState_us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
    return encoded;
}

void ClusterLink::frameLock(std::uint64_t frame, std::uint64_t stateHash) {
    const Clock::time_point start = Clock::now();
    const bool compare = frame % m_hashInterval == 0;
    try {
        if (root()) {
            Control verdict{frame, 0, kOk, 0, stateHash};
            std::vector<Control> ready(static_cast<std::size_t>(m_size));
            std::vector<MPI_Request> requests;
            for (int r = 1; r < m_size; ++r) requests.push_back(m_impl->receive(&ready[static_cast<std::size_t>(r)], sizeof(Control), r, kTagReady));
            for (int r = 1; r < m_size; ++r) {
                MPI_Request& request = requests[static_cast<std::size_t>(r - 1)];
                if (verdict.code != kOk) {  // already failing: leave the others' requests
                    MPI_Cancel(&request);
                    MPI_Request_free(&request);
                    continue;
                }
                const Control& theirs = ready[static_cast<std::size_t>(r)];
                if (!m_impl->wait(request, start + m_deadline)) verdict = {frame, 0, kLost, static_cast<std::uint64_t>(r), stateHash};
                else if (theirs.frame != frame) verdict = {theirs.frame, 0, kOutOfStep, static_cast<std::uint64_t>(r), frame};
                else if (compare && theirs.hash != stateHash) verdict = {frame, theirs.hash, kDiverged, static_cast<std::uint64_t>(r), stateHash};
            }
            if (verdict.code != kOk) stopAll(verdict);
            if (compare) ++m_statesCompared;
            std::vector<MPI_Request> sent;
            for (int r = 1; r < m_size; ++r) sent.push_back(m_impl->send(&verdict, sizeof verdict, r, kTagGo));
            for (MPI_Request& request : sent) m_impl->wait(request, Clock::now() + m_deadline);
        } else {
            const Control mine{frame, compare ? stateHash : 0, kOk, static_cast<std::uint64_t>(m_rank), 0};
            MPI_Request sent = m_impl->send(&mine, sizeof mine, 0, kTagReady);
            Control go;
            MPI_Request request = m_impl->receive(&go, sizeof go, 0, kTagGo);
            switch (m_impl->waitOrStop(request, start + kAnswerDeadlines * m_deadline)) {
            case Impl::Waited::Done: break;
            case Impl::Waited::Stopped: stopOnNotice(m_impl->stopNotice);
            case Impl::Waited::Late:
                fail("cluster: rank 0 did not answer frame " + std::to_string(frame) + " within " + seconds(kAnswerDeadlines * m_deadline) +
                     " (a lost node or a hung driver); stopping");
            }
            m_impl->wait(sent, Clock::now() + m_deadline);
        }
    } catch (const ClusterError&) {
        m_failed = true;
        throw;
    }
    m_times.frameLock_us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

}  // namespace cw::app
