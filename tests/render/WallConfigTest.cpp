#include <cw/render/WallConfig.h>

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include "ThrownError.h"

namespace cw::render {
namespace {

using cw::test::thrownMessage;

WallConfig parse(const std::string& text) { return parseWallConfig(text, "wall.json"); }

constexpr const char* kOneScreen = R"({
  "screens": [{"name": "wall", "pa": [-1.5, 0.5, 0], "pb": [1.5, 0.5, 0], "pc": [-1.5, 2.2, 0]}],
  "default_head": {"position_m": [0, 1.7, 2]}
})";

TEST(WallConfig, ExamplesLoad) {
    for (const char* name : {"desktop.json", "powerwall.json", "cave.json"}) {
        EXPECT_NO_THROW(loadWallConfig(std::filesystem::path(CW_SOURCE_DIR) / "app" / "walls" / name)) << name;
    }
    const WallConfig cave = loadWallConfig(std::filesystem::path(CW_SOURCE_DIR) / "app/walls/cave.json");
    ASSERT_EQ(cave.screens.size(), 3u);
    EXPECT_EQ(cave.screens[1].screen.name, "front");
    EXPECT_EQ(cave.screens[2].viewport, (WindowRect{2560, 0, 1280, 1024}));
    EXPECT_EQ(cave.trackers.size(), 2u);
    EXPECT_EQ(cave.headTarget, "body0");
    EXPECT_EQ(cave.handTarget, "spacemouse");
    EXPECT_EQ(cave.stereo, StereoMode::SideBySide);
}

TEST(WallConfig, DefaultsFillTheWindowAndSitInFrontOfTheScreen) {
    const WallConfig wall =
        parse(R"({"screens": [{"name": "m", "pa": [-0.3, 1, 0], "pb": [0.3, 1, 0], "pc": [-0.3, 1.4, 0]}]})");
    EXPECT_EQ(wall.name, "wall");
    EXPECT_EQ(wall.screens[0].viewport, (WindowRect{0, 0, 1280, 720}));
    EXPECT_NEAR(glm::distance(wall.defaultHead.position_wall_m, glm::dvec3(0.0, 1.2, kDesktopViewDistance_m)), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(wall.eyeSeparation_m, kDefaultIpd_m);
    EXPECT_TRUE(wall.trackers.empty());
}

TEST(WallConfig, ViewportsBecomeGlViewports) {
    const WindowRect top{100, 0, 400, 300};
    EXPECT_EQ(top.toViewport(1000), (Viewport{100, 700, 400, 300}));
}

TEST(WallConfig, ReadsTrackersTargetsAndFiltering) {
    const WallConfig wall = parse(R"({
      "screens": [{"name": "wall", "pa": [-1.5, 0.5, 0], "pb": [1.5, 0.5, 0], "pc": [-1.5, 2.2, 0]}],
      "default_head": {"position_m": [0, 1.7, 2], "orientation_wxyz": [1, 0, 0, 0]},
      "trackers": [{"spec": "dtrack:udp://:5000", "rotation_wxyz": [0.70710678, -0.70710678, 0, 0], "translation_m": [0, 0, 1]}],
      "head_target": "body0", "hand_target": "flystick0",
      "filtering": {"filter": false, "predict_ms": 12.5, "timeout_s": 0.5}
    })");
    ASSERT_EQ(wall.trackers.size(), 1u);
    EXPECT_EQ(wall.trackers[0].spec, "dtrack:udp://:5000");
    EXPECT_NEAR(glm::length(wall.trackers[0].rotation), 1.0, 1e-15) << "normalised";
    EXPECT_EQ(wall.trackers[0].translation_m, glm::dvec3(0.0, 0.0, 1.0));
    EXPECT_EQ(wall.headTarget, "body0");
    EXPECT_FALSE(wall.filtering.filter);
    EXPECT_DOUBLE_EQ(wall.filtering.predict_ms, 12.5);
    EXPECT_DOUBLE_EQ(wall.filtering.timeout_s, 0.5);
}

