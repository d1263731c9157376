// `citywall materials list|show|set|preview` as a user runs them: on the built-in library, on a
// small library of generated maps and a PNG, and on the CC0 textures of ../shared/data.

#include <cw/core/Srgb.h>
#include <cw/materials/MaterialLibrary.h>
#include <cw/materials/MaterialMaps.h>
#include <cw/render/ImageFile.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "CitywallRunner.h"
#include "TestData.h"

namespace cw::test {
namespace {

using Colour = std::array<double, 3>;

std::string readBytes(const fs::path& path) {
    std::ifstream stream(path, std::ios::binary);
    std::stringstream text;
    text << stream.rdbuf();
    return text.str();
}

/// The line of `output` that starts (after spaces) with `start`, or "".
std::string lineStartingWith(const std::string& output, const std::string& start) {
    std::istringstream lines(output);
    for (std::string line; std::getline(lines, line);) {
        const std::size_t first = line.find_first_not_of(' ');
        if (first != std::string::npos && line.compare(first, start.size(), start) == 0) return line;
    }
    return {};
}

/// A folder library: a PNG wall, built-in maps for the rest, two styles (one choice a bare name).
fs::path smallLibrary(const fs::path& scratch) {
    const fs::path folder = scratch / "lib";
    fs::create_directories(folder / "maps");
    render::Image stone{16, 8, 3, std::vector<std::uint8_t>(16 * 8 * 3)};
    for (std::size_t i = 0; i < stone.pixels.size(); ++i) stone.pixels[i] = static_cast<std::uint8_t>(i % 3 == 0 ? 180 : 90);
    render::writeImage(folder / "maps/stone.png", stone);
    std::ofstream(folder / "library.json") << R"({
  "materials": [
    {"name": "stone", "category": "wall", "albedo": "maps/stone.png", "size_m": [3, 1.5]},
    {"name": "brick", "category": "wall", "albedo": "builtin:brick", "normal": "builtin:brick_n", "orm": "builtin:brick_orm",
     "size_m": [2, 2], "tint": [1, 0.9, 0.9]},
    {"name": "tiles", "category": "roof", "albedo": "builtin:roof_tiles"}
  ],
  "styles": [
    {"name": "old", "probability": 3, "categories": {"wall": [{"material": "stone", "probability": 0.25}, "brick"],
                                                     "roof": [{"material": "tiles"}]}},
    {"name": "plain", "categories": {"wall": ["brick"]}}
  ]
})";
    return folder;
}

TEST(MaterialsCommand, ListShowsEveryMaterialThenEveryStyleWithItsChoices) {
    const fs::path scratch = scratchDirectory("MaterialsCommand.List");
    const RunResult result = runCitywall("materials list " + quoted(smallLibrary(scratch).string()), scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("3 materials, 2 styles"), std::string::npos) << result.output;
    EXPECT_TRUE(std::regex_search(lineStartingWith(result.output, "stone "), std::regex(R"(stone +wall +3 x 1\.5 m +albedo +1 1 1$)")))
        << result.output;
    EXPECT_TRUE(std::regex_search(lineStartingWith(result.output, "brick "),
                                  std::regex(R"(brick +wall +2 x 2 m +albedo,normal,orm +1 0\.9 0\.9$)")))
        << result.output;
    EXPECT_TRUE(std::regex_search(lineStartingWith(result.output, "tiles "), std::regex(R"(tiles +roof +1 x 1 m +albedo +1 1 1$)")));
    EXPECT_NE(lineStartingWith(result.output, "old ").find("probability 3 (75 % of buildings)"), std::string::npos) << result.output;
    EXPECT_NE(lineStartingWith(result.output, "plain ").find("probability 1 (25 % of buildings)"), std::string::npos);
    EXPECT_NE(result.output.find("wall           stone 0.25 (20 %), brick 1 (80 %)"), std::string::npos) << result.output;
    EXPECT_NE(result.output.find("roof           tiles 1 (100 %)"), std::string::npos) << result.output;

    const RunResult builtIn = runCitywall("materials list builtin", scratch);
    ASSERT_EQ(builtIn.exitCode, 0) << builtIn.output;
    const materials::MaterialLibrary library = materials::builtInMaterialLibrary();
    for (const materials::Material& material : library.materials)
        EXPECT_NE(lineStartingWith(builtIn.output, material.name + " "), "") << material.name;
    EXPECT_NE(builtIn.output.find("wall           brick_red 0.7 (70 %), brick_dark 0.3 (30 %)"), std::string::npos) << builtIn.output;
}

