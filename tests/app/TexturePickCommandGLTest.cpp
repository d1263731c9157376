// `citywall texture pick` as a user drives it: the real executable in a window under Xvfb, with
// real X input events (XTest) moving the pointer onto a corner handle, dragging it, and pressing
// keys, through XTestDriver.h.

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "CitywallRunner.h"
#include "SyntheticFacade.h"
#include "TestData.h"
#include "XTestDriver.h"  // last: Xlib's macros

namespace cw::test {
namespace {

// The picker's first frame is up, its window found and given the keyboard.
std::optional<ShownWindow> awaitPick(CitywallProcess& pick, XInput& x) { return awaitWindow(pick, x, "citywall texture pick"); }

struct Scene {
    fs::path dir, photo, graph;
    std::array<cv::Point2d, 4> truth_px;
};

// A synthetic facade photo and a graph load -> rectify (with `corners`) -> save.
Scene writeScene(const std::string& name, const std::string& corners) {
    Scene scene;
    scene.dir = scratchDirectory(name);
    const SyntheticFacade facade = drawSyntheticFacade(cv::imread((testDataRoot() / "textures/Facade005/Facade005_Color.jpg").string()),
                                                       cv::Size(1600, 1200), kLookingUpQuad_px);
    scene.photo = scene.dir / "photo.png";
    EXPECT_TRUE(cv::imwrite(scene.photo.string(), facade.bgr));
    scene.truth_px = facade.corners_px;
    scene.graph = scene.dir / "graph.json";
    std::ofstream(scene.graph) << R"({"nodes": [
    {"id": "photo", "op": "load", "file": "photo.png"},
    {"id": "front", "op": "rectify", "input": "photo", )" << corners << R"("size_m": [8, 10], "px_per_m": 20},
    {"id": "out", "op": "save", "input": "front", "file": "front.png"}]})";
    return scene;
}

const std::string kStartCorners = R"("corners_px": [[500, 300], [1100, 300], [1100, 900], [500, 900]], )";

std::vector<std::string> pickArguments(const Scene& scene) {
    return {"texture", "pick", scene.photo.string(), "--graph", scene.graph.string(), "--node", "front", "--window-size", "1000x750"};
}

TEST(TexturePickCommand, DraggingACornerWritesItIntoTheGraph) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Facade005/Facade005_Color.jpg");
    CW_REQUIRE_XTEST(x);
    const Scene scene = writeScene("TexturePick.Drag", kStartCorners);
    CitywallProcess pick(pickArguments(scene), scene.dir / "pick.log");
    const std::optional<ShownWindow> shown = awaitPick(pick, x);
    ASSERT_TRUE(shown) << pick.log();
    // The upper-right corner, 40 px right and 24 down on screen.
    drag(x, shown->window_px, shown->view.screenOf({1100, 300}), {40, 24});
    x.key(XK_Return);
    ASSERT_EQ(pick.awaitExit(), std::optional<int>(0)) << pick.log();

    const nlohmann::json corners = readJson(scene.graph)["nodes"][1]["corners_px"];
    EXPECT_NEAR(corners[1][0].get<double>(), 1100.0 + 40.0 / shown->view.scale, 0.1) << corners;
    EXPECT_NEAR(corners[1][1].get<double>(), 300.0 + 24.0 / shown->view.scale, 0.1) << corners;
    EXPECT_EQ(corners[0], nlohmann::json::parse("[500.0, 300.0]"));
    EXPECT_EQ(corners[2], nlohmann::json::parse("[1100.0, 900.0]"));
    const RunResult run = runCitywall("texture run " + quoted(scene.graph.string()), scene.dir);
    EXPECT_EQ(run.exitCode, 0) << run.output;
    EXPECT_TRUE(fs::exists(scene.dir / "front.png"));
}

TEST(TexturePickCommand, EscapeLeavesTheGraphAsItWas) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Facade005/Facade005_Color.jpg");
    CW_REQUIRE_XTEST(x);
    const Scene scene = writeScene("TexturePick.Escape", kStartCorners);
    const std::string before = readText(scene.graph);
    CitywallProcess pick(pickArguments(scene), scene.dir / "pick.log");
    const std::optional<ShownWindow> shown = awaitPick(pick, x);
    ASSERT_TRUE(shown) << pick.log();
    drag(x, shown->window_px, shown->view.screenOf({500, 900}), {-30, 30});
    x.key(XK_Escape);
    EXPECT_EQ(pick.awaitExit(), std::optional<int>(2)) << pick.log();
    EXPECT_EQ(readText(scene.graph), before);
}

double worstError_px(const nlohmann::json& corners, const std::array<cv::Point2d, 4>& truth) {
    double worst = 0.0;
    for (std::size_t i = 0; i < 4; ++i)
        worst = std::max(worst, std::hypot(corners[i][0].get<double>() - truth[i].x, corners[i][1].get<double>() - truth[i].y));
    return worst;
}

TEST(TexturePickCommand, PProposesTheFacadesQuad) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Facade005/Facade005_Color.jpg");
    CW_REQUIRE_XTEST(x);
    const Scene scene = writeScene("TexturePick.Propose", kStartCorners);
    CitywallProcess pick(pickArguments(scene), scene.dir / "pick.log");
    ASSERT_TRUE(awaitPick(pick, x)) << pick.log();
    x.key(XK_p);
    x.key(XK_Return);
    ASSERT_EQ(pick.awaitExit(), std::optional<int>(0)) << pick.log();
    const nlohmann::json corners = readJson(scene.graph)["nodes"][1]["corners_px"];
    EXPECT_LT(worstError_px(corners, scene.truth_px), 3.0) << corners;
}

TEST(TexturePickCommand, WithoutAGraphItStartsFromTheProposalAndPrintsTheCorners) {
    CW_REQUIRE_TEST_DATA(texture, "textures/Facade005/Facade005_Color.jpg");
    CW_REQUIRE_XTEST(x);
    const Scene scene = writeScene("TexturePick.Print", kStartCorners);
    CitywallProcess pick({"texture", "pick", scene.photo.string(), "--window-size", "800x600"}, scene.dir / "pick.log");
    ASSERT_TRUE(awaitPick(pick, x)) << pick.log();
    x.key(XK_Return);
    ASSERT_EQ(pick.awaitExit(), std::optional<int>(0)) << pick.log();
    const std::optional<std::smatch> line = pick.awaitLine(std::regex(R"(\{"corners_px": .*\})"));
    ASSERT_TRUE(line) << pick.log();
    EXPECT_LT(worstError_px(nlohmann::json::parse(line->str())["corners_px"], scene.truth_px), 3.0) << line->str();
}

}  // namespace
}  // namespace cw::test
