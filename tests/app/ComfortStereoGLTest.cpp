// Comfort stereo end to end (issue 17): ViewSession and the real renderer on synthetic:small and a
// real OSM extract, side by side. The depth the renderer probes goes back into the session each
// frame, as the viewer's loop does; then every visible pixel of the right eye is reprojected into
// the left eye through the two projections and its disparity measured. At street level, 150 m and
// 1,500 m it must stay within the budget with near-zero parallax at the focus, where the physical
// eyes of today blow it. A flight from the street to the overview (the real executable's
// --camera-path and --stats) changes the eye separation by no step over 5 %.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cw/render/ComfortStereo.h>
#include <cw/render/Renderer.h>
#include <cw/scene/SceneFile.h>

#include "CitywallRunner.h"
#include "GlTestContext.h"
#include "TestData.h"
#include "ViewSession.h"

namespace cw {
namespace {

using test::quoted;
using test::RunResult;
using test::runCitywall;
namespace fs = std::filesystem;

constexpr int kWidth_px = 320;  // both eyes: 160 px each
constexpr int kHeight_px = 90;

/// A scene baked by the real executable, once per process and input.
fs::path bakedScene(const std::string& input, const std::string& name) {
    const fs::path scratch = test::scratchDirectory("ComfortStereo." + name);
    const fs::path scene = scratch / (name + ".cwscene");
    const RunResult result = runCitywall("preprocess " + quoted(input) + " -q -o " + quoted(scene), scratch);
    if (result.exitCode != 0) ADD_FAILURE() << "preprocess " << input << ": " << result.output;
    return scene;
}

const fs::path& smallCity() {
    static const fs::path scene = bakedScene("synthetic:small", "small");
    return scene;
}

/// The disparities of one frame: every visible pixel of the right eye, as fractions of the eye's width.
struct Disparities {
    double min = 0.0, max = 0.0;
    double focusMedian = 0.0;  ///< the median over the central third (the focus region)
    std::size_t pixels = 0;
};

/// Reprojects each drawn pixel of `depth` (the right eye of `view`) into the left eye.
Disparities measureDisparities(const render::FrameView& view, const render::DepthImage& depth) {
    const render::EyeView& left = view.eyes[0];
    const render::EyeView& right = view.eyes[1];
    const glm::dmat4 clipLeft_city = render::reversedZProjection(left.frustum) * render::viewOfCity(left, view.T_wall_city);
    const glm::dmat4 city_clipRight = glm::inverse(render::reversedZProjection(right.frustum) * render::viewOfCity(right, view.T_wall_city));
    Disparities d;
    d.min = 1e9;
    d.max = -1e9;
    std::vector<double> central;
    for (int y = 0; y < depth.height_px; ++y)
        for (int x = 0; x < depth.width_px; ++x) {
            const float z = depth.at(x, y);
            if (!(z > 0.0f)) continue;
            const glm::dvec2 ndc((x + 0.5) / depth.width_px * 2.0 - 1.0, (y + 0.5) / depth.height_px * 2.0 - 1.0);
            const glm::dvec4 city = city_clipRight * glm::dvec4(ndc, z, 1.0);
            const glm::dvec4 clipLeft = clipLeft_city * (city / city.w);
            const double disparity = 0.5 * (ndc.x - clipLeft.x / clipLeft.w);  // right minus left, image widths
            d.min = std::min(d.min, disparity);
            d.max = std::max(d.max, disparity);
            ++d.pixels;
            if (x >= depth.width_px / 3 && x < depth.width_px - depth.width_px / 3 && y >= depth.height_px / 3 &&
                y < depth.height_px - depth.height_px / 3)
                central.push_back(disparity);
        }
    if (!central.empty()) {
        std::nth_element(central.begin(), central.begin() + static_cast<std::ptrdiff_t>(central.size() / 2), central.end());
        d.focusMedian = central[central.size() / 2];
    }
    return d;
}

class ComfortStereoView : public ::testing::Test {
protected:
    void open(const fs::path& scenePath) {
        scene.emplace(scene::SceneFile::open(scenePath));
        render::RendererSettings settings;
        settings.stereo = render::StereoMode::SideBySide;
        settings.width_px = kWidth_px;
        settings.height_px = kHeight_px;
        settings.effects = render::parseEffects("none");
        renderer = render::Renderer::create(*scene, settings);
        renderer->setDepthProbe(true);
    }

