// `citywall bench cluster` (issue 16): what driving a wall from several processes costs. It starts
// the ranks itself through mpirun, on this machine (loopback), and runs the same headless flight
// with a replayed head four ways:
//   - one process drawing every screen of the wall (what a single machine does today);
//   - one process drawing only rank 0's screen (what a node would draw alone, without a cluster);
//   - the cluster: one rank per screen, rank 0 deciding, every frame's state hash compared;
//   - the ranks sharing states and locking frames without drawing: the protocol's own cost.
// It prints rank 0's share and frame-lock times (p50 / p99), the bytes of one frame state, the
// frames whose state was compared and found equal, and the frame time the cluster adds over a
// node drawing alone. Targets: a frame state under 1 KiB and no frame drawn from mismatching
// state (the runs compare every frame's hash and stop at the first mismatch).

#include "Commands.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>

#include "ClusterLink.h"
#include "Pipeline.h"
#include "Viewer.h"

extern char** environ;

namespace cw::app {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kTargetStateBytes = 1024;

struct ClusterBenchOptions {
    int ranks = 3;
    int frames = 2000;
    int fps = 60;
    std::string input = "synthetic:small";
    std::string size = "320x240";  ///< per screen
    std::string effects = "none";  ///< the cluster's cost, not the renderer's, is measured
    fs::path workDirectory = fs::temp_directory_path() / "citywall-bench-cluster";
    std::string mpirun = "mpirun";
    std::optional<fs::path> lockOnlyStats;  ///< set on the ranks of the lock-only run
    std::size_t stateBytes = 0;             ///< set by the bench: the real run's frame state size
};

constexpr int kNotStarted = -2;

/// Runs `arguments` (argv[0] looked up on PATH) with its output into `log`; its exit status,
/// kNotStarted when it could not start, -1 when it did not exit normally.
int runProgram(const std::vector<std::string>& arguments, const fs::path& log) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::vector<char*> argv;
    for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int spawned = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) return kNotStarted;
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string lastLine(const fs::path& log) {
    std::ifstream in(log);
    std::string line, last;
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    return last;
}

/// A powerwall of `screens` tiles in a row, 2 m wide each, facing the user at 2 m: one window of
/// them all side by side, or (`nodes`) each tile in a window of its own on node i.
std::string wallJson(int screens, int width_px, int height_px, bool nodes, const fs::path& headTrack) {
    nlohmann::json wall;
    wall["name"] = nodes ? "bench-cluster" : "bench-single";
    wall["window"]["size"] = {nodes ? width_px : screens * width_px, height_px};
    wall["stereo"] = "side-by-side";
    wall["eye_separation_m"] = 0.064;
    const double left_m = -1.0 * screens;
    for (int i = 0; i < screens; ++i) {
        const double x0 = left_m + 2.0 * i, x1 = x0 + 2.0;
        nlohmann::json screen = {{"name", "tile" + std::to_string(i)},
                                 {"pa", {x0, 0.0, -2.0}},
                                 {"pb", {x1, 0.0, -2.0}},
                                 {"pc", {x0, 2.4, -2.0}},
                                 {"viewport", {nodes ? 0 : i * width_px, 0, width_px, height_px}}};
        if (nodes) screen["node"] = i;
        wall["screens"].push_back(screen);
    }
    wall["default_head"]["position_m"] = {0.0, 1.7, 0.0};
    wall["trackers"] = {{{"spec", "replay:" + headTrack.string()}}};
    wall["head_target"] = "head";
    return wall.dump(2) + "\n";
}

/// A user walking along the wall and nodding, at 60 Hz for `duration_s` (replay CSV, wall frame).
std::string headTrackCsv(double duration_s) {
    std::ostringstream csv;
    csv << "time_s,target,x_m,y_m,z_m,qw,qx,qy,qz,buttons,axes\n";
    for (int i = 0; i <= static_cast<int>(duration_s * 60.0); ++i) {
        const double t = i / 60.0;
        const double yaw = 0.3 * std::sin(0.5 * t), pitch = 0.1 * std::sin(1.3 * t);
        // yaw about y, then pitch about x: q = q_yaw * q_pitch
        const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2), cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
        char row[256];
        std::snprintf(row, sizeof row, "%.6f,head,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f,0,\n", t, 0.8 * std::sin(0.4 * t),
                      1.7 + 0.05 * std::sin(2.0 * t), 0.3 * std::cos(0.3 * t), cy * cp, cy * sp, sy * cp, -sy * sp);
        csv << row;
    }
    return csv.str();
}

