// `mpirun ... citywall view --cluster` as an installation runs it (issue 16), headless under Xvfb:
// a three-screen CAVE on three ranks draws, bit for bit, the frames one process draws of the same
// wall; a rank given another scene is refused at start; a rank killed mid-run ends the run on the
// others with one line naming it; over a long flight with LOA cross-fades the ranks' states agree.

#include <dirent.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "BackgroundProcess.h"
#include "CitywallRunner.h"
#include "TestData.h"

namespace cw::test {
namespace {

// A head walking a circle in the CAVE and looking around, 60 samples a second for `duration_s`
// (replay CSV, wall frame).
void writeHeadTrack(const fs::path& file, double duration_s) {
    std::ofstream csv(file);
    csv << "time_s,target,x_m,y_m,z_m,qw,qx,qy,qz,buttons,axes\n";
    for (int i = 0; i <= static_cast<int>(duration_s * 60.0); ++i) {
        const double t = i / 60.0, half = 0.25 * std::sin(0.7 * t);  // half the yaw about y
        char row[200];
        std::snprintf(row, sizeof row, "%.4f,head,%.5f,%.5f,%.5f,%.9f,0,%.9f,0,0,\n", t, 0.6 * std::cos(0.5 * t), 1.65 + 0.1 * std::sin(t),
                      0.6 * std::sin(0.5 * t), std::cos(half), std::sin(half));
        csv << row;
    }
}

// The CAVE of app/walls/cave.json with small viewports: one window of three screens, or each
// screen on a node of its own; with `headTrack`, its head tracked by a replay of that file;
// `comfort`: a wall with comfort stereo.
std::string caveJson(bool nodes, const fs::path& headTrack = {}, bool comfort = false) {
    const char* viewports[] = {"[0, 0, 160, 120]", "[160, 0, 160, 120]", "[320, 0, 160, 120]"};
    const char* single[] = {"[0, 0, 160, 120]", "[0, 0, 160, 120]", "[0, 0, 160, 120]"};
    const char* corners[] = {R"("pa": [-1.5, 0, 1.5], "pb": [-1.5, 0, -1.5], "pc": [-1.5, 2.4, 1.5])",
                             R"("pa": [-1.5, 0, -1.5], "pb": [1.5, 0, -1.5], "pc": [-1.5, 2.4, -1.5])",
                             R"("pa": [1.5, 0, -1.5], "pb": [1.5, 0, 1.5], "pc": [1.5, 2.4, -1.5])"};
    const char* names[] = {"left", "front", "right"};
    std::ostringstream json;
    json << R"({"name": "cave", "window": {"size": [)" << (nodes ? "160, 120" : "480, 120")
         << R"(]}, "eye_separation_m": 0.064, "stereo": "side-by-side", )" << (comfort ? R"("comfort": true, )" : "")
         << R"("screens": [)";
    for (int i = 0; i < 3; ++i) {
        json << (i ? ", " : "") << R"({"name": ")" << names[i] << R"(", )" << corners[i] << R"(, "viewport": )"
             << (nodes ? single[i] : viewports[i]);
        if (nodes) json << R"(, "node": )" << i;
        json << "}";
    }
    json << R"(], "default_head": {"position_m": [0.2, 1.7, 0.3]})";
    // The filter sees one sample a frame, and the slowest test draws 2 frames a second: a longer
    // timeout than the default 0.25 s, or every frame would count as a dropout.
    if (!headTrack.empty())
        json << R"(, "trackers": [{"spec": "replay:)" << headTrack.string()
             << R"("}], "head_target": "head", "filtering": {"timeout_s": 1.0, "hold_s": 1.0})";
    json << "}";
    return json.str();
}

// synthetic:small once per test binary: every test reads the same scene.
const fs::path& smallCity() {
    static const fs::path scene = [] {
        const fs::path scratch = scratchDirectory("ClusterView.City");
        const RunResult result = runCitywall("preprocess synthetic:small -q -o " + quoted(scratch / "city.cwscene"), scratch);
        EXPECT_EQ(result.exitCode, 0) << result.output;
        return scratch / "city.cwscene";
    }();
    return scene;
}

std::vector<std::string> mpirun(int ranks) {
    return {"--oversubscribe", "--allow-run-as-root", "-np", std::to_string(ranks), "-x", "DISPLAY"};
}

