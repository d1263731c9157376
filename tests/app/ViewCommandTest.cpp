// End to end: `citywall view --headless` as a user runs it (under Xvfb + Mesa llvmpipe in
// ./run test): frames, stats, stereo modes, errors, and golden images of the embedded tiny city.

#include <cw/render/ImageFile.h>

#include <cstdlib>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CitywallRunner.h"
#include "TestData.h"

namespace {

using namespace cw::test;

/// synthetic:tiny, baked once per test process (ctest runs the tests of this binary in parallel
/// processes, so each bakes its own).
const fs::path& tinyScene() {
    static const fs::path scene = [] {
        const fs::path scratch = scratchDirectory("ViewCommand.Scene." + std::to_string(::getpid()));
        const fs::path file = scratch / "tiny.cwscene";
        const RunResult result = runCitywall("preprocess synthetic:tiny -q -o " + quoted(file), scratch);
        if (result.exitCode != 0) throw std::runtime_error("preprocess synthetic:tiny failed: " + result.output);
        return file;
    }();
    return scene;
}

std::size_t pngCount(const fs::path& directory) {
    std::size_t count = 0;
    if (!fs::exists(directory)) return 0;
    for (const auto& entry : fs::directory_iterator(directory)) count += entry.path().extension() == ".png";
    return count;
}

int lineCount(const std::string& text) {
    int lines = 0;
    for (const char c : text) lines += c == '\n';
    return lines;
}

cw::render::Image readPng(const fs::path& path) { return cw::render::readImage(path); }

TEST(ViewCommand, HelpAndKeyMap) {
    const fs::path scratch = scratchDirectory("ViewCommand.Help");
    for (const char* arguments : {"view --help", "bench render --help"}) {
        const RunResult result = runCitywall(arguments, scratch);
        EXPECT_EQ(result.exitCode, 0) << arguments << "\n" << result.output;
        EXPECT_NE(result.output.find("Usage"), std::string::npos) << arguments;
    }
    const RunResult keys = runCitywall("view --help-keys", scratch);
    EXPECT_EQ(keys.exitCode, 0) << keys.output;
    EXPECT_NE(keys.output.find("giant"), std::string::npos) << keys.output;
}

TEST(ViewCommand, HeadlessWritesFramesAndStats) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ViewCommand.Headless");
    const RunResult result = runCitywall("view " + quoted(tinyScene()) + " --headless --frames 3 --size 160x90 --out " +
                                             quoted(scratch / "frames") + " --stats " + quoted(scratch / "stats.json"),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_EQ(pngCount(scratch / "frames"), 3u);
    const cw::render::Image first = readPng(scratch / "frames" / "000000.png");
    EXPECT_EQ(first.width, 160);
    EXPECT_EQ(first.height, 90);
    const auto stats = readJson(scratch / "stats.json");
    EXPECT_EQ(stats["frames"], 3);
    EXPECT_GT(stats["fps_median"].get<double>(), 0.0);
    const auto& ms = stats["frame_ms"];
    EXPECT_LE(ms["min"].get<double>(), ms["median"].get<double>());
    EXPECT_LE(ms["median"].get<double>(), ms["max"].get<double>());
    EXPECT_GT(stats["draw_calls"].get<int>(), 0);
    EXPECT_GT(stats["triangles"].get<int>(), 0);
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

TEST(ViewCommand, CameraPathSetsTheFrameCountAndEveryStereoModeRenders) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ViewCommand.Path");
    std::ofstream(scratch / "path.json") << R"({"keys": [
        {"t": 0, "position": [0, -600, 200], "yaw_deg": 0, "pitch_deg": -15},
        {"t": 1, "position": [0, -300, 120], "yaw_deg": 20, "pitch_deg": -10}]})";
    const RunResult path = runCitywall("view " + quoted(tinyScene()) + " --headless --fps 5 --size 96x64 --camera-path " +
                                           quoted(scratch / "path.json") + " --out " + quoted(scratch / "path"),
                                       scratch);
    ASSERT_EQ(path.exitCode, 0) << path.output;
    EXPECT_EQ(pngCount(scratch / "path"), 6u) << "1 s at 5 fps, both ends";

    for (const char* mode : {"mono", "side-by-side", "top-bottom", "anaglyph"}) {
        const fs::path out = scratch / mode;
        const RunResult result = runCitywall(
            "view " + quoted(tinyScene()) + " --headless --size 128x64 --stereo " + mode + " --out " + quoted(out), scratch);
        ASSERT_EQ(result.exitCode, 0) << mode << "\n" << result.output;
        EXPECT_EQ(readPng(out / "000000.png").width, 128) << mode;
    }
}

