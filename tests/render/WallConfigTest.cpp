#include <cw/render/WallConfig.h>

#include <gtest/gtest.h>

namespace cw::render {
namespace {

std::optional<WallConfig> parse(const std::string& text, std::string& error) {
    return parseWallConfig(text, "wall.json", error);
}

constexpr const char* kOneScreen = R"({
  "screens": [{"name": "wall", "pa": [-1.5, 0.5, 0], "pb": [1.5, 0.5, 0], "pc": [-1.5, 2.2, 0]}],
  "default_head": {"position_m": [0, 1.7, 2]}
})";

TEST(WallConfig, ExamplesLoad) {
    for (const char* name : {"desktop.json", "powerwall.json", "cave.json"}) {
        std::string error;
        const auto wall = loadWallConfig(std::filesystem::path(CW_SOURCE_DIR) / "app" / "walls" / name, error);
        EXPECT_TRUE(wall) << name << ": " << error;
    }
    std::string error;
    const auto cave = loadWallConfig(std::filesystem::path(CW_SOURCE_DIR) / "app/walls/cave.json", error);
    ASSERT_TRUE(cave) << error;
    ASSERT_EQ(cave->screens.size(), 3u);
    EXPECT_EQ(cave->screens[1].screen.name, "front");
    EXPECT_EQ(cave->screens[2].viewport, (WindowRect{2560, 0, 1280, 1024}));
    EXPECT_EQ(cave->trackers.size(), 2u);
    EXPECT_EQ(cave->headTarget, "body0");
    EXPECT_EQ(cave->handTarget, "spacemouse");
    EXPECT_EQ(cave->stereo, StereoMode::SideBySide);
}

TEST(WallConfig, DefaultsFillTheWindowAndSitInFrontOfTheScreen) {
    std::string error;
    auto wall = parse(R"({"screens": [{"name": "m", "pa": [-0.3, 1, 0], "pb": [0.3, 1, 0], "pc": [-0.3, 1.4, 0]}]})", error);
    ASSERT_TRUE(wall) << error;
    EXPECT_EQ(wall->name, "wall");
    EXPECT_EQ(wall->screens[0].viewport, (WindowRect{0, 0, 1280, 720}));
    EXPECT_NEAR(glm::distance(wall->defaultHead.position_wall_m, glm::dvec3(0.0, 1.2, kDesktopViewDistance_m)), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(wall->eyeSeparation_m, kDefaultIpd_m);
    EXPECT_TRUE(wall->trackers.empty());
}

TEST(WallConfig, ViewportsBecomeGlViewports) {
    const WindowRect top{100, 0, 400, 300};
    EXPECT_EQ(top.toViewport(1000), (Viewport{100, 700, 400, 300}));
}

TEST(WallConfig, ReadsTrackersTargetsAndFiltering) {
    std::string error;
    auto wall = parse(R"({
      "screens": [{"name": "wall", "pa": [-1.5, 0.5, 0], "pb": [1.5, 0.5, 0], "pc": [-1.5, 2.2, 0]}],
      "default_head": {"position_m": [0, 1.7, 2], "orientation_wxyz": [1, 0, 0, 0]},
      "trackers": [{"spec": "dtrack:udp://:5000", "rotation_wxyz": [0.70710678, -0.70710678, 0, 0], "translation_m": [0, 0, 1]}],
      "head_target": "body0", "hand_target": "flystick0",
      "filtering": {"filter": false, "predict_ms": 12.5, "timeout_s": 0.5}
    })", error);
    ASSERT_TRUE(wall) << error;
    ASSERT_EQ(wall->trackers.size(), 1u);
    EXPECT_EQ(wall->trackers[0].spec, "dtrack:udp://:5000");
    EXPECT_NEAR(glm::length(wall->trackers[0].rotation), 1.0, 1e-15) << "normalised";
    EXPECT_EQ(wall->trackers[0].translation_m, glm::dvec3(0.0, 0.0, 1.0));
    EXPECT_EQ(wall->headTarget, "body0");
    EXPECT_FALSE(wall->filtering.filter);
    EXPECT_DOUBLE_EQ(wall->filtering.predict_ms, 12.5);
    EXPECT_DOUBLE_EQ(wall->filtering.timeout_s, 0.5);
}

struct BadWall {
    const char* json;
    const char* message;  // what the one-line error must contain
};

class WallConfigErrors : public ::testing::TestWithParam<BadWall> {};

TEST_P(WallConfigErrors, NameTheKey) {
    std::string error;
    EXPECT_FALSE(parse(GetParam().json, error));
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
                "screens[0].pd: unknown key (expected one of name, pa, pb, pc, viewport, measured)"},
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

}  // namespace
}  // namespace cw::render