std::vector<std::string> viewArguments(const fs::path& scene, const fs::path& wall, const fs::path& out, const std::string& frames,
                                       const std::string& fps) {
    return {"view", scene.string(), "--wall", wall.string(), "--headless", "--camera-path", (fs::path(CW_SOURCE_DIR) / "app/demo/flight.json").string(),
            "--fps", fps, "--frames", frames, "--out", out.string(), "-q"};
}

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

std::vector<std::string> filesIn(const fs::path& directory) {
    std::vector<std::string> names;
    if (!fs::exists(directory)) return names;
    for (const auto& entry : fs::directory_iterator(directory)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(ClusterView, ThreeRanksDrawBitForBitWhatOneProcessDraws) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ClusterView.Same");
    writeHeadTrack(scratch / "head.csv", 6.0);
    std::ofstream(scratch / "single.json") << caveJson(false, scratch / "head.csv");
    std::ofstream(scratch / "nodes.json") << caveJson(true, scratch / "head.csv");
    // Frames 0-11 of the demo flight at 2 frames a second: street level, the climb through the
    // LOA switch with its cross-fade, the landmarks growing; the head walks and turns meanwhile
    // (headless runs play the replay on the frames' clock, so both runs see the same samples).
    CitywallProcess single(viewArguments(smallCity(), scratch / "single.json", scratch / "single", "12", "2"), scratch / "single.log");
    ASSERT_EQ(single.awaitExit(), 0) << single.log();
    std::vector<std::string> arguments = concat(mpirun(3), {CW_CITYWALL_EXE});
    arguments = concat(arguments, viewArguments(smallCity(), scratch / "nodes.json", scratch / "cluster", "12", "2"));
    arguments.push_back("--cluster");
    CitywallProcess cluster(arguments, scratch / "cluster.log", CW_MPIEXEC);
    ASSERT_EQ(cluster.awaitExit(), 0) << cluster.log();

    const std::vector<std::string> expected = filesIn(scratch / "single");
    ASSERT_EQ(expected.size(), 36u);
    EXPECT_EQ(filesIn(scratch / "cluster"), expected);
    for (const std::string& name : expected)
        EXPECT_TRUE(readText(scratch / "cluster" / name) == readText(scratch / "single" / name)) << name << " differs";
    // The head did move the picture: later frames' front screens (the first eases in from the
    // default head at first sight) differ from those of a run with the head at rest, so the
    // comparison above is about tracking too.
    std::ofstream(scratch / "still.json") << caveJson(false);
    CitywallProcess still(viewArguments(smallCity(), scratch / "still.json", scratch / "still", "12", "2"), scratch / "still.log");
    ASSERT_EQ(still.awaitExit(), 0) << still.log();
    for (const char* name : {"000005_front.png", "000011_front.png"})
        EXPECT_TRUE(readText(scratch / "still" / name) != readText(scratch / "single" / name)) << name << ": the tracked head changed nothing";
}

TEST(ClusterView, AComfortWallsRigReachesEveryRank) {
    // Rank 0 alone measures the depth (its own screen, the left one, as the single process's first
    // screen) and decides the rig; the other ranks draw from the frame state, and their frames are
    // the single process's bit for bit, and not the physical eyes' frames.
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ClusterView.Comfort");
    std::ofstream(scratch / "single.json") << caveJson(false, {}, true);
    std::ofstream(scratch / "nodes.json") << caveJson(true, {}, true);
    std::ofstream(scratch / "physical.json") << caveJson(false);
    CitywallProcess single(viewArguments(smallCity(), scratch / "single.json", scratch / "single", "4", "2"), scratch / "single.log");
    ASSERT_EQ(single.awaitExit(), 0) << single.log();
    CitywallProcess physical(viewArguments(smallCity(), scratch / "physical.json", scratch / "physical", "4", "2"), scratch / "physical.log");
    ASSERT_EQ(physical.awaitExit(), 0) << physical.log();
    std::vector<std::string> arguments = concat(mpirun(3), {CW_CITYWALL_EXE});
    arguments = concat(arguments, viewArguments(smallCity(), scratch / "nodes.json", scratch / "cluster", "4", "2"));
    arguments.push_back("--cluster");
    CitywallProcess cluster(arguments, scratch / "cluster.log", CW_MPIEXEC);
    ASSERT_EQ(cluster.awaitExit(), 0) << cluster.log();

    const std::vector<std::string> expected = filesIn(scratch / "single");
    ASSERT_EQ(expected.size(), 12u);
    EXPECT_EQ(filesIn(scratch / "cluster"), expected);
    int differFromPhysical = 0;
    for (const std::string& name : expected) {
        EXPECT_TRUE(readText(scratch / "cluster" / name) == readText(scratch / "single" / name)) << name << " differs";
        differFromPhysical += readText(scratch / "single" / name) != readText(scratch / "physical" / name);
    }
    EXPECT_EQ(differFromPhysical, 12) << "comfort stereo changes every screen's frames";
}

TEST(ClusterView, ARankGivenAnotherSceneIsRefusedAtStart) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ClusterView.Scene");
    std::ofstream(scratch / "nodes.json") << caveJson(true);
    fs::copy_file(smallCity(), scratch / "copy.cwscene");
    const RunResult other = runCitywall("preprocess synthetic:tiny -q -o " + quoted(scratch / "other.cwscene"), scratch);
    ASSERT_EQ(other.exitCode, 0) << other.output;
    // Ranks 0 and 1 with the city, rank 2 with another (MPMD: one command line per group of ranks).
    std::vector<std::string> arguments = {"--oversubscribe", "--allow-run-as-root", "-x", "DISPLAY", "-np", "2", CW_CITYWALL_EXE};
    arguments = concat(arguments, viewArguments(scratch / "copy.cwscene", scratch / "nodes.json", scratch / "out", "3", "2"));
    arguments = concat(arguments, {"--cluster", ":", "-np", "1", CW_CITYWALL_EXE});
    arguments = concat(arguments, viewArguments(scratch / "other.cwscene", scratch / "nodes.json", scratch / "out", "3", "2"));
    arguments.push_back("--cluster");
    CitywallProcess cluster(arguments, scratch / "cluster.log", CW_MPIEXEC);
    const std::optional<int> exit = cluster.awaitExit();
    ASSERT_TRUE(exit);
    EXPECT_NE(*exit, 0);
    const std::string log = cluster.log();
    EXPECT_NE(log.find("citywall: cluster: rank 2 differs from rank 0 in the scene file (" + (scratch / "other.cwscene").string()), std::string::npos)
        << log;
    EXPECT_TRUE(filesIn(scratch / "out").empty()) << "nothing drawn";
}