TEST(ViewCommand, TheWindowedViewerRunsAndQuits) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ViewCommand.Window");
    const RunResult window = runCitywall("view " + quoted(tinyScene()) + " --frames 3 --size 160x90 --stereo anaglyph -q", scratch);
    EXPECT_EQ(window.exitCode, 0) << window.output;
    // Quad buffer needs a stereo visual: where the display has none (Xvfb), a clear one-line refusal.
    const RunResult quad = runCitywall("view " + quoted(tinyScene()) + " --frames 2 --size 160x90 --stereo quad-buffer -q", scratch);
    if (quad.exitCode != 0) {
        EXPECT_EQ(lineCount(quad.output), 1) << quad.output;
        EXPECT_NE(quad.output.find("quad-buffer"), std::string::npos) << quad.output;
    }
}

TEST(ViewCommand, BadInputIsOneLineNamingItAndLeavesNothing) {
    const fs::path scratch = scratchDirectory("ViewCommand.BadInput");
    std::ofstream(scratch / "garbage.cwscene") << "not a scene";
    std::ofstream(scratch / "bad-path.json") << R"({"keys": [{"t": 0, "position": [0, 0]}]})";
    const std::string out = " --out " + quoted(scratch / "frames") + " --stats " + quoted(scratch / "stats.json");
    const std::string scene = quoted(tinyScene());
    const struct {
        std::string arguments;
        std::string named;
    } cases[] = {
        {"view " + quoted(scratch / "missing.cwscene") + " --headless" + out, "missing.cwscene"},
        {"view " + quoted(scratch / "garbage.cwscene") + " --headless" + out, "garbage.cwscene"},
        {"view " + scene + " --headless --size 12by4" + out, "--size"},
        {"view " + scene + " --headless --stereo wobble" + out, "wobble"},
        {"view " + scene + " --headless --effects shadows,glitter" + out, "glitter"},
        {"view " + scene + " --headless --camera 1,2,3" + out, "--camera"},
        {"view " + scene + " --headless --loa zero" + out, "--loa"},
        {"view " + scene + " --headless --camera-path " + quoted(scratch / "bad-path.json") + out, "bad-path.json"},
        {"view " + scene + " --headless --stereo quad-buffer" + out, "quad-buffer"},
        {"view " + scene + out, "--headless"},
        {"view " + scene + " --headless --wall " + quoted(scratch / "no-wall.json") + out, "no-wall.json"},
        {"view " + scene + " --headless --size 96x64 --wall " + quoted(fs::path(CW_SOURCE_DIR) / "app/walls/cave.json") + out,
         "--size"},
        {"view " + scene + " --headless --record " + quoted(scratch / "rec.csv") + out, "--record"},
        {"view " + scene + " --headless --tracker vicon:udp://:800" + out, "vicon"},
        {"view " + scene + " --headless --disparity-budget 3,1" + out, "--disparity-budget"},
        {"view " + scene + " --headless --stereo-depth deep" + out, "--stereo-depth 'deep'"},
        {"view " + scene + " --headless --tracker replay:" + (scratch / "no-replay.csv").string() + out, "no-replay.csv"},
    };
    for (const auto& c : cases) {
        const RunResult result = runCitywall(c.arguments, scratch);
        EXPECT_NE(result.exitCode, 0) << c.arguments;
        EXPECT_EQ(lineCount(result.output), 1) << c.arguments << "\n" << result.output;
        EXPECT_NE(result.output.find(c.named), std::string::npos) << c.arguments << "\n" << result.output;
        EXPECT_FALSE(fs::exists(scratch / "stats.json")) << c.arguments;
        EXPECT_FALSE(fs::exists(scratch / "frames")) << c.arguments << ": not even an empty frame directory";
    }
}

