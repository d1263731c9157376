// `citywall track`: poses as one JSON object per line, in the wall frame, from a replay file and
// from DTrack datagrams arriving over loopback UDP.


#include <atomic>
#include <thread>

#include <gtest/gtest.h>

#include <cw/tracking/DTrackWriter.h>

#include "CitywallRunner.h"
#include "TestData.h"

namespace cw::test {
namespace {

std::vector<nlohmann::json> jsonLines(const std::string& output) {
    std::vector<nlohmann::json> lines;
    std::istringstream in(output);
    std::string line;
    while (std::getline(in, line))
        if (!line.empty() && line[0] == '{') lines.push_back(nlohmann::json::parse(line));
    return lines;
}

TEST(TrackCommand, PrintsAReplayInTheWallFrame) {
    const fs::path scratch = scratchDirectory("track-replay");
    {
        std::ofstream csv(scratch / "head.csv");
        csv << "time_s,target,x_m,y_m,z_m,qw,qx,qy,qz,buttons,axes\n"
               "0.0,body0,0.1,0.2,1.7,1,0,0,0,0,\n"
               "0.01,body0,0.2,0.2,1.7,1,0,0,0,0,\n"
               "0.02,flystick0,0.3,0.4,1.2,1,0,0,0,5,0.5 -0.25\n";
    }
    const std::string spec = "replay:" + (scratch / "head.csv").string() + "?speed=max";
    const RunResult plain = runCitywall("track " + quoted(spec) + " --json", scratch);
    ASSERT_EQ(plain.exitCode, 0) << plain.output;
    const auto lines = jsonLines(plain.output);
    ASSERT_EQ(lines.size(), 3u) << plain.output;
    EXPECT_EQ(lines[0].at("target"), "body0");
    EXPECT_DOUBLE_EQ(lines[1].at("p")[0].get<double>(), 0.2);
    EXPECT_EQ(lines[1].at("q").size(), 4u);
    EXPECT_GE(lines[2].at("t").get<double>(), lines[0].at("t").get<double>());
    EXPECT_EQ(lines[2].at("buttons"), 5);
    EXPECT_EQ(lines[2].at("axes"), (nlohmann::json{0.5, -0.25}));

    // The same tracker listed in a wall file: a DTrack-style z-up room turned into the wall's y-up.
    {
        std::ofstream wall(scratch / "wall.json");
        wall << R"({"screens": [{"name": "s", "pa": [-1, 0, -1], "pb": [1, 0, -1], "pc": [-1, 2, -1]}],
                    "trackers": [{"spec": ")" << spec << R"(", "rotation_wxyz": [0.7071067811865476, -0.7071067811865476, 0, 0],
                                  "translation_m": [0, 0, 0.5]}]})";
    }
    const RunResult mapped = runCitywall("track " + quoted(spec) + " --json --count 1 --wall " + quoted((scratch / "wall.json").string()), scratch);
    ASSERT_EQ(mapped.exitCode, 0) << mapped.output;
    const auto first = jsonLines(mapped.output);
    ASSERT_EQ(first.size(), 1u) << mapped.output;
    // Device (0.1, 0.2, 1.7), z up, y forward -> wall (0.1, 1.7, -0.2 + 0.5).
    EXPECT_NEAR(first[0]["p"][0].get<double>(), 0.1, 1e-12);
    EXPECT_NEAR(first[0]["p"][1].get<double>(), 1.7, 1e-12);
    EXPECT_NEAR(first[0]["p"][2].get<double>(), 0.3, 1e-12);
}

TEST(TrackCommand, PrintsDTrackArrivingOverUdp) {
    const fs::path scratch = scratchDirectory("track-dtrack");
    const int port = tracking::freeLoopbackUdpPort();
    ASSERT_GT(port, 0);
    std::atomic<bool> done{false};
    std::thread sender([&] {
        tracking::UdpSender udp(port);
        // Streams at about 200 Hz until the command has what it needs, however long it takes to start.
        for (std::uint32_t frame = 1; !done; ++frame) {
            tracking::DTrackPacketRecord packet;
            packet.frame = frame;
            packet.bodies.push_back({.id = 3, .quality = 1.0, .position_m = {0.5, -0.25, 1.75}, .R_room_body = glm::dmat3(1.0)});
            udp.send(tracking::formatDTrackPacket(packet));
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
    });
    const RunResult result = runCitywall("track dtrack:udp://127.0.0.1:" + std::to_string(port) + " --json --count 3 --seconds 120", scratch);
    done = true;
    sender.join();
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const auto lines = jsonLines(result.output);
    ASSERT_EQ(lines.size(), 3u) << result.output;
    for (const auto& line : lines) {
        EXPECT_EQ(line.at("target"), "body3");
        EXPECT_NEAR(line["p"][0].get<double>(), 0.5, 1e-9);
        EXPECT_NEAR(line["p"][2].get<double>(), 1.75, 1e-9);
        EXPECT_NEAR(line["q"][0].get<double>(), 1.0, 1e-9);
    }
    EXPECT_LT(lines[0]["frame"].get<int>(), lines[2]["frame"].get<int>());
    EXPECT_NE(result.output.find("samples from"), std::string::npos) << "the summary line: " << result.output;
}

TEST(TrackCommand, ABadSpecIsOneLine) {
    const fs::path scratch = scratchDirectory("track-bad");
    const RunResult unknown = runCitywall("track vicon:udp://:800", scratch);
    EXPECT_EQ(unknown.exitCode, 1);
    EXPECT_NE(unknown.output.find("unknown scheme 'vicon'"), std::string::npos) << unknown.output;
    const RunResult missing = runCitywall("track replay:" + (scratch / "none.csv").string(), scratch);
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_NE(missing.output.find("none.csv"), std::string::npos) << missing.output;
    EXPECT_EQ(std::count(missing.output.begin(), missing.output.end(), '\n'), 1) << missing.output;
}

}  // namespace
}  // namespace cw::test