/// A flight over the scene: from street level at its south edge, circling its centre while
/// climbing to four times its radius, so that every LOA switch and cross-fade is crossed.
std::string cameraPathJson(const scene::SceneFile& scene, double duration_s) {
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const scene::SceneMesh& mesh : scene.meshes())
        for (int k = 0; k < 3; ++k) lo[k] = std::min<double>(lo[k], mesh.boundsMin_m[k]), hi[k] = std::max<double>(hi[k], mesh.boundsMax_m[k]);
    if (scene.meshes().empty()) lo[0] = lo[1] = lo[2] = hi[0] = hi[1] = hi[2] = 0.0;
    const double cx = (lo[0] + hi[0]) / 2, cy = (lo[1] + hi[1]) / 2;
    const double radius_m = std::max(50.0, std::hypot(hi[0] - lo[0], hi[1] - lo[1]) / 2);
    nlohmann::json path;
    path["comment"] = "bench cluster: a climbing circle over the scene";
    const int keys = std::max(2, static_cast<int>(duration_s / 2.0) + 1);
    for (int i = 0; i < keys; ++i) {
        const double f = static_cast<double>(i) / (keys - 1);
        const double angle = 2.0 * M_PI * f;  // from the south, counter-clockwise
        const double distance_m = radius_m * (1.0 - 0.4 * f);
        const double height_m = 2.0 + 4.0 * radius_m * f * f;
        const double x = cx + distance_m * std::sin(angle), y = cy - distance_m * std::cos(angle);
        // Looking at the centre: yaw 0 is north, 90 east.
        const double yaw_deg = std::atan2(cx - x, cy - y) * 180.0 / M_PI;
        const double pitch_deg = -std::atan2(height_m, distance_m) * 180.0 / M_PI * f;
        path["keys"].push_back({{"t", duration_s * f}, {"position", {x, y, height_m}}, {"yaw_deg", yaw_deg}, {"pitch_deg", pitch_deg}});
    }
    return path.dump(2) + "\n";
}

struct Percentiles {
    double p50 = 0.0, p99 = 0.0;
};

Percentiles percentilesOf(std::vector<double> values) {
    if (values.empty()) return {};
    std::sort(values.begin(), values.end());
    const auto at = [&](double q) { return values[std::min(values.size() - 1, static_cast<std::size_t>(q * values.size()))]; };
    return {at(0.5), at(0.99)};
}

std::vector<double> numbers(const nlohmann::json& array) {
    std::vector<double> values;
    for (const nlohmann::json& value : array) values.push_back(value.get<double>());
    return values;
}

/// One headless run's statistics (its --stats file); throws naming the run and its last line.
nlohmann::json runView(const std::vector<std::string>& command, const fs::path& stats, const fs::path& log, const std::string& what) {
    fs::remove(stats);
    const int status = runProgram(command, log);
    if (status == kNotStarted) throw Error("bench cluster: cannot start '" + command.front() + "' for the " + what + " run (--mpirun names the MPI launcher)");
    if (status != 0 || !fs::exists(stats))
        throw Error("bench cluster: the " + what + " run failed (exit status " + std::to_string(status) + "): " + lastLine(log) + " (log: " +
                    log.string() + ")");
    std::ifstream in(stats);
    return nlohmann::json::parse(in);
}

/// One rank of the lock-only run (under mpirun): `frames` frames of sharing a state of
/// `stateBytes` bytes from rank 0 and the frame lock, every state hash compared; rank 0 writes
/// its times to `statsFile` as view --stats does.
int runLockOnly(int frames, std::size_t stateBytes, const fs::path& statsFile) {
    ClusterLink link(std::chrono::milliseconds(2000), 1);
    nlohmann::json stats;
    nlohmann::json& c = stats["cluster"];
    c["share_us"] = nlohmann::json::array();
    c["lock_us"] = nlohmann::json::array();
    c["cycle_us"] = nlohmann::json::array();
    std::vector<std::uint8_t> state(stateBytes);
    for (int frame = 0; frame < frames; ++frame) {
        const auto start = std::chrono::steady_clock::now();
        for (std::size_t i = 0; i < state.size(); ++i) state[i] = static_cast<std::uint8_t>(frame + i);
        const std::vector<std::uint8_t> shared = link.shareState(static_cast<std::uint64_t>(frame), link.root() ? state : std::vector<std::uint8_t>{}, stateBytes);
        std::uint64_t hash = 14695981039346656037ull;
        for (const std::uint8_t byte : shared) hash = (hash ^ byte) * 1099511628211ull;
        link.frameLock(static_cast<std::uint64_t>(frame), hash);
        c["share_us"].push_back(link.lastTimes().shareState_us);
        c["lock_us"].push_back(link.lastTimes().frameLock_us);
        c["cycle_us"].push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    }
    c["states_compared"] = link.statesCompared();
    if (link.root()) writeFileAtomically(statsFile, stats.dump() + "\n");
    return 0;
}