struct BadWall {
    const char* json;
    const char* message;  // what the one-line error must contain
};

class WallConfigErrors : public ::testing::TestWithParam<BadWall> {};

TEST_P(WallConfigErrors, NameTheKey) {
    const std::string error = thrownMessage([] { parse(GetParam().json); });
    EXPECT_NE(error.find(GetParam().message), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << "one line: " << error;
    EXPECT_EQ(error.rfind("wall.json: ", 0), 0u) << error;
}

INSTANTIATE_TEST_SUITE_P(
    All, WallConfigErrors,
    ::testing::Values(
        BadWall{"{", "not valid JSON"},
        BadWall{"[]", "(top level): is not an object"},
        BadWall{R"({"screens": []})", "screens: is missing or not a non-empty array"},
        BadWall{R"({"screen": [], "screens": [{}]})", "screen: unknown key"},
        BadWall{R"({"screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0]}]})", "screens[0].pc: is missing"},
        BadWall{R"({"screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0], "pd": [1,1,0]}]})",
                "screens[0].pd: unknown key (expected one of name, pa, pb, pc, viewport, measured, node)"},
        BadWall{R"({"screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0.3,1,0]}]})", "not 90"},
        BadWall{R"({"screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1]}]})",
                "screens[0].pc: is not an array of 3 numbers"},
        BadWall{R"({"screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0]}], "default_head": {"position_m": [0, 0.5, -1]}})",
                "default_head: is on or behind the plane of screen 'a'"},
        BadWall{R"({"screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0], "viewport": [0,0,100,100]},
                                {"name": "b", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0], "viewport": [50,0,100,100]}]})",
                "screens[1].viewport: overlaps the viewport of screen 'a'"},
        BadWall{R"({"screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0], "viewport": [0,0,100,100]},
                                {"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0], "viewport": [100,0,100,100]}]})",
                "screens[1].name: 'a' is used by screens[0] too"},
        BadWall{R"({"screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0]},
                                {"name": "b", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0]}]})",
                "screens[0].viewport: is missing"},
        BadWall{R"({"window": {"size": [640, 480]}, "screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0], "viewport": [600,0,100,100]}]})",
                "screens[0].viewport: reaches outside the 640x480 window"},
        BadWall{R"({"eye_separation_m": 64, "screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0]}]})",
                "eye_separation_m: is above 0.2 m"},
        BadWall{R"({"stereo": "3d", "screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0]}]})", "stereo: "},
        BadWall{R"({"trackers": [{"spec": "dtrack:udp://:5000", "rotation_wxyz": [1, 1, 0, 0]}], "screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0]}]})",
                "trackers[0].rotation_wxyz: is not a unit quaternion"},
        BadWall{R"({"filtering": {"predict": 10}, "screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0]}]})",
                "filtering.predict: unknown key"},
        BadWall{R"({"head_target": 3, "screens": [{"name": "a", "pa": [0,0,0], "pb": [1,0,0], "pc": [0,1,0]}]})",
                "head_target: is not a string"},
        // Found by FuzzWallConfig: x + width overflowed an int (undefined behaviour).
        BadWall{R"({"screens": [{"name": "s", "pa": [0, 0, 0], "pb": [1, 0, 0], "pc": [0, 1, 0], "viewport": [2147483647, 0, 1, 1]}]})",
                "screens[0].viewport: reaches outside the 1280x720 window"},
        // An integer wider than an int was wrapped silently (2^32 + 100 read as 100).
        BadWall{R"({"screens": [{"name": "s", "pa": [0, 0, 0], "pb": [1, 0, 0], "pc": [0, 1, 0], "viewport": [4294967396, 0, 1, 1]}]})",
                "screens[0].viewport[0]: is out of range"},
        // Found by FuzzWallConfig: a number past a double's range threw out of the parser.
        BadWall{R"({"eye_separation_m": 1e999, "screens": []})", "not valid JSON ("},
        // Found by FuzzWallConfig: a line break in a key broke the message over two lines.
        BadWall{R"({"scre\ns": [], "screens": []})", "wall.json: scre\\x0as: unknown key"}));