// A three-screen wall with a tracked head from a replay file: one frame per screen and a recording.
TEST(ViewCommand, HeadlessWallWithATrackerWritesEveryScreenAndRecords) {
    const fs::path scratch = scratchDirectory("ViewCommand.Wall");
    std::ofstream(scratch / "head.csv") << "time_s,target,x_m,y_m,z_m,qw,qx,qy,qz,buttons,axes\n"
                                           "0,body0,0.1,1.7,0.2,1,0,0,0,0,\n0.05,body0,0.2,1.7,0.2,1,0,0,0,0,\n";
    std::ofstream(scratch / "cave.json") << R"({
      "window": {"size": [288, 64]}, "stereo": "side-by-side",
      "screens": [
        {"name": "left",  "pa": [-1.5, 0, 1.5],  "pb": [-1.5, 0, -1.5], "pc": [-1.5, 2.4, 1.5],  "viewport": [0, 0, 96, 64]},
        {"name": "front", "pa": [-1.5, 0, -1.5], "pb": [1.5, 0, -1.5],  "pc": [-1.5, 2.4, -1.5], "viewport": [96, 0, 96, 64]},
        {"name": "right", "pa": [1.5, 0, -1.5],  "pb": [1.5, 0, 1.5],   "pc": [1.5, 2.4, -1.5],  "viewport": [192, 0, 96, 64]}],
      "default_head": {"position_m": [0, 1.7, 0]},
      "trackers": [{"spec": "replay:)" + (scratch / "head.csv").string() + R"(?speed=max"}],
      "head_target": "body0"})";
    const fs::path frames = scratch / "frames";
    const RunResult result = runCitywall("view " + quoted(tinyScene()) + " --headless --frames 2 --wall " +
                                             quoted(scratch / "cave.json") + " --out " + quoted(frames) + " --record " +
                                             quoted(scratch / "recorded.csv") + " --stats " + quoted(scratch / "stats.json"),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    for (const char* name : {"000000_left.png", "000000_front.png", "000000_right.png", "000001_front.png"}) {
        const cw::render::Image image = cw::render::readImage(frames / name);
        EXPECT_EQ(image.width, 96) << name;
        EXPECT_EQ(image.height, 64) << name;
    }
    const nlohmann::json stats = readJson(scratch / "stats.json");
    EXPECT_EQ(stats.at("frames"), 6) << "two frames of three screens";
    // A wall keeps the physical eyes: comfort stereo is a wall's own choice ("comfort": true).
    ASSERT_EQ(stats.at("stereo_depth").size(), 2u) << "one screen measured per frame";
    for (const nlohmann::json& frame : stats.at("stereo_depth")) {
        EXPECT_EQ(frame.at("stereo"), "physical");
        EXPECT_EQ(frame.at("eye_separation_m").get<double>(), 0.064);
    }
    EXPECT_TRUE(fs::exists(scratch / "recorded.csv"));
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());

    // The same wall in a window: every screen presented into its viewport.
    const RunResult window = runCitywall("view " + quoted(tinyScene()) + " --frames 3 -q --wall " + quoted(scratch / "cave.json"), scratch);
    EXPECT_EQ(window.exitCode, 0) << window.output;
}

