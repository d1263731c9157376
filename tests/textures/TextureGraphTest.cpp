// The texture graph's file checks, caching and outputs, on small images made here.
#include <cw/textures/TextureGraph.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cw/materials/MaterialLibrary.h>

#include "TestData.h"
#include "ThrownError.h"

namespace {

namespace fs = std::filesystem;
using cw::textures::runTextureGraph;
using cw::textures::TextureGraphRun;
using cw::test::thrownMessage;

void writeText(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// A 200 x 100 photo: a blue-grey gradient with a white rectangle in the middle.
void writePhoto(const fs::path& file) {
    cv::Mat photo(100, 200, CV_8UC3);
    for (int y = 0; y < photo.rows; ++y)
        for (int x = 0; x < photo.cols; ++x) photo.at<cv::Vec3b>(y, x) = cv::Vec3b(200, static_cast<uchar>(x), static_cast<uchar>(y));
    cv::rectangle(photo, cv::Rect(60, 30, 80, 40), cv::Scalar(255, 255, 255), cv::FILLED);
    ASSERT_TRUE(cv::imwrite(file.string(), photo));
}

std::string graphOf(const std::string& nodes) { return R"({"nodes": [)" + nodes + "]}"; }

const std::string kChain = R"({"id": "photo", "op": "load", "file": "photo.png"},
    {"id": "flat", "op": "rectify", "input": "photo", "corners_px": [[60, 30], [139, 30], [139, 69], [60, 69]],
     "size_m": [4.0, 2.0], "px_per_m": 20},
    {"id": "dark", "op": "colour", "input": "flat", "brightness": -0.1},
    {"id": "out", "op": "save", "input": "dark", "file": "out/facade.png"})";

std::size_t cachedCount(const TextureGraphRun& run) {
    std::size_t cached = 0;
    for (const auto& node : run.nodes) cached += node.cached ? 1 : 0;
    return cached;
}

TEST(TextureGraph, RunsAChainAndRecomputesOnlyWhatChanged) {
    const fs::path dir = cw::test::scratchDirectory("TextureGraph.Chain");
    writePhoto(dir / "photo.png");
    writeText(dir / "graph.json", graphOf(kChain));
    const TextureGraphRun first = runTextureGraph(dir / "graph.json");
    ASSERT_EQ(first.nodes.size(), 4u);
    EXPECT_EQ(cachedCount(first), 0u);
    ASSERT_EQ(first.written.size(), 1u);
    const cv::Mat facade = cv::imread((dir / "out" / "facade.png").string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(facade.cols, 80);
    ASSERT_EQ(facade.rows, 40);
    // The white rectangle fills the rectified image, darkened by the brightness step.
    EXPECT_NEAR(cv::mean(facade)[0], 255 * 0.9, 2.0);

    const TextureGraphRun second = runTextureGraph(dir / "graph.json");
    EXPECT_EQ(cachedCount(second), 4u) << "a second run does no work";
    EXPECT_TRUE(second.written.empty());

    // Nor does it read the intermediate results: with them gone from the cache, the outputs
    // (stamped with what they were written from) are still up to date, and nothing is recomputed.
    const auto cachedImages = [&] {
        std::size_t images = 0;
        for (const auto& entry : fs::directory_iterator(dir / ".citywall-texture-cache"))
            images += entry.path().extension() == ".cwraster" ? 1 : 0;
        return images;
    };
    EXPECT_EQ(cachedImages(), 3u);
    for (const auto& entry : fs::directory_iterator(dir / ".citywall-texture-cache"))
        if (entry.path().extension() == ".cwraster") fs::remove(entry.path());
    const TextureGraphRun lazy = runTextureGraph(dir / "graph.json");
    EXPECT_EQ(cachedCount(lazy), 4u);
    EXPECT_TRUE(lazy.written.empty());
    EXPECT_EQ(cachedImages(), 0u) << "nothing was recomputed";
    // The output changed by hand: it is written again, from everything recomputed.
    fs::remove(dir / "out" / "facade.png");
    EXPECT_EQ(runTextureGraph(dir / "graph.json").written.size(), 1u);
    EXPECT_EQ(cachedImages(), 3u);

    // A changed colour step: the load and the rectification come from the cache.
    std::string changed = kChain;
    changed.replace(changed.find("-0.1"), 4, "-0.2");
    writeText(dir / "graph.json", graphOf(changed));
    const TextureGraphRun third = runTextureGraph(dir / "graph.json");
    EXPECT_TRUE(third.nodes[0].cached && third.nodes[1].cached);
    EXPECT_FALSE(third.nodes[2].cached || third.nodes[3].cached);
    EXPECT_EQ(third.written.size(), 1u);

    // A new photo under the same name is a new input.
    cv::Mat black(100, 200, CV_8UC3, cv::Scalar::all(0));
    ASSERT_TRUE(cv::imwrite((dir / "photo.png").string(), black));
    const TextureGraphRun fourth = runTextureGraph(dir / "graph.json");
    EXPECT_EQ(cachedCount(fourth), 0u);
}

TEST(TextureGraph, MalformedGraphsAreOneLineNamingTheNodeAndWriteNothing) {
    const fs::path dir = cw::test::scratchDirectory("TextureGraph.Errors");
    writePhoto(dir / "photo.png");
    const auto errorOf = [&](const std::string& text) {
        writeText(dir / "graph.json", text);
        return thrownMessage([&] { runTextureGraph(dir / "graph.json"); });
    };
    const std::string load = R"({"id": "a", "op": "load", "file": "photo.png"})";
    const std::string save = R"({"id": "s", "op": "save", "input": "a", "file": "x.png"})";
    EXPECT_NE(errorOf("{nodes").find("not JSON"), std::string::npos);
    EXPECT_NE(errorOf(graphOf(load + R"(, {"id": "b", "op": "blur", "input": "a"})")).find("node 'b': unknown op 'blur'"),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(load + ", " + load)).find("node 'a' (load): duplicate id"), std::string::npos);
    EXPECT_NE(errorOf(graphOf(R"({"id": "s", "op": "save", "input": "nothing", "file": "x.png"})"))
                  .find("node 's' (save): input 'nothing' is no node of the graph"),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(R"({"id": "p", "op": "colour", "input": "q"}, {"id": "q", "op": "colour", "input": "p"})"))
                  .find("cycle"),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(load + R"(, {"id": "c", "op": "colour", "input": "a", "gama": 2})"))
                  .find("node 'c' (colour): unknown setting 'gama'"),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(load + R"(, {"id": "r", "op": "rectify", "input": "a", "size_m": [1, 1], "px_per_m": 10})"))
                  .find("node 'r' (rectify): missing \"corners_px\""),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(load + R"(, {"id": "r", "op": "rectify", "input": "a", "corners_px": [[0, 0], [0, 50], [100, 50], [100, 0]],
                                          "size_m": [1, 1], "px_per_m": 10}, )" + R"({"id": "s", "op": "save", "input": "r", "file": "x.png"})"))
                  .find("node 'r' (rectify): corners_px must be a convex quad"),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(R"({"id": "a", "op": "load", "file": "missing.jpg"}, )" + save)).find("missing.jpg"),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(load + R"(, {"id": "s", "op": "save", "input": "a", "file": "x.tga"})")).find("expected a .png or .jpg"),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(load + R"(, {"id": "m", "op": "material", "input": "a", "library": "lib", "name": "n",
                                          "category": "walls", "size_m": [1, 1]})"))
                  .find("node 'm' (material): unknown category 'walls'"),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(load + R"(, {"id": "m", "op": "merge", "inputs": ["a"]})")).find("node 'm' (merge): \"inputs\" must list two or more"),
              std::string::npos);
    EXPECT_NE(errorOf(graphOf(load + R"(, {"id": "c", "op": "crop", "input": "a", "rect_px": [0, 0, 20, 10]},
                                        {"id": "m", "op": "merge", "inputs": ["a", "c"]}, {"id": "s", "op": "save", "input": "m", "file": "x.png"})"))
                  .find("node 'm' (merge): the views differ in size (200x100 and 20x10)"),
              std::string::npos);
    // A failure in the last node: the earlier save is not written either.
    EXPECT_NE(errorOf(graphOf(load + ", " + save + R"(, {"id": "t", "op": "save", "input": "a", "file": "y.bmp"})"))
                  .find("node 't' (save)"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "x.png"));
    for (const auto& entry : fs::directory_iterator(dir))
        EXPECT_TRUE(entry.path().filename() == "photo.png" || entry.path().filename() == "graph.json" ||
                    entry.path().filename() == ".citywall-texture-cache")
            << entry.path();
}