TEST(MaterialsCommand, ShowGivesMapFilesWithTheirPixelSizesAndTheStylesUsingIt) {
    const fs::path scratch = scratchDirectory("MaterialsCommand.Show");
    const fs::path folder = smallLibrary(scratch);
    const RunResult stone = runCitywall("materials show " + quoted(folder.string()) + " stone", scratch);
    ASSERT_EQ(stone.exitCode, 0) << stone.output;
    EXPECT_NE(stone.output.find("maps/stone.png (16 x 8 px)"), std::string::npos) << stone.output;
    EXPECT_NE(stone.output.find("3 x 1.5 m"), std::string::npos) << stone.output;
    EXPECT_NE(stone.output.find("style old, weight 0.25 (20 % of its wall)"), std::string::npos) << stone.output;
    const RunResult style = runCitywall("materials show " + quoted((folder / "library.json").string()) + " plain", scratch);
    ASSERT_EQ(style.exitCode, 0) << style.output;
    EXPECT_NE(style.output.find("probability    1 (25 % of buildings)"), std::string::npos) << style.output;
    const RunResult missing = runCitywall("materials show builtin nothing", scratch);
    EXPECT_EQ(missing.exitCode, 1);
    EXPECT_EQ(missing.output, "citywall: built-in: no material or style 'nothing'\n");
}