/// Renders the tiny city from a fixed camera and compares with tests/app/golden/<name>.png.
/// CW_UPDATE_GOLDEN=1 writes the golden image instead (review it before committing).
void expectGolden(const std::string& name, const std::string& arguments, const std::string& camera = "0,-700,260,0,-20",
                  const fs::path& scene = tinyScene()) {
    const fs::path scratch = scratchDirectory("ViewCommand.Golden." + name);
    const RunResult result = runCitywall("view " + quoted(scene) + " --headless --camera " + camera + " " + arguments +
                                             " --out " + quoted(scratch),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    const fs::path actualPath = scratch / "000000.png";
    const fs::path goldenPath = fs::path(CW_SOURCE_DIR) / "tests" / "app" / "golden" / (name + ".png");
    if (const char* update = std::getenv("CW_UPDATE_GOLDEN"); update && std::string(update) == "1") {
        fs::copy_file(actualPath, goldenPath, fs::copy_options::overwrite_existing);
        GTEST_SKIP() << "golden image written: " << goldenPath;
    }
    ASSERT_TRUE(fs::exists(goldenPath)) << "no golden image " << goldenPath << " (CW_UPDATE_GOLDEN=1 writes it)";
    const cw::render::Image actual = readPng(actualPath);
    const cw::render::Image golden = readPng(goldenPath);
    const auto difference = cw::render::compareImages(actual, golden, 32);
    ASSERT_TRUE(difference) << "size differs: " << actual.width << "x" << actual.height << " vs " << golden.width << "x"
                            << golden.height;
    const fs::path diffPath = scratch / (name + ".diff.png");
    const bool close = difference->fractionAbove < 0.01 && difference->meanAbsolute < 2.0;
    if (!close) {
        EXPECT_NO_THROW(cw::render::writeImage(diffPath, difference->diff)) << "the diff image";
    }
    EXPECT_TRUE(close) << name << ": " << difference->fractionAbove * 100 << " % of pixels differ by more than 32, mean "
                       << difference->meanAbsolute << "; actual " << actualPath << ", diff " << diffPath;
}

TEST(ViewCommand, TheLegendNamesTheLandmarkUnderThePointer) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ViewCommand.Pointer");
    const auto frame = [&](const std::string& name, const std::string& pointer) {
        const RunResult result = runCitywall("view " + quoted(tinyScene()) + " --headless -q --size 320x180 --loa 1 " +
                                                 "--camera 0,-700,260,0,-20 --effects none,legend " + pointer + " --out " +
                                                 quoted(scratch / name),
                                             scratch);
        EXPECT_EQ(result.exitCode, 0) << result.output;
        return readPng(scratch / name / "000000.png");
    };
    // The Fernsehturm stands in the middle of the view, its top near the frame's top edge.
    const cw::render::Image plain = frame("plain", "");
    const cw::render::Image tower = frame("tower", "--pointer 163,40");
    const cw::render::Image sky = frame("sky", "--pointer 20,5");
    ASSERT_EQ(plain.pixels.size(), tower.pixels.size());
    EXPECT_EQ(plain.pixels, sky.pixels) << "nothing named over the sky";
    int changed = 0, top = plain.height, left = plain.width;
    for (int y = 0; y < plain.height; ++y) {
        for (int x = 0; x < plain.width; ++x) {
            const std::size_t i = static_cast<std::size_t>(plain.channels) * (static_cast<std::size_t>(y) * plain.width + x);
            if (std::abs(plain.pixels[i] - tower.pixels[i]) + std::abs(plain.pixels[i + 1] - tower.pixels[i + 1]) <= 30) continue;
            ++changed;
            top = std::min(top, y);
            left = std::min(left, x);
        }
    }
    EXPECT_GT(changed, 200) << "the legend names it";
    EXPECT_GT(top, plain.height * 3 / 4) << "in the lower-left panel only";
    EXPECT_LT(left, plain.width / 10);

    const RunResult bad = runCitywall("view " + quoted(tinyScene()) + " --headless --pointer 10", scratch);
    EXPECT_NE(bad.exitCode, 0);
    EXPECT_NE(bad.output.find("--pointer: expected X,Y pixels, got '10'"), std::string::npos) << bad.output;
}

TEST(ViewCommand, GoldenImageMono) {
    CW_REQUIRE_DISPLAY();
    expectGolden("tiny_mono", "--size 320x180 --loa 1");
}

TEST(ViewCommand, GoldenImageSideBySideWithoutEffects) {
    CW_REQUIRE_DISPLAY();
    // The physical eyes (comfort stereo, the default, is measured in ComfortStereoGLTest).
    expectGolden("tiny_side_by_side_plain", "--size 320x120 --loa 2 --stereo side-by-side --stereo-depth physical --effects none");
}

TEST(ViewCommand, GoldenImageTexturedStreetAtLoa0) {
    // LOA 0 of the tiny city from 30 m over a street: textured walls with windows and doors, roofs.
    CW_REQUIRE_DISPLAY();
    expectGolden("tiny_loa0_street", "--size 320x180 --loa 0", "0,-420,30,0,-10");
}