// The pid of the cluster rank `rank` whose command line names `directory`.
std::optional<pid_t> rankProcess(int rank, const fs::path& directory) {
    const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
    for (const auto& entry : fs::directory_iterator("/proc")) {
        const std::string name = entry.path().filename().string();
        if (!std::all_of(name.begin(), name.end(), ::isdigit)) continue;
        const std::string command = readText(entry.path() / "cmdline");
        if (command.find(directory.string()) == std::string::npos || command.find("--cluster") == std::string::npos) continue;
        const std::string environment = readText(entry.path() / "environ");
        if (environment.find(wanted + '\0') != std::string::npos) return static_cast<pid_t>(std::stoi(name));
    }
    return std::nullopt;
}

// Runs three ranks on the small city until rank 2 has drawn frame 2, then sends rank 2 `signal`;
// returns the exit status and the log of the run that follows.
std::pair<std::optional<int>, std::string> runAndLoseRankTwo(const std::string& name, int signal) {
    const fs::path scratch = scratchDirectory(name);
    std::ofstream(scratch / "nodes.json") << caveJson(true);
    fs::create_directories(scratch / "out");
    std::vector<std::string> arguments = concat(mpirun(3), {CW_CITYWALL_EXE});
    arguments = concat(arguments, viewArguments(smallCity(), scratch / "nodes.json", scratch / "out", "100000", "30"));
    arguments = concat(arguments, {"--cluster", "--cluster-timeout", "1"});
    CitywallProcess cluster(arguments, scratch / "cluster.log", CW_MPIEXEC);
    if (!cluster.awaitFile(scratch / "out" / "000002_right.png")) return {std::nullopt, "rank 2 drew no frame 2:\n" + cluster.log()};
    const std::optional<pid_t> rank2 = rankProcess(2, scratch);
    if (!rank2) return {std::nullopt, "no rank 2 process:\n" + cluster.log()};
    ::kill(*rank2, signal);
    const std::optional<int> exit = cluster.awaitExit();
    return {exit, cluster.log()};
}