TEST(MaterialsCommand, SetChangesExactlyTheNamedKeyAndKeepsTheRest) {
    const fs::path scratch = scratchDirectory("MaterialsCommand.Set");
    const fs::path folder = smallLibrary(scratch);
    const std::string lib = quoted(folder.string());
    nlohmann::json expected = readJson(folder / "library.json");

    RunResult result = runCitywall("materials set " + lib + " --material brick --size-m 2.5,1.25", scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("materials[1] 'brick': size_m [2,2] -> [2.5,1.25]"), std::string::npos) << result.output;
    expected["materials"][1]["size_m"] = {2.5, 1.25};
    EXPECT_EQ(readJson(folder / "library.json"), expected);

    result = runCitywall("materials set " + lib + " --material stone --tint 0.8,0.8,1", scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    expected["materials"][0]["tint"] = {0.8, 0.8, 1.0};
    EXPECT_EQ(readJson(folder / "library.json"), expected);

    result = runCitywall("materials set " + lib + " --style plain --probability 0.5", scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    expected["styles"][1]["probability"] = 0.5;
    EXPECT_EQ(readJson(folder / "library.json"), expected);

    // A bare name becomes an object with its weight; a material not listed yet is added.
    result = runCitywall("materials set " + lib + " --style old --category wall --choice brick --weight 0.75", scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_NE(result.output.find("styles[0] 'old': wall: brick weight 1 -> 0.75"), std::string::npos) << result.output;
    expected["styles"][0]["categories"]["wall"][1] = {{"material", "brick"}, {"probability", 0.75}};
    EXPECT_EQ(readJson(folder / "library.json"), expected);
    result = runCitywall("materials set " + lib + " --style plain --category wall --choice stone --weight 2", scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    expected["styles"][1]["categories"]["wall"].push_back({{"material", "stone"}, {"probability", 2}});
    EXPECT_EQ(readJson(folder / "library.json"), expected);

    // What the loader now reads is what was asked for.
    const materials::MaterialLibrary library = materials::loadMaterialLibrary(folder);
    EXPECT_FLOAT_EQ(library.materials[1].size_m[0], 2.5f);
    EXPECT_DOUBLE_EQ(library.styles[0].categories[0][1].probability, 0.75);
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

TEST(MaterialsCommand, AnInvalidSetIsRefusedInOneLineAndTheFileIsUntouched) {
    const fs::path scratch = scratchDirectory("MaterialsCommand.SetInvalid");
    const fs::path folder = smallLibrary(scratch);
    const std::string lib = quoted(folder.string());
    const std::string file = (folder / "library.json").string();
    const std::string before = readBytes(folder / "library.json");
    const std::vector<std::pair<std::string, std::string>> cases{
        {"--style old --probability -1", file + ": styles[0] 'old': probability must be a number >= 0"},
        {"--material brick --tint 1,-1,1", file + ": materials[1] 'brick': tint must be three numbers >= 0"},
        {"--material brick --size-m 0,2", file + ": materials[1] 'brick': size_m must be two positive numbers"},
        {"--style old --category wall --choice tiles --weight 1", file + ": styles[0] 'old': wall: material 'tiles' is a roof, not a wall"},
        {"--style plain --category wall --choice brick --weight 0", file + ": styles[1] 'plain': wall: no material has a weight > 0"},
        {"--style old --category walls --choice brick --weight 1", file + ": styles[0] 'old': unknown category 'walls'"},
        {"--material marble --size-m 1,1", file + ": no material 'marble' (materials: stone, brick, tiles)"},
        {"--style plain", file + ": styles 'plain': nothing to change (--probability, or --category --choice --weight)"},
    };
    for (const auto& [arguments, message] : cases) {
        const RunResult result = runCitywall("materials set " + lib + " " + arguments, scratch);
        EXPECT_EQ(result.exitCode, 1) << arguments;
        EXPECT_EQ(result.output, "citywall: " + message + "\n") << arguments;
        EXPECT_EQ(readBytes(folder / "library.json"), before) << arguments;
    }
    // Both styles at probability 0: each change alone is fine, the second one is refused.
    ASSERT_EQ(runCitywall("materials set " + lib + " --style plain --probability 0", scratch).exitCode, 0);
    const std::string withPlainOff = readBytes(folder / "library.json");
    const RunResult none = runCitywall("materials set " + lib + " --style old --probability 0", scratch);
    EXPECT_EQ(none.output, "citywall: " + file + ": no style has a probability > 0\n");
    EXPECT_EQ(readBytes(folder / "library.json"), withPlainOff);

    const RunResult builtIn = runCitywall("materials set builtin --style brick --probability 1", scratch);
    EXPECT_EQ(builtIn.exitCode, 1);
    EXPECT_EQ(builtIn.output, "citywall: builtin: the built-in library is read-only (set edits a folder's library.json)\n");
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

/// The mean colour of the w x h pixels of `image` at (x, y).
Colour meanColour(const render::Image& image, int x, int y, int w, int h) {
    Colour sum{0.0, 0.0, 0.0};
    for (int j = y; j < y + h; ++j) {
        for (int i = x; i < x + w; ++i) {
            for (int c = 0; c < 3; ++c) sum[c] += image.row(j)[image.channels * i + c];
        }
    }
    for (double& value : sum) value /= static_cast<double>(w) * h;
    return sum;
}

/// The mean colour of a material's albedo as the sheet should show it: tinted in linear light.
Colour expectedTileColour(const materials::Material& material, std::uint32_t size_px) {
    const materials::Image albedo = materials::loadMap(material.albedo, size_px);
    Colour sum{0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < albedo.rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c) sum[c] += 255.0 * linearToSrgb(srgbToLinear(albedo.rgba[i + c] / 255.0f) * material.tint[c]);
    }
    for (double& value : sum) value /= static_cast<double>(albedo.width) * albedo.height;
    return sum;
}

bool opaque(const materials::Material& material, std::uint32_t size_px) {
    const materials::Image albedo = materials::loadMap(material.albedo, size_px);
    for (std::size_t i = 3; i < albedo.rgba.size(); i += 4) {
        if (albedo.rgba[i] != 255) return false;
    }
    return true;
}

/// "  NAME   at X,Y" lines of a preview's output, by name.
std::map<std::string, std::pair<int, int>> placedTiles(const std::string& output) {
    std::map<std::string, std::pair<int, int>> tiles;
    const std::regex line(R"(\n  (\S(?:.*\S)?) +at (\d+),(\d+)(?=\n))");
    for (auto it = std::sregex_iterator(output.begin(), output.end(), line); it != std::sregex_iterator(); ++it)
        tiles[(*it)[1]] = {std::stoi((*it)[2]), std::stoi((*it)[3])};
    return tiles;
}

/// The sheet's checks for every material of `library`: one tile each, its pixels the albedo's
/// (opaque ones compared by mean colour), a caption under it.
void expectContactSheet(const materials::MaterialLibrary& library, const fs::path& png, const std::string& output, int tile_px) {
    const render::Image sheet = render::readImage(png);
    const auto tiles = placedTiles(output);
    ASSERT_EQ(tiles.size(), library.materials.size()) << output;
    for (const materials::Material& material : library.materials) {
        SCOPED_TRACE(material.name);
        ASSERT_EQ(tiles.count(material.name), 1u);
        const auto [x, y] = tiles.at(material.name);
        ASSERT_LE(x + tile_px, sheet.width);
        if (opaque(material, static_cast<std::uint32_t>(tile_px))) {
            const Colour shown = meanColour(sheet, x, y, tile_px, tile_px);
            const Colour expected = expectedTileColour(material, static_cast<std::uint32_t>(tile_px));
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(shown[c], expected[c], 1.5) << "channel " << c;
        }
        // The caption: light text pixels in the band under the tile, none in the sheet's margin above it.
        int textPixels = 0;
        for (int j = y + tile_px + 2; j < y + tile_px + 30 && j < sheet.height; ++j) {
            for (int i = x; i < x + tile_px; ++i) textPixels += sheet.row(j)[3 * i] > 150;
        }
        EXPECT_GT(textPixels, 20);
    }
}

/// `materials preview LIBRARY --sheet SCRATCH/NAME.png --tile-size N`, then the sheet's checks.
void previewAndExpectContactSheet(const std::string& libraryArgument, const materials::MaterialLibrary& library,
                                  const fs::path& scratch, const std::string& name, int tile_px) {
    const fs::path png = scratch / (name + ".png");
    const RunResult result = runCitywall("materials preview " + quoted(libraryArgument) + " --sheet " + quoted(png.string()) +
                                             " --tile-size " + std::to_string(tile_px),
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    expectContactSheet(library, png, result.output, tile_px);
}

TEST(MaterialsCommand, ContactSheetHasOneCaptionedTileOfItsAlbedoPerMaterial) {
    const fs::path scratch = scratchDirectory("MaterialsCommand.Sheet");
    const fs::path folder = smallLibrary(scratch);
    previewAndExpectContactSheet(folder.string(), materials::loadMaterialLibrary(folder), scratch, "sheet", 64);
    previewAndExpectContactSheet("builtin", materials::builtInMaterialLibrary(), scratch, "builtin", 96);
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

/// A library of the CC0 textures under `textures`: bricks with all three maps, a tinted plaster,
/// roof tiles; two styles.
fs::path cc0Library(const fs::path& textures, const fs::path& scratch) {
    const fs::path folder = scratch / "cc0";
    fs::create_directories(folder);
    std::ofstream(folder / "library.json") << R"({"materials": [)"
        << R"({"name": "bricks", "category": "wall", "albedo": ")" << (textures / "Bricks008/Bricks008_Color.jpg").string()
        << R"(", "normal": ")" << (textures / "Bricks008/Bricks008_Normal.jpg").string() << R"(", "orm": ")"
        << (textures / "Bricks008/Bricks008_ORM.jpg").string() << R"(", "size_m": [2, 2]},)"
        << R"({"name": "plaster", "category": "wall", "albedo": ")" << (textures / "Plaster002/Plaster002_Color.jpg").string()
        << R"(", "size_m": [3, 3], "tint": [1, 0.9, 0.7]},)"
        << R"({"name": "tiles", "category": "roof", "albedo": ")" << (textures / "RoofingTiles010/RoofingTiles010_Color.jpg").string()
        << R"(", "size_m": [2.5, 2.5]}],)"
        << R"("styles": [{"name": "brick town", "categories": {"wall": ["bricks"], "roof": ["tiles"]}},)"
        << R"({"name": "plaster town", "categories": {"wall": ["plaster"], "roof": ["tiles"]}}]})";
    return folder;
}