void expectSameWall(const WallConfig& a, const WallConfig& b) {
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.windowWidth_px, b.windowWidth_px);
    EXPECT_EQ(a.windowHeight_px, b.windowHeight_px);
    EXPECT_EQ(a.fullscreen, b.fullscreen);
    EXPECT_EQ(a.eyeSeparation_m, b.eyeSeparation_m);
    EXPECT_EQ(a.stereo, b.stereo);
    EXPECT_EQ(a.defaultHead.position_wall_m, b.defaultHead.position_wall_m);
    EXPECT_EQ(a.defaultHead.R_wall_head, b.defaultHead.R_wall_head);
    ASSERT_EQ(a.screens.size(), b.screens.size());
    for (std::size_t i = 0; i < a.screens.size(); ++i) {
        EXPECT_EQ(a.screens[i].screen.name, b.screens[i].screen.name);
        EXPECT_EQ(a.screens[i].screen.pa_m, b.screens[i].screen.pa_m);
        EXPECT_EQ(a.screens[i].screen.pb_m, b.screens[i].screen.pb_m);
        EXPECT_EQ(a.screens[i].screen.pc_m, b.screens[i].screen.pc_m);
        EXPECT_EQ(a.screens[i].viewport, b.screens[i].viewport);
        EXPECT_EQ(a.screens[i].measured, b.screens[i].measured);
    }
    ASSERT_EQ(a.trackers.size(), b.trackers.size());
    for (std::size_t i = 0; i < a.trackers.size(); ++i) {
        EXPECT_EQ(a.trackers[i].spec, b.trackers[i].spec);
        EXPECT_EQ(a.trackers[i].rotation, b.trackers[i].rotation);
        EXPECT_EQ(a.trackers[i].translation_m, b.trackers[i].translation_m);
    }
    EXPECT_EQ(a.comfort, b.comfort);
    EXPECT_EQ(a.headTarget, b.headTarget);
    EXPECT_EQ(a.handTarget, b.handTarget);
    const WallFiltering &f = a.filtering, &g = b.filtering;
    EXPECT_EQ(f.filter, g.filter);
    EXPECT_EQ(f.positionMinCutoff_hz, g.positionMinCutoff_hz);
    EXPECT_EQ(f.positionBeta, g.positionBeta);
    EXPECT_EQ(f.orientationMinCutoff_hz, g.orientationMinCutoff_hz);
    EXPECT_EQ(f.orientationBeta, g.orientationBeta);
    EXPECT_EQ(f.predict_ms, g.predict_ms);
    EXPECT_EQ(f.timeout_s, g.timeout_s);
    EXPECT_EQ(f.hold_s, g.hold_s);
    EXPECT_EQ(f.ease_s, g.ease_s);
    EXPECT_EQ(f.recover_s, g.recover_s);
}

