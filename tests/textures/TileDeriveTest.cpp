// The `tile` and `derive` ops: a crop of a CC0 brick wall made seamless, and normal and ORM maps
// derived from an albedo against the sign conventions and against the wall's own normal map.
#include <cw/textures/TextureGraph.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cw/materials/MaterialLibrary.h>

#include "ImageMeasures.h"
#include "TestData.h"
#include "ThrownError.h"

namespace {

namespace fs = std::filesystem;
using cw::textures::runTextureGraph;

void writeText(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }
std::string graphOf(const std::string& nodes) { return R"({"nodes": [)" + nodes + "]}"; }

// The mean absolute step between neighbouring columns across the wrap (last to first), and the
// mean of the steps inside the image.
struct Steps {
    double wrap = 0.0, inside = 0.0;
};
Steps columnSteps(const cv::Mat& image) {
    cv::Mat wide;
    image.convertTo(wide, CV_32F);
    const auto meanStep = [&](int a, int b) {
        cv::Mat d;
        cv::absdiff(wide.col(a), wide.col(b), d);
        const cv::Scalar m = cv::mean(d);
        return (m[0] + m[1] + m[2]) / 3.0;
    };
    Steps steps;
    steps.wrap = meanStep(image.cols - 1, 0);
    for (int x = 0; x + 1 < image.cols; ++x) steps.inside += meanStep(x, x + 1);
    steps.inside /= image.cols - 1;
    return steps;
}

TEST(Tile, ACropOfABrickWallRepeatsWithoutASeam) {
    CW_REQUIRE_TEST_DATA(source, "textures/Bricks008/Bricks008_Color.jpg");
    const fs::path dir = cw::test::scratchDirectory("Tile.Bricks");
    cv::Mat bricks = cv::imread(source.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(bricks.empty());
    cv::resize(bricks, bricks, cv::Size(512, 512), 0, 0, cv::INTER_AREA);  // 2 x 2 m at 256 px/m
    ASSERT_TRUE(cv::imwrite((dir / "bricks.png").string(), bricks));
    // A crop that is no whole number of brick courses in either direction.
    const cv::Rect cut(37, 59, 300, 260);
    writeText(dir / "graph.json", graphOf(R"({"id": "a", "op": "load", "file": "bricks.png"},
        {"id": "c", "op": "crop", "input": "a", "rect_px": [37, 59, 300, 260]},
        {"id": "t", "op": "tile", "input": "c", "overlap_px": 40},
        {"id": "s", "op": "save", "input": "t", "file": "tiled.png"})"));
    runTextureGraph(dir / "graph.json");
    const cv::Mat tiled = cv::imread((dir / "tiled.png").string(), cv::IMREAD_COLOR);
    ASSERT_EQ(tiled.size(), cv::Size(260, 220)) << "smaller by the overlap";

    const cv::Mat crop = bricks(cut);
    cv::Mat cropRows, tiledRows;
    cv::transpose(crop, cropRows);
    cv::transpose(tiled, tiledRows);
    for (const auto& [before, after, axis] : {std::tuple{crop, tiled, "columns"}, std::tuple{cropRows, tiledRows, "rows"}}) {
        const Steps raw = columnSteps(before), seamless = columnSteps(after);
        std::printf("%s: wrap step %.1f -> %.1f (inside %.1f)\n", axis, raw.wrap, seamless.wrap, seamless.inside);
        EXPECT_GT(raw.wrap, 2.0 * raw.inside) << axis << ": the crop itself must show a seam, or this proves nothing";
        EXPECT_LT(seamless.wrap, 1.5 * seamless.inside) << axis;
    }
    // Beyond the overlap every pixel is the photo's own.
    const cv::Rect untouched(40, 40, 220, 180);
    EXPECT_GT(cw::test::psnr(tiled(untouched), crop(untouched)), 45.0);
}

// A mid-grey wall with a brighter (raised) horizontal and vertical band.
cv::Mat bandedWall() {
    cv::Mat wall(200, 200, CV_8UC3, cv::Scalar::all(110));
    cv::rectangle(wall, cv::Rect(0, 80, 200, 40), cv::Scalar::all(200), cv::FILLED);
    cv::rectangle(wall, cv::Rect(140, 0, 30, 200), cv::Scalar::all(200), cv::FILLED);
    return wall;
}

TEST(Derive, NormalsLeanAwayFromBrighterReliefInOpenGlConvention) {
    const fs::path dir = cw::test::scratchDirectory("Derive.Signs");
    ASSERT_TRUE(cv::imwrite((dir / "wall.png").string(), bandedWall()));
    writeText(dir / "graph.json", graphOf(R"({"id": "a", "op": "load", "file": "wall.png"},
        {"id": "n", "op": "derive", "input": "a", "map": "normal", "px_per_m": 100, "feature_m": 0.5},
        {"id": "o", "op": "derive", "input": "a", "map": "orm", "px_per_m": 100, "feature_m": 0.5},
        {"id": "sn", "op": "save", "input": "n", "file": "normal.png"},
        {"id": "so", "op": "save", "input": "o", "file": "orm.png"})"));
    runTextureGraph(dir / "graph.json");
    cv::Mat normal = cv::imread((dir / "normal.png").string(), cv::IMREAD_COLOR);
    cv::cvtColor(normal, normal, cv::COLOR_BGR2RGB);
    const auto at = [&](int x, int y) { return normal.at<cv::Vec3b>(y, x); };
    // The horizontal band's upper edge rises downwards: the surface there faces up (+Y, green high).
    EXPECT_GT(at(50, 80)[1], 150);
    EXPECT_LT(at(50, 119)[1], 105) << "its lower edge faces down";
    EXPECT_LT(at(140, 40)[0], 105) << "the vertical band's left edge faces left (-X, red low)";
    EXPECT_GT(at(169, 40)[0], 150) << "its right edge faces right";
    EXPECT_NEAR(at(60, 30)[0], 128, 3) << "flat away from the edges";
    EXPECT_NEAR(at(60, 30)[1], 128, 3);

    cv::Mat orm = cv::imread((dir / "orm.png").string(), cv::IMREAD_COLOR);
    cv::cvtColor(orm, orm, cv::COLOR_BGR2RGB);
    EXPECT_LT(orm.at<cv::Vec3b>(70, 60)[0], orm.at<cv::Vec3b>(100, 60)[0]) << "the wall beside the raised band is more occluded";
    EXPECT_EQ(orm.at<cv::Vec3b>(100, 60)[2], 0) << "no metal";
}

// Pearson's correlation of one channel of two images.
double correlation(const cv::Mat& a, const cv::Mat& b, int channel) {
    cv::Mat x, y;
    cv::extractChannel(a, x, channel);
    cv::extractChannel(b, y, channel);
    x.convertTo(x, CV_64F);
    y.convertTo(y, CV_64F);
    cv::Scalar meanX, devX, meanY, devY;
    cv::meanStdDev(x, meanX, devX);
    cv::meanStdDev(y, meanY, devY);
    return cv::mean((x - meanX[0]).mul(y - meanY[0]))[0] / (devX[0] * devY[0]);
}

TEST(Derive, ABrickWallsNormalsFollowItsOwnNormalMap) {
    CW_REQUIRE_TEST_DATA(albedoFile, "textures/Bricks008/Bricks008_Color.jpg");
    CW_REQUIRE_TEST_DATA(normalFile, "textures/Bricks008/Bricks008_Normal.jpg");
    const fs::path dir = cw::test::scratchDirectory("Derive.Bricks");
    cv::Mat albedo = cv::imread(albedoFile.string(), cv::IMREAD_COLOR), truth = cv::imread(normalFile.string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(albedo.empty() || truth.empty());
    cv::resize(albedo, albedo, cv::Size(512, 512), 0, 0, cv::INTER_AREA);
    cv::resize(truth, truth, cv::Size(512, 512), 0, 0, cv::INTER_AREA);
    ASSERT_TRUE(cv::imwrite((dir / "bricks.png").string(), albedo));
    writeText(dir / "graph.json", graphOf(R"({"id": "a", "op": "load", "file": "bricks.png"},
        {"id": "n", "op": "derive", "input": "a", "map": "normal", "px_per_m": 256, "feature_m": 0.3},
        {"id": "s", "op": "save", "input": "n", "file": "normal.png"})"));
    runTextureGraph(dir / "graph.json");
    const cv::Mat derived = cv::imread((dir / "normal.png").string(), cv::IMREAD_COLOR);
    // BGR: channel 2 is X (red), 1 is Y (green).
    const double x = correlation(derived, truth, 2), y = correlation(derived, truth, 1);
    std::printf("derived against Bricks008's normal map: correlation x %.2f, y %.2f\n", x, y);
    EXPECT_GT(x, 0.3);
    EXPECT_GT(y, 0.3);
}

TEST(Derive, AMaterialTakesItsDerivedMapsAndItsSizeFromTheRectifiedImage) {
    const fs::path dir = cw::test::scratchDirectory("Derive.Material");
    ASSERT_TRUE(cv::imwrite((dir / "wall.png").string(), bandedWall()));
    // The wall rectified, tiled and given derived maps; `maps` wires them into the material.
    const auto graphWith = [](const std::string& maps) {
        return graphOf(R"({"id": "a", "op": "load", "file": "wall.png"},
            {"id": "r", "op": "rectify", "input": "a", "corners_px": [[0, 0], [199, 0], [199, 199], [0, 199]],
             "size_m": [4, 4], "px_per_m": 40},
            {"id": "t", "op": "tile", "input": "r", "overlap_m": 0.5},
            {"id": "n", "op": "derive", "input": "t", "map": "normal"},
            {"id": "o", "op": "derive", "input": "t", "map": "orm"},
            {"id": "m", "op": "material", "input": "t", )" + maps + R"(, "library": "lib", "name": "banded", "category": "wall"})");
    };
    writeText(dir / "graph.json", graphWith(R"("normal": "n", "orm": "o")"));
    const cw::textures::TextureGraphRun first = runTextureGraph(dir / "graph.json");
    EXPECT_EQ(first.written.size(), 4u) << "albedo, normal, ORM and library.json";
    const cw::materials::MaterialLibrary library = cw::materials::loadMaterialLibrary(dir / "lib");
    ASSERT_EQ(library.materials.size(), 1u);
    const cw::materials::Material& banded = library.materials[0];
    EXPECT_EQ(fs::path(banded.normal).filename(), "banded_normal.png");
    EXPECT_EQ(fs::path(banded.orm).filename(), "banded_orm.png");
    EXPECT_FLOAT_EQ(banded.size_m[0], 3.5f) << "160 - 20 px at 40 px/m";
    EXPECT_FLOAT_EQ(banded.size_m[1], 3.5f);

    const cw::textures::TextureGraphRun again = runTextureGraph(dir / "graph.json");
    EXPECT_TRUE(again.written.empty()) << "nothing changed";

    // Swapping the maps is a change, though the same nodes are named.
    writeText(dir / "graph.json", graphWith(R"("normal": "o", "orm": "n")"));
    EXPECT_EQ(runTextureGraph(dir / "graph.json").written.size(), 2u) << "the normal and ORM files";
}

TEST(Derive, BadSettingsAreOneLineNamingTheNode) {
    const fs::path dir = cw::test::scratchDirectory("Derive.Errors");
    ASSERT_TRUE(cv::imwrite((dir / "wall.png").string(), bandedWall()));
    const auto messageOf = [&](const std::string& node) {
        // Saved, or nothing would need the node at all.
        writeText(dir / "graph.json", graphOf(R"({"id": "a", "op": "load", "file": "wall.png"},)" + node +
                                              R"(, {"id": "out", "op": "save", "input": ")" + nlohmann::json::parse(node)["id"].get<std::string>() +
                                              R"(", "file": "out.png"})"));
        return cw::test::thrownMessage([&] { runTextureGraph(dir / "graph.json"); });
    };
    EXPECT_NE(messageOf(R"({"id": "n", "op": "derive", "input": "a", "map": "bump", "px_per_m": 10})").find("node 'n' (derive): map must be"),
              std::string::npos);
    EXPECT_NE(messageOf(R"({"id": "n", "op": "derive", "input": "a", "map": "normal"})").find("node 'n' (derive): needs px_per_m"),
              std::string::npos);
    EXPECT_NE(messageOf(R"({"id": "t", "op": "tile", "input": "a", "overlap_px": 100})").find("node 't' (tile): overlap of 100 px"),
              std::string::npos);
    writeText(dir / "graph.json", graphOf(R"({"id": "a", "op": "load", "file": "wall.png"},
        {"id": "m", "op": "material", "input": "a", "normal": "zz", "library": "l", "name": "x", "category": "wall"})"));
    EXPECT_NE(cw::test::thrownMessage([&] { runTextureGraph(dir / "graph.json"); }).find("node 'm' (material): input 'zz' is no node"),
              std::string::npos);
    writeText(dir / "graph.json", graphOf(R"({"id": "a", "op": "load", "file": "wall.png"},
        {"id": "m", "op": "material", "input": "a", "library": "l", "name": "x", "category": "wall"})"));
    EXPECT_NE(cw::test::thrownMessage([&] { runTextureGraph(dir / "graph.json"); })
                  .find("node 'm' (material): needs size_m for an image that is not rectified"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "l")) << "nothing written";
}

}  // namespace