TEST(MaterialsCommand, ContactSheetOfTheSharedCc0Textures) {
    CW_REQUIRE_TEST_DATA(textures, "textures");
    CW_REQUIRE_TEST_DATA(bricks, "textures/Bricks008/Bricks008_Color.jpg");
    const fs::path scratch = scratchDirectory("MaterialsCommand.RealData");
    const fs::path folder = cc0Library(textures, scratch);
    const materials::Image photo = materials::readImage(bricks.string());
    const RunResult show = runCitywall("materials show " + quoted(folder.string()) + " bricks", scratch);
    ASSERT_EQ(show.exitCode, 0) << show.output;
    EXPECT_NE(show.output.find("Bricks008_Color.jpg (" + std::to_string(photo.width) + " x " + std::to_string(photo.height) + " px)"),
              std::string::npos)
        << show.output;
    previewAndExpectContactSheet(folder.string(), materials::loadMaterialLibrary(folder), scratch, "cc0", 128);
}

TEST(MaterialsCommand, StylePreviewRendersOneDistinctTexturedBuildingPerStyle) {
    CW_REQUIRE_DISPLAY();
    const fs::path scratch = scratchDirectory("MaterialsCommand.Styles");
    const RunResult result = runCitywall("materials preview builtin --out " + quoted((scratch / "out").string()) +
                                             " --frame-size 160x200 --texture-size 128",
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    ASSERT_TRUE(fs::exists(scratch / "out/contact-sheet.png"));
    const render::Image styles = render::readImage(scratch / "out/styles.png");
    const std::string previewPart = result.output.substr(result.output.find("style preview"));
    const auto tiles = placedTiles(previewPart);
    const materials::MaterialLibrary library = materials::builtInMaterialLibrary();
    ASSERT_EQ(tiles.size(), library.styles.size()) << result.output;
    // The middle of each frame, where its building stands (the same place in every frame: same
    // footprint, same view): textured, not flat, and unlike every other style's pixel by pixel.
    constexpr int kLeft = 50, kTop = 60, kWidth = 60, kHeight = 80;
    const auto region = [&](const std::string& style) {
        const auto [x, y] = tiles.at(style);
        std::vector<double> values;
        for (int j = y + kTop; j < y + kTop + kHeight; ++j) {
            for (int i = x + kLeft; i < x + kLeft + kWidth; ++i) {
                for (int c = 0; c < 3; ++c) values.push_back(styles.row(j)[styles.channels * i + c]);
            }
        }
        return values;
    };
    std::vector<std::vector<double>> regions;
    for (const materials::Style& style : library.styles) {
        SCOPED_TRACE(style.name);
        ASSERT_EQ(tiles.count(style.name), 1u);
        const std::vector<double> values = region(style.name);
        double mean = 0.0, variance = 0.0;
        for (const double v : values) mean += v / static_cast<double>(values.size());
        for (const double v : values) variance += (v - mean) * (v - mean) / static_cast<double>(values.size());
        EXPECT_GT(std::sqrt(variance), 8.0) << "a flat frame: no textured building";
        regions.push_back(values);
    }
    for (std::size_t a = 0; a < regions.size(); ++a) {
        for (std::size_t b = a + 1; b < regions.size(); ++b) {
            double difference = 0.0;
            for (std::size_t k = 0; k < regions[a].size(); ++k) difference += std::abs(regions[a][k] - regions[b][k]);
            difference /= static_cast<double>(regions[a].size());
            // Two frames of one style would differ by 0 (the renderer is deterministic); the built-in
            // plaster and wooden styles share window kinds and roofs on pale walls: 6.3 apart, the
            // others 56 to 62 (160x200 frames, llvmpipe).
            EXPECT_GT(difference, 3.0) << library.styles[a].name << " and " << library.styles[b].name << " look alike";
        }
    }
    // The brick style's building is the red one: its wall material reached it.
    const auto redness = [&](const std::string& style) {
        const Colour mean = meanColour(styles, tiles.at(style).first + kLeft, tiles.at(style).second + kTop, kWidth, kHeight);
        return mean[0] - mean[2];
    };
    for (const char* other : {"plaster", "modern", "wooden"}) EXPECT_GT(redness("brick"), redness(other) + 20.0) << other;
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

// The CC0 photos on two buildings: each wall shows its own material.
TEST(MaterialsCommand, StylePreviewOfTheSharedCc0Textures) {
    CW_REQUIRE_DISPLAY();
    CW_REQUIRE_TEST_DATA(textures, "textures/Plaster002/Plaster002_Color.jpg");
    const fs::path scratch = scratchDirectory("MaterialsCommand.RealStyles");
    const fs::path folder = cc0Library(testDataRoot() / "textures", scratch);
    const RunResult result = runCitywall("materials preview " + quoted(folder.string()) + " --render " +
                                             quoted((scratch / "styles.png").string()) + " --frame-size 160x200 --texture-size 256",
                                         scratch);
    ASSERT_EQ(result.exitCode, 0) << result.output;
    EXPECT_FALSE(fs::exists(scratch / "contact-sheet.png"));
    const render::Image styles = render::readImage(scratch / "styles.png");
    const auto tiles = placedTiles(result.output);
    ASSERT_EQ(tiles.size(), 2u) << result.output;
    const auto wallColour = [&](const std::string& style) {
        const auto [x, y] = tiles.at(style);
        return meanColour(styles, x + 50, y + 90, 60, 50);
    };
    const Colour brick = wallColour("brick town"), plaster = wallColour("plaster town");
    // Bricks008 is grey stone, Plaster002 a light plaster here tinted warm (1, 0.9, 0.7): lit alike,
    // the plaster wall is the lighter and the warmer (measured: 159,157,148 against 212,205,187).
    const auto brightness = [](const Colour& c) { return (c[0] + c[1] + c[2]) / 3.0; };
    const std::string seen = "brick " + std::to_string(brick[0]) + "," + std::to_string(brick[1]) + "," + std::to_string(brick[2]) +
                             "; plaster " + std::to_string(plaster[0]) + "," + std::to_string(plaster[1]) + "," + std::to_string(plaster[2]);
    EXPECT_GT(brightness(plaster), brightness(brick) + 30.0) << seen;
    EXPECT_GT(plaster[0] - plaster[2], brick[0] - brick[2] + 10.0) << seen;
}

}  // namespace
}  // namespace cw::test
