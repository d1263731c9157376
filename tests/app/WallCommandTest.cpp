// `citywall wall`: the printed matrices are Kooima's: each screen's corners land on the NDC
// corners for each eye, the eyes sit ipd/2 either side of the head on its x axis, and everything
// is column-major.

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cw/render/WallConfig.h>

#include "CitywallRunner.h"
#include "TestData.h"

namespace cw::test {
namespace {

const fs::path kCave = fs::path(CW_SOURCE_DIR) / "app/walls/cave.json";

glm::dmat4 matrixOf(const nlohmann::json& values) {
    glm::dmat4 m(1.0);
    double* out = glm::value_ptr(m);
    for (int i = 0; i < 16; ++i) out[i] = values.at(i).get<double>();
    return m;
}

glm::dvec3 ndcOf(const glm::dmat4& clipFromWall, const glm::dvec3& p) {
    const glm::dvec4 clip = clipFromWall * glm::dvec4(p, 1.0);
    return glm::dvec3(clip) / clip.w;
}

TEST(WallCommand, PrintsKooimaProjectionsForEveryScreenAndEye) {
    const fs::path scratch = scratchDirectory("wall-print");
    // Head 20 cm right, leaning forward and turned 30 degrees left (about +y).
    const RunResult result = runCitywall("wall --config " + quoted(kCave.string()) +
                                             " --head 0.2,1.6,-0.3,0.9659258262890683,0,0.25881904510252074,0 --print-projection",
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const nlohmann::json printed = nlohmann::json::parse(result.output);
    const render::WallConfig wall = render::loadWallConfig(kCave);
    ASSERT_EQ(printed.at("screens").size(), 3u);
    const glm::dquat turned(0.9659258262890683, 0.0, 0.25881904510252074, 0.0);
    for (std::size_t s = 0; s < 3; ++s) {
        const nlohmann::json& screen = printed["screens"][s];
        const render::Screen& truth = wall.screens[s].screen;
        EXPECT_EQ(screen.at("name"), truth.name);
        ASSERT_EQ(screen.at("eyes").size(), 2u);
        for (const nlohmann::json& eye : screen["eyes"]) {
            const bool left = eye.at("eye") == "left";
            const glm::dvec3 expectedEye =
                glm::dvec3(0.2, 1.6, -0.3) + (left ? -0.032 : 0.032) * (turned * glm::dvec3(1.0, 0.0, 0.0));
            const glm::dvec3 position(eye["position"][0], eye["position"][1], eye["position"][2]);
            EXPECT_NEAR(glm::distance(position, expectedEye), 0.0, 1e-12);
            const glm::dmat4 clip = matrixOf(eye.at("projection")) * matrixOf(eye.at("view"));
            const glm::dvec3 pd = truth.pb_m + (truth.pc_m - truth.pa_m);
            const glm::dvec3 a = ndcOf(clip, truth.pa_m), b = ndcOf(clip, truth.pb_m), c = ndcOf(clip, truth.pc_m),
                             d = ndcOf(clip, pd);
            for (const auto& [got, want] : {std::pair{a, glm::dvec2(-1, -1)}, std::pair{b, glm::dvec2(1, -1)},
                                            std::pair{c, glm::dvec2(-1, 1)}, std::pair{d, glm::dvec2(1, 1)}})
                EXPECT_NEAR(glm::distance(glm::dvec2(got), want), 0.0, 1e-9) << truth.name << " " << eye["eye"];
            // The view puts the eye at the origin: column-major translation in elements 12..14.
            const glm::dvec4 eyeInView = matrixOf(eye["view"]) * glm::dvec4(position, 1.0);
            EXPECT_NEAR(glm::length(glm::dvec3(eyeInView)), 0.0, 1e-12);
        }
    }
}

TEST(WallCommand, ChecksAWallAndNamesWhatIsWrong) {
    const fs::path scratch = scratchDirectory("wall-check");
    const RunResult ok = runCitywall("wall --config " + quoted(kCave.string()), scratch);
    EXPECT_EQ(ok.exitCode, 0) << ok.output;
    EXPECT_NE(ok.output.find("3 screen(s)"), std::string::npos) << ok.output;

    {
        std::ofstream bad(scratch / "bad.json");
        bad << R"({"screens": [{"name": "a", "pa": [0,0,0], "pb": [0,0,1], "pc": [0,1,0]}], "default_head": {"position_m": [1, 1, 0.5]}})";
    }
    const RunResult behind = runCitywall("wall --config " + quoted((scratch / "bad.json").string()) + " --print-projection", scratch);
    EXPECT_EQ(behind.exitCode, 1);
    EXPECT_NE(behind.output.find("bad.json: default_head: is on or behind the plane of screen 'a'"), std::string::npos)
        << behind.output;
    const RunResult head = runCitywall("wall --config " + quoted(kCave.string()) + " --head 0,1.7 --print-projection", scratch);
    EXPECT_EQ(head.exitCode, 1);
    EXPECT_NE(head.output.find("--head '0,1.7'"), std::string::npos) << head.output;
    const RunResult missing = runCitywall("wall --config " + quoted((scratch / "none.json").string()), scratch);
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_NE(missing.output.find("cannot open the wall file"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace cw::test