int runClusterBench(const ClusterBenchOptions& bench) {
    int width = 0, height = 0;
    if (std::sscanf(bench.size.c_str(), "%dx%d", &width, &height) != 2 || width <= 0 || height <= 0)
        throw Error("--size '" + bench.size + "': expected WIDTHxHEIGHT");
    if (!std::getenv("DISPLAY")) throw Error("bench cluster: no DISPLAY (headless frames still need an X server, e.g. Xvfb)");
    fs::create_directories(bench.workDirectory);
    const fs::path& work = bench.workDirectory;

    PreprocessOptions preprocess;
    preprocess.inputs = {bench.input};
    preprocess.output = work / "city.cwscene";
    preprocess.quiet = true;
    runPreprocess(preprocess);
    const double duration_s = static_cast<double>(bench.frames) / bench.fps;
    writeFileAtomically(work / "head.csv", headTrackCsv(duration_s + 1.0));
    writeFileAtomically(work / "flight.json", cameraPathJson(loadScene(preprocess.output).scene, duration_s));
    writeFileAtomically(work / "single.json", wallJson(bench.ranks, width, height, false, work / "head.csv"));
    writeFileAtomically(work / "nodes.json", wallJson(bench.ranks, width, height, true, work / "head.csv"));
    // Rank 0's screen alone, as a node without a cluster would draw it.
    writeFileAtomically(work / "node0.json", wallJson(1, width, height, false, work / "head.csv"));

    const std::string self = fs::read_symlink("/proc/self/exe").string();
    const auto view = [&](const std::string& wall, const std::string& stats) {
        return std::vector<std::string>{"view", preprocess.output.string(), "--wall", (work / wall).string(), "--headless", "--camera-path",
                                        (work / "flight.json").string(), "--fps", std::to_string(bench.fps), "--frames",
                                        std::to_string(bench.frames), "--effects", bench.effects, "--stats", (work / stats).string(), "-q"};
    };
    const auto withSelf = [&](std::vector<std::string> arguments) {
        arguments.insert(arguments.begin(), self);
        return arguments;
    };
    std::fprintf(stderr, "bench cluster: %d frames, one process drawing %d screens ...\n", bench.frames, bench.ranks);
    const nlohmann::json single = runView(withSelf(view("single.json", "single-stats.json")), work / "single-stats.json", work / "single.log", "single-process");
    std::fprintf(stderr, "bench cluster: one process drawing rank 0's screen ...\n");
    const nlohmann::json alone = runView(withSelf(view("node0.json", "node0-stats.json")), work / "node0-stats.json", work / "node0.log", "one-screen");
    std::fprintf(stderr, "bench cluster: %d ranks under %s ...\n", bench.ranks, bench.mpirun.c_str());
    // `ranks` processes of this program under mpirun, with `arguments`.
    const auto underMpirun = [&](const std::vector<std::string>& arguments) {
        std::vector<std::string> command = {bench.mpirun, "--oversubscribe", "-np", std::to_string(bench.ranks), "-x", "DISPLAY"};
        if (::geteuid() == 0) command.insert(command.begin() + 1, "--allow-run-as-root");
        command.push_back(self);
        command.insert(command.end(), arguments.begin(), arguments.end());
        return command;
    };
    std::vector<std::string> clusterView = view("nodes.json", "cluster-stats.json");
    for (const char* argument : {"--cluster", "--cluster-hash-every", "1"}) clusterView.push_back(argument);
    const nlohmann::json ranks = runView(underMpirun(clusterView), work / "cluster-stats.json", work / "cluster.log", "cluster");
    std::fprintf(stderr, "bench cluster: %d ranks sharing states and locking frames without drawing ...\n", bench.ranks);
    const std::vector<std::string> lockOnly = {"bench", "cluster", "--frames", std::to_string(bench.frames), "--state-bytes",
                                               std::to_string(ranks.at("cluster").at("state_bytes").get<std::size_t>()), "--lock-only",
                                               (work / "lock-stats.json").string()};
    const nlohmann::json lockAlone = runView(underMpirun(lockOnly), work / "lock-stats.json", work / "lock.log", "lock-only");

    const nlohmann::json& c = ranks.at("cluster");
    const Percentiles share = percentilesOf(numbers(c.at("share_us")));
    const Percentiles lock = percentilesOf(numbers(c.at("lock_us")));
    const Percentiles singleFrame = percentilesOf(numbers(single.at("frame_wall_ms")));
    const Percentiles aloneFrame = percentilesOf(numbers(alone.at("frame_wall_ms")));
    const Percentiles clusterFrame = percentilesOf(numbers(ranks.at("frame_wall_ms")));
    const Percentiles cycle = percentilesOf(numbers(lockAlone.at("cluster").at("cycle_us")));
    const std::size_t stateBytes = c.at("state_bytes").get<std::size_t>();
    const std::uint64_t compared = c.at("states_compared").get<std::uint64_t>();
    const std::uint64_t mismatching = static_cast<std::uint64_t>(bench.frames) - compared;

    std::printf("citywall bench cluster: %d ranks on this machine (loopback), %d screens of %dx%d side-by-side stereo, %s, effects %s, "
                "%d frames at %d fps, a replayed head, on %s\n",
                bench.ranks, bench.ranks, width, height, bench.input.c_str(), bench.effects.c_str(), bench.frames, bench.fps,
                ranks.at("gl_renderer").get<std::string>().c_str());
    std::printf("frame state shared by rank 0: p50 %.0f us, p99 %.0f us\n", share.p50, share.p99);
    std::printf("frame lock (rank 0, ready to everyone's go): p50 %.0f us, p99 %.0f us (waiting for the slowest rank's drawing "
                "included)\n", lock.p50, lock.p99);
    std::printf("without drawing (the protocol's own cost): a frame's share and lock on rank 0 p50 %.1f us, p99 %.1f us\n", cycle.p50,
                cycle.p99);
    std::printf("bytes per frame to each rank: %zu (target < %zu)\n", stateBytes, kTargetStateBytes);
    std::printf("frames drawn from mismatching state: %llu (%llu of %d compared; target 0)\n", static_cast<unsigned long long>(mismatching),
                static_cast<unsigned long long>(compared), bench.frames);
    std::printf("frame time, p50 / p99: one process, %d screens %.2f / %.2f ms; one process, rank 0's screen %.2f / %.2f ms; "
                "cluster rank 0 %.2f / %.2f ms\n",
                bench.ranks, singleFrame.p50, singleFrame.p99, aloneFrame.p50, aloneFrame.p99, clusterFrame.p50, clusterFrame.p99);
    std::printf("added by the cluster over a node drawing alone: %+.2f ms per frame (p50); the %d ranks share %u cores here\n",
                clusterFrame.p50 - aloneFrame.p50, bench.ranks, std::thread::hardware_concurrency());
    const bool met = stateBytes < kTargetStateBytes && mismatching == 0;
    std::printf("targets %s\n", met ? "met" : "NOT met");
    return met ? 0 : 1;
}

}  // namespace