/// A material library of the CC0 textures in `textures` (real sizes from its SOURCES.md), written as
/// DIR/library.json with absolute paths, as the README shows it.
void writeCc0Library(const fs::path& directory, const fs::path& textures) {
    fs::create_directories(directory);
    const auto set = [&](const std::string& name, const std::string& category, const std::string& folder,
                         const std::string& extension, double width_m, double height_m, const std::string& tint) {
        const std::string base = (textures / folder / folder).string();
        return "{\"name\": \"" + name + "\", \"category\": \"" + category + "\", \"albedo\": \"" + base + "_Color." +
               extension + "\", \"normal\": \"" + base + "_Normal." + extension + "\", \"orm\": \"" + base + "_ORM." +
               extension + "\", \"size_m\": [" + std::to_string(width_m) + ", " + std::to_string(height_m) + "], \"tint\": " +
               tint + "}";
    };
    std::ofstream(directory / "library.json")
        << "{\"materials\": [" << set("plaster", "wall", "Plaster002", "jpg", 2.5, 2.5, "[1, 1, 1]") << ", "
        << set("plaster_ochre", "wall", "Plaster002", "jpg", 2.5, 2.5, "[1, 0.85, 0.6]") << ", "
        << set("bricks", "wall", "Bricks008", "jpg", 2.0, 2.0, "[1, 1, 1]") << ", "
        << set("concrete", "wall", "Concrete034", "jpg", 1.2, 0.6, "[1, 1, 1]") << ", "
        << set("tiles", "roof", "RoofingTiles010", "jpg", 2.4, 2.4, "[1, 1, 1]") << ", "
        << set("window", "upper_window", "Window", "png", 2.5, 3.0, "[1, 1, 1]") << ", "
        << set("shop", "ground_window", "Windows", "png", 3.0, 4.0, "[1, 1, 1]") << ", "
        << "{\"name\": \"door\", \"category\": \"door\", \"albedo\": \""
        << (textures / "doors" / "DE19F1FreisingDoor00005_small.png").string() << "\", \"size_m\": [1.5, 3.0]}],"
        << R"( "styles": [{"name": "old town", "probability": 0.7, "categories": {"wall": [{"material": "plaster", "probability": 2},
             {"material": "plaster_ochre"}, {"material": "bricks"}], "upper_window": ["window"], "ground_window": ["shop"],
             "door": ["door"], "roof": ["tiles"]}},
           {"name": "post-war", "probability": 0.3, "categories": {"wall": ["concrete"], "upper_window": ["window"],
             "ground_window": ["shop"], "door": ["door"], "roof": ["tiles"]}}]})";
}

TEST(ViewCommand, GoldenImageMunichAtLoa0WithTheCc0Library) {
    // The Altstadt south of Marienplatz with the real CC0 textures: plaster, brick and concrete
    // facades with windows, tiled roofs.
    CW_REQUIRE_DISPLAY();
    CW_REQUIRE_TEST_DATA(munich, "osm/munich_centre.osm.pbf");
    CW_REQUIRE_TEST_DATA(textures, "textures/Plaster002/Plaster002_Color.jpg");
    const fs::path scratch = scratchDirectory("ViewCommand.Munich");
    writeCc0Library(scratch / "cc0", textures.parent_path().parent_path());
    const fs::path scene = scratch / "munich.cwscene";
    const RunResult baked = runCitywall("preprocess " + quoted(munich) + " -q -o " + quoted(scene) + " --materials " +
                                            quoted(scratch / "cc0") + " --report " + quoted(scratch / "report.json"),
                                        scratch);
    ASSERT_EQ(baked.exitCode, 0) << baked.output;
    std::ifstream report(scratch / "report.json");
    const nlohmann::json json = nlohmann::json::parse(report);
    EXPECT_EQ(json["materials"]["count"].get<int>(), 8);
    EXPECT_EQ(json["materials"]["texture_layers"].get<int>(), 7 + 6 + 6);  // plaster_ochre shares; the door has only albedo
    expectGolden("munich_loa0_cc0", "--size 320x180 --loa 0", "-180,480,45,-10,-10", scene);
}

TEST(ViewCommand, TheFarFieldLooksLikeTheFullFacadesInOneMoreDraw) {
    // From 30 m over a street of the tiny city at 320x180 the far field starts about 150 m away
    // (a metre below a pixel): the houses down the street show their windows' mean colours instead
    // of the tiles, which is what the tiles' mipmaps show there, in a draw call of its own.
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ViewCommand.FarField");
    const auto render = [&](const std::string& name, const std::string& effects) {
        const fs::path out = scratch / name;
        const RunResult result =
            runCitywall("view " + quoted(tinyScene()) + " --headless --camera 0,-420,30,0,-10 --size 320x180 --loa 0 " +
                            "--effects " + effects + " --out " + quoted(out) + " --stats " + quoted(out / "stats.json"),
                        scratch);
        EXPECT_EQ(result.exitCode, 0) << result.output;
        std::ifstream in(out / "stats.json");
        return std::pair{readPng(out / "000000.png"), nlohmann::json::parse(in)["draw_calls"].get<int>()};
    };
    const auto [withFarField, drawsWith] = render("far", "all");
    const auto [withoutFarField, drawsWithout] = render("near", "all,-farfield");
    EXPECT_EQ(drawsWith, drawsWithout + 1);
    const auto difference = cw::render::compareImages(withFarField, withoutFarField, 32);
    ASSERT_TRUE(difference);
    EXPECT_GT(difference->meanAbsolute, 0.0) << "the far-field program drew nothing";
    EXPECT_LT(difference->fractionAbove, 0.01);
    EXPECT_LT(difference->meanAbsolute, 1.5);
}