// A node that hangs (a frozen driver, a cable pulled: mpirun sees nothing wrong) is found by the
// frame lock: rank 2 stopped at a frame, the others name it, in the same words.
TEST(ClusterView, AHungRankEndsTheRunOnTheOthersNamingIt) {
    CW_REQUIRE_DISPLAY();
    const auto [exit, log] = runAndLoseRankTwo("ClusterView.Hung", SIGSTOP);
    ASSERT_TRUE(exit) << log;
    EXPECT_NE(*exit, 0);
    const std::regex lost("citywall: cluster: rank 2 did not finish frame [0-9]+ within 1\\.0 s \\(a lost node or a hung driver\\); stopping");
    const auto said = std::distance(std::sregex_iterator(log.begin(), log.end(), lost), std::sregex_iterator());
    EXPECT_EQ(said, 2) << log;
}

// A rank that dies (SIGKILL, as a node that loses power) mpirun notices itself and ends the job at
// once, naming the rank; whether the others reach their deadline first is a race, so either line
// counts, but the run must end, and fail.
TEST(ClusterView, AKilledRankEndsTheRunNamingIt) {
    CW_REQUIRE_DISPLAY();
    const auto [exit, log] = runAndLoseRankTwo("ClusterView.Killed", SIGKILL);
    ASSERT_TRUE(exit) << log;
    EXPECT_NE(*exit, 0);
    const bool named = log.find("citywall: cluster: rank 2 did not finish frame") != std::string::npos ||
                       std::regex_search(log, std::regex("process rank 2 with PID [0-9]+ on node .* exited on signal 9"));
    EXPECT_TRUE(named) << log;
}

TEST(ClusterView, TheRanksStatesAgreeOverAThousandFramesOfFlight) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ClusterView.Long");
    writeHeadTrack(scratch / "head.csv", 40.0);
    std::ofstream(scratch / "nodes.json") << caveJson(true, scratch / "head.csv");
    // The whole demo flight (LOA switches, cross-fades, landmarks growing and shrinking) in 1000
    // frames with a tracked head; every 60th the ranks compare their states' hashes, and a
    // mismatch stops the run.
    std::vector<std::string> arguments = concat(mpirun(3), {CW_CITYWALL_EXE});
    arguments = concat(arguments, viewArguments(smallCity(), scratch / "nodes.json", scratch / "unused", "1000", "30"));
    arguments.erase(arguments.end() - 3, arguments.end() - 1);  // no --out: only the states matter
    arguments = concat(arguments, {"--cluster", "--effects", "none"});
    CitywallProcess cluster(arguments, scratch / "cluster.log", CW_MPIEXEC);
    EXPECT_EQ(cluster.awaitExit(), 0) << cluster.log();
}

// The installation's way: each rank opens its window (Xvfb here) and draws its screen, all frame-
// locked; on Mesa there is no NV swap group, and each rank says so once.
TEST(ClusterView, ThreeRanksDriveTheirWindowsFrameLocked) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ClusterView.Windows");
    writeHeadTrack(scratch / "head.csv", 2.0);
    std::ofstream(scratch / "nodes.json") << caveJson(true, scratch / "head.csv");
    std::vector<std::string> arguments = concat(mpirun(3), {CW_CITYWALL_EXE, "view", smallCity().string(), "--wall",
                                                            (scratch / "nodes.json").string(), "--frames", "40", "--cluster"});
    CitywallProcess cluster(arguments, scratch / "cluster.log", CW_MPIEXEC);
    ASSERT_EQ(cluster.awaitExit(), 0) << cluster.log();
    const std::string log = cluster.log();
    for (int rank = 0; rank < 3; ++rank)
        EXPECT_NE(log.find("citywall: rank " + std::to_string(rank) + ": no GLX_NV_swap_group here"), std::string::npos) << log;
}

// The benchmark end to end on a short run: it starts its ranks itself and its deterministic
// targets (the frame state's size, no frame from mismatching state) hold.
TEST(ClusterView, TheBenchmarkRunsItsRanksAndMeetsItsTargets) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ClusterView.Bench");
    const RunResult result = runCitywall("bench cluster --ranks 2 --frames 24 --size 96x64 --work-dir " + quoted(scratch / "work") +
                                             " --mpirun " + quoted(fs::path(CW_MPIEXEC)),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("frames drawn from mismatching state: 0 (24 of 24 compared; target 0)"), std::string::npos) << result.output;
    EXPECT_NE(result.output.find("bytes per frame to each rank: "), std::string::npos) << result.output;
    EXPECT_NE(result.output.find("targets met"), std::string::npos) << result.output;
}

}  // namespace
}  // namespace cw::test