    /// The frame at `pose` after `frames` frames of 1/30 s there, each measured by the next, with
    /// comfort stereo on or the physical eyes; its disparities.
    Disparities settledAt(const render::CameraPose& pose, bool comfort, int frames = 40) {
        app::ViewSettings settings;
        settings.stereo = render::StereoMode::SideBySide;
        settings.comfort = comfort;
        app::ViewSession session(*scene, settings, [this](double x, double y) { return renderer->groundHeight(x, y); });
        session.setScreen(render::desktopScreen(kWidth_px, kHeight_px), render::desktopHead());
        session.jumpTo(pose);
        for (int frame = 0; frame <= frames; ++frame) {
            renderer->render(session.frameView(0));
            session.measureDepth(renderer->probedDepth());
            session.advanceTo(pose, frame == 0 ? 0.0 : 1.0 / 30.0);
        }
        const render::FrameView view = session.frameView(0);
        renderer->render(view);
        const render::DepthImage depth = renderer->probedDepth();
        EXPECT_EQ(depth.eye, render::Eye::Right);
        EXPECT_EQ(depth.width_px, kWidth_px / 2);
        lastRig = session.comfortStereo().rig();
        return measureDisparities(view, depth);
    }

    /// Street level (1.7 m, at the south edge looking north), 150 m and 1,500 m over the scene,
    /// each looking at its centre: within the budget with comfort, beyond it with the physical eyes.
    void expectComfortAtEveryHeight(const std::string& name) {
        const glm::dvec3 centre = renderer->sceneCentre_m();
        const double radius = renderer->sceneRadius_m();
        const double ground = renderer->groundHeight(centre.x, centre.y);
        const render::DisparityBudget budget;
        struct Height {
            const char* name;
            double height_m;
            double back_m;  ///< south of the centre
        };
        for (const Height& h : {Height{"street", 1.7, 0.72 * radius}, Height{"150 m", 150.0, 0.9 * radius}, Height{"1500 m", 1500.0, 1800.0}}) {
            SCOPED_TRACE(name + " at " + h.name);
            render::CameraPose pose;
            pose.position_city_m = centre + glm::dvec3(0.0, -h.back_m, 0.0);
            pose.position_city_m.z = renderer->groundHeight(pose.position_city_m.x, pose.position_city_m.y) + h.height_m;
            pose.pitch_rad = h.height_m < 10.0 ? 0.0 : -std::atan2(pose.position_city_m.z - ground, h.back_m);
            const Disparities physical = settledAt(pose, false, 1);
            const Disparities comfort = settledAt(pose, true);
            std::printf("[          ] %s at %s: physical disparity %.2f %% to %.2f %% of the eye's width; comfort %.2f %% to %.2f %% "
                        "(focus %.0f m, eye separation %.3f m), focus region %.3f %%, %zu pixels\n",
                        name.c_str(), h.name, 100 * physical.min, 100 * physical.max, 100 * comfort.min, 100 * comfort.max,
                        lastRig.focus, lastRig.eyeSeparation, 100 * comfort.focusMedian, comfort.pixels);
            ASSERT_GT(comfort.pixels, static_cast<std::size_t>(kWidth_px / 2 * kHeight_px / 4)) << "the city is in view";
            EXPECT_GT(std::max(physical.min / budget.crossed, physical.max / budget.uncrossed), 1.5)
                << "the physical eyes are far outside the budget: the measurement sees it";
            EXPECT_GE(comfort.min, budget.crossed);
            EXPECT_LE(comfort.max, budget.uncrossed);
            EXPECT_LT(std::abs(comfort.focusMedian), 0.0005) << "near-zero parallax in the focus region";
            EXPECT_GT(comfort.max - comfort.min, 0.004) << "depth stays visible";
        }
    }