TEST(WallConfig, ScreensOnClusterNodesHaveAWindowEach) {
    // Three nodes, each a screen filling its own window: the same viewport on every node is no
    // overlap, and a screen alone on its node may leave its viewport out.
    const WallConfig wall = parse(R"({
      "window": {"size": [640, 480]},
      "screens": [{"name": "left", "pa": [-1.5, 0, 1.5], "pb": [-1.5, 0, -1.5], "pc": [-1.5, 2.4, 1.5], "node": 0},
                  {"name": "front", "pa": [-1.5, 0, -1.5], "pb": [1.5, 0, -1.5], "pc": [-1.5, 2.4, -1.5], "node": 1, "viewport": [0, 0, 640, 480]},
                  {"name": "right", "pa": [1.5, 0, -1.5], "pb": [1.5, 0, 1.5], "pc": [1.5, 2.4, -1.5], "node": 2}],
      "default_head": {"position_m": [0, 1.7, 0]}})");
    ASSERT_EQ(wall.screens.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(wall.screens[static_cast<std::size_t>(i)].node, i);
        EXPECT_EQ(wall.screens[static_cast<std::size_t>(i)].viewport, (WindowRect{0, 0, 640, 480}));
    }
    const WallConfig again = parseWallConfig(formatWallConfig(wall), "formatted");
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(again.screens[i].node, wall.screens[i].node);
    // Two screens of one node still share its window.
    EXPECT_EQ(thrownMessage([] {
                  parse(R"({"screens": [{"name": "a", "pa": [-1.5, 0, 0], "pb": [0, 0, 0], "pc": [-1.5, 2, 0], "node": 1, "viewport": [0, 0, 100, 100]},
                                        {"name": "b", "pa": [0, 0, 0], "pb": [1.5, 0, 0], "pc": [0, 2, 0], "node": 1, "viewport": [50, 0, 100, 100]}],
                             "default_head": {"position_m": [0, 1.7, 2]}})");
              }),
              "wall.json: screens[1].viewport: overlaps the viewport of screen 'a'");
    EXPECT_EQ(thrownMessage([] {
                  parse(R"({"screens": [{"name": "a", "pa": [-1.5, 0.5, 0], "pb": [1.5, 0.5, 0], "pc": [-1.5, 2.2, 0], "node": -1}],
                             "default_head": {"position_m": [0, 1.7, 2]}})");
              }),
              "wall.json: screens[0].node: is not an MPI rank from 0 to 4095");
}

TEST(WallConfig, ComfortStereoIsAWallsOwnChoiceAndOffByDefault) {
    const std::string screens = R"("screens": [{"name": "a", "pa": [-1, 0.5, 0], "pb": [1, 0.5, 0], "pc": [-1, 2, 0]}])";
    EXPECT_FALSE(parse("{" + screens + "}").comfort);
    EXPECT_TRUE(parse(R"({"comfort": true, )" + screens + "}").comfort);
    EXPECT_EQ(thrownMessage([&] { parse(R"({"comfort": 1, )" + screens + "}"); }), "wall.json: comfort: is not true or false");
}

TEST(WallConfigWriter, EveryExampleWallRoundTripsExactly) {
    for (const char* name : {"desktop.json", "powerwall.json", "cave.json"}) {
        SCOPED_TRACE(name);
        const WallConfig wall = loadWallConfig(std::filesystem::path(CW_SOURCE_DIR) / "app" / "walls" / name);
        const std::string text = formatWallConfig(wall);
        SCOPED_TRACE(text);
        const WallConfig again = parseWallConfig(text, "formatted");
        expectSameWall(wall, again);
        EXPECT_EQ(formatWallConfig(again), text) << "formatting is stable";
    }
}

TEST(WallConfigWriter, AWallBuiltInCodeRoundTripsWithItsAwkwardNumbers) {
    WallConfig wall = desktopWall(1920, 1080);
    wall.name = "lab \"north\" wall";
    wall.eyeSeparation_m = 0.0637;
    wall.stereo = StereoMode::Anaglyph;
    wall.comfort = true;
    wall.fullscreen = true;
    wall.screens[0].measured = true;
    wall.screens[0].screen.pa_m.x = -0.1 - 0.2;  // 0.30000000000000004: must survive
    // A unit quaternion the reader's normalisation leaves bit for bit as it is.
    wall.trackers.push_back({"dtrack:udp://:5000", glm::dquat(0.5, -0.5, 0.5, 0.5), {1e-7, 2.5, -3.0}});
    wall.headTarget = "body0";
    wall.handTarget = "flystick1";
    wall.filtering.filter = false;
    wall.filtering.predict_ms = 0.0;
    wall.filtering.recover_s = 1.0 / 3.0;
    expectSameWall(wall, parseWallConfig(formatWallConfig(wall), "formatted"));
}

}  // namespace
}  // namespace cw::render