TEST(TextureGraph, MaterialNodesWriteALibraryThePreprocessorReads) {
    const fs::path dir = cw::test::scratchDirectory("TextureGraph.Material");
    writePhoto(dir / "photo.png");
    writeText(dir / "graph.json", graphOf(R"({"id": "a", "op": "load", "file": "photo.png"},
        {"id": "wall", "op": "crop", "input": "a", "rect_px": [0, 0, 50, 50]},
        {"id": "m", "op": "material", "input": "wall", "library": "lib", "name": "gradient", "category": "wall",
         "size_m": [3, 3], "tint": [1, 0.9, 0.8]})"));
    const TextureGraphRun run = runTextureGraph(dir / "graph.json");
    EXPECT_EQ(run.written.size(), 2u) << "the albedo and library.json";
    const cw::materials::MaterialLibrary library = cw::materials::loadMaterialLibrary(dir / "lib");
    ASSERT_EQ(library.materials.size(), 1u);
    EXPECT_EQ(library.materials[0].name, "gradient");
    EXPECT_FLOAT_EQ(library.materials[0].size_m[0], 3.0f);
    EXPECT_FLOAT_EQ(library.materials[0].tint[2], 0.8f);
    ASSERT_EQ(library.styles.size(), 1u);
    EXPECT_EQ(cv::imread((dir / "lib" / "gradient.png").string()).cols, 50);

    // A second material into the same library keeps the first and its style.
    writeText(dir / "graph2.json", graphOf(R"({"id": "a", "op": "load", "file": "photo.png"},
        {"id": "m", "op": "material", "input": "a", "library": "lib", "name": "whole", "category": "roof", "size_m": [4, 2]})"));
    runTextureGraph(dir / "graph2.json");
    const cw::materials::MaterialLibrary updated = cw::materials::loadMaterialLibrary(dir / "lib");
    ASSERT_EQ(updated.materials.size(), 2u);
    EXPECT_TRUE(updated.findMaterial("gradient") && updated.findMaterial("whole"));
    EXPECT_EQ(updated.styles.size(), 1u);
}

}  // namespace