CommandRunner addClusterBenchCommand(CLI::App& bench) {
    auto options = std::make_shared<ClusterBenchOptions>();
    CLI::App* cluster = bench.add_subcommand("cluster", "A wall driven by several ranks under mpirun against one process: frame lock, "
                                                        "bytes shared, state agreement, frame time added");
    cluster->add_option("--ranks", options->ranks, "Ranks, one screen each")->check(CLI::Range(2, 64))->capture_default_str();
    cluster->add_option("--frames", options->frames, "Frames of each run")->check(CLI::Range(1, 1000000))->capture_default_str();
    cluster->add_option("--fps", options->fps, "Simulated frame rate of the flight")->check(CLI::Range(1, 1000))->capture_default_str();
    cluster->add_option("--input", options->input, "City to preprocess and fly over")->capture_default_str();
    cluster->add_option("--size", options->size, "Each screen's size WIDTHxHEIGHT")->capture_default_str();
    cluster->add_option("--effects", options->effects, "Renderer effects (see citywall view --effects)")->capture_default_str();
    cluster->add_option("--work-dir", options->workDirectory, "Where the scene, walls, logs and statistics are kept")->capture_default_str();
    cluster->add_option("--mpirun", options->mpirun, "The MPI launcher")->capture_default_str();
    // The bench's own ranks of its lock-only run (it starts them through mpirun).
    cluster->add_option("--lock-only", options->lockOnlyStats, "")->group("");
    cluster->add_option("--state-bytes", options->stateBytes, "")->group("");
    return [options, cluster]() {
        if (!cluster->parsed()) return 2;
        if (options->lockOnlyStats) return runLockOnly(options->frames, options->stateBytes, *options->lockOnlyStats);
        return runClusterBench(*options);
    };
}

}  // namespace cw::app