    std::optional<scene::SceneFile> scene;
    std::unique_ptr<render::Renderer> renderer;
    render::ComfortRig lastRig;
};

TEST_F(ComfortStereoView, SyntheticSmallStaysWithinTheBudgetAtEveryHeight) {
    CW_REQUIRE_GL();
    open(smallCity());
    expectComfortAtEveryHeight("synthetic:small");
}

TEST_F(ComfortStereoView, ARealExtractStaysWithinTheBudgetAtEveryHeight) {
    CW_REQUIRE_GL();
    CW_REQUIRE_TEST_DATA(osm, "osm/nyc_west_village.osm.pbf");
    open(bakedScene(osm.string(), "nyc"));
    expectComfortAtEveryHeight("nyc_west_village");
}

TEST(ComfortStereoFlight, TheEyeSeparationChangesSmoothlyFromTheStreetToTheOverview) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = test::scratchDirectory("ComfortStereo.Flight");
    // synthetic:small lies around the origin, its south edge about 2.5 km out: from 1.7 m in the
    // open before it, looking north, back and up to 1,500 m, clear of every building (a path
    // through one would meet a wall at a metre: comfort stereo then catches up faster, see
    // kComfortCatchUpStep).
    std::ofstream(scratch / "flight.json") << R"({"keys": [
        {"t": 0.0, "position": [0.0, -2300.0, 1.7], "yaw_deg": 0.0, "pitch_deg": 0.0},
        {"t": 3.0, "position": [0.0, -2700.0, 150.0], "yaw_deg": 0.0, "pitch_deg": -8.0},
        {"t": 8.0, "position": [0.0, -4200.0, 1500.0], "yaw_deg": 0.0, "pitch_deg": -30.0}]})";
    const RunResult result = runCitywall("view " + quoted(smallCity()) + " --headless -q --size 256x96 --stereo side-by-side --effects none " +
                                             "--loa 1 --fps 30 --camera-path " + quoted(scratch / "flight.json") + " --stats " +
                                             quoted(scratch / "stats.json"),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const nlohmann::json stats = test::readJson(scratch / "stats.json");
    const nlohmann::json& frames = stats.at("stereo_depth");
    ASSERT_EQ(frames.size(), 241u);
    double worstStep = 0.0, worstCrossed = 0.0, worstUncrossed = 0.0;
    const double first = frames.front().at("eye_separation_m").get<double>();
    double previous = first;
    for (const nlohmann::json& frame : frames) {
        ASSERT_EQ(frame.at("stereo").get<std::string>(), "comfort");
        const double separation = frame.at("eye_separation_m").get<double>();
        ASSERT_GT(separation, 0.0);
        worstStep = std::max(worstStep, std::abs(separation / previous - 1.0));
        previous = separation;
        worstCrossed = std::min(worstCrossed, frame.at("disparity_percent")[0].get<double>());
        worstUncrossed = std::max(worstUncrossed, frame.at("disparity_percent")[1].get<double>());
    }
    const double last = frames.back().at("eye_separation_m").get<double>();
    std::printf("[          ] street to overview, 241 frames: eye separation %.3f m to %.2f m, largest step %.2f %%; "
                "disparity %.2f %% to %.2f %% along the way\n",
                first, last, 100 * worstStep, worstCrossed, worstUncrossed);
    EXPECT_LE(worstStep, 0.05);
    EXPECT_GT(last / first, 100.0) << "the overview gets its depth";
    EXPECT_GE(worstCrossed, -1.0) << "every frame of the flight within the budget";
    EXPECT_LE(worstUncrossed, 2.0);
}

}  // namespace
}  // namespace cw