TEST(ViewCommand, StatsCountTheMaterials) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("ViewCommand.MaterialStats");
    const RunResult result = runCitywall("view " + quoted(tinyScene()) + " --headless --loa 0 --size 64x36 --stats " +
                                             quoted(scratch / "stats.json"),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    std::ifstream in(scratch / "stats.json");
    const nlohmann::json stats = nlohmann::json::parse(in);
    EXPECT_GE(stats["materials"].get<int>(), 20);        // the built-in library
    EXPECT_GT(stats["texture_layers"].get<int>(), 10);
    EXPECT_GT(stats["texture_mib"].get<double>(), 1.0);
}

TEST(ViewCommand, GoldenImageAnaglyph) {
    CW_REQUIRE_DISPLAY();
    expectGolden("tiny_anaglyph", "--size 240x160 --loa 1 --stereo anaglyph --stereo-depth physical");
}

// Shares of bluish, greenish and reddish pixels in rows [top, bottom) of an RGB(A) frame.
struct ColourShares {
    double blue = 0.0, green = 0.0, red = 0.0;
};

ColourShares colourShares(const cw::render::Image& image, int top, int bottom) {
    ColourShares shares;
    int pixels = 0;
    for (int y = top; y < bottom; ++y) {
        const std::uint8_t* row = image.row(y);
        for (int x = 0; x < image.width; ++x, ++pixels) {
            const int r = row[x * image.channels], g = row[x * image.channels + 1], b = row[x * image.channels + 2];
            shares.blue += b > r + 30 && b > g;
            shares.green += g > r + 20 && g > b;
            shares.red += r > g + 30 && r > b + 30;
        }
    }
    if (pixels > 0) shares.blue /= pixels, shares.green /= pixels, shares.red /= pixels;
    return shares;
}

TEST(ViewCommand, ACadModelShowsItsOwnTexture) {
    // BoxTextured.glb, 10 m large and standing on the ground, seen from 5 m in front of its south
    // face: the frame is the face, and it shows the embedded image (blue sky over green hills,
    // upright), not the brick red of an abstract landmark or a facade of the library.
    CW_REQUIRE_DISPLAY();
    CW_REQUIRE_TEST_DATA(box, "models/assimp/BoxTextured.glb");
    const fs::path scratch = scratchDirectory("ViewCommand.CadTexture");
    std::ofstream(scratch / "landmarks.json")
        << nlohmann::json{{"crs", "local"}, {"models", {{{"file", box.string()}, {"position", {0, 0, 5}}, {"scale", 10.0}}}}}.dump();
    const RunResult preprocess = runCitywall("preprocess " + quoted(scratch / "landmarks.json") + " -q -o " +
                                                 quoted(scratch / "box.cwscene"),
                                             scratch);
    ASSERT_EQ(preprocess.exitCode, 0) << preprocess.output;
    for (const char* loa : {"0", "1"}) {
        const fs::path frames = scratch / (std::string("loa") + loa);
        const RunResult view = runCitywall("view " + quoted(scratch / "box.cwscene") + " --headless --size 160x120 --loa " +
                                               loa + " --camera 0,-10,5,0,0 --out " + quoted(frames),
                                           scratch);
        ASSERT_EQ(view.exitCode, 0) << view.output;
        const cw::render::Image frame = readPng(frames / "000000.png");
        const ColourShares upper = colourShares(frame, 0, frame.height / 3);
        const ColourShares lower = colourShares(frame, 2 * frame.height / 3, frame.height);
        EXPECT_GT(upper.blue, 0.2) << "LOA " << loa << ": the sky of the texture at the top";
        EXPECT_GT(lower.green, 0.2) << "LOA " << loa << ": its hills at the bottom";
        EXPECT_LT(upper.green, lower.green) << "LOA " << loa << ": upright, not upside down";
        EXPECT_LT(upper.red + lower.red, 0.05) << "LOA " << loa << ": no brick red";
    }
}

}  // namespace
