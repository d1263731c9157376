// `citywall texture run` as a user runs it: a CC0 texture as the "photo", rectified, graded and
// written into a material library that `preprocess --materials` then bakes into a city.

#include <gtest/gtest.h>

#include "CitywallRunner.h"
#include "TestData.h"

namespace cw::test {
namespace {

TEST(TextureCommand, APhotoBecomesALibraryThePreprocessorBakes) {
    CW_REQUIRE_TEST_DATA(photo, "textures/Bricks008/Bricks008_Color.jpg");
    const fs::path scratch = scratchDirectory("TextureCommand");
    std::ofstream(scratch / "graph.json") << R"({"nodes": [
        {"id": "photo", "op": "load", "file": ")" << photo.string() << R"("},
        {"id": "front", "op": "rectify", "input": "photo", "corners_px": [[40, 30], [470, 20], [480, 490], [30, 500]],
         "size_m": [4, 4], "px_per_m": 64},
        {"id": "graded", "op": "colour", "input": "front", "contrast": 1.1},
        {"id": "wall", "op": "material", "input": "graded", "library": "lib", "name": "photo_bricks", "category": "wall",
         "size_m": [4, 4]}]})";
    const RunResult first = runCitywall("texture run " + quoted((scratch / "graph.json").string()), scratch);
    ASSERT_EQ(first.exitCode, 0) << first.output;
    EXPECT_NE(first.output.find("wrote "), std::string::npos) << first.output;
    EXPECT_TRUE(fs::exists(scratch / "lib" / "photo_bricks.png"));
    const RunResult again = runCitywall("texture run " + quoted((scratch / "graph.json").string()), scratch);
    ASSERT_EQ(again.exitCode, 0) << again.output;
    EXPECT_NE(again.output.find("every output is up to date"), std::string::npos) << again.output;

    const RunResult baked = runCitywall("preprocess synthetic:tiny -q -o " + quoted((scratch / "city.cwscene").string()) +
                                            " --materials " + quoted((scratch / "lib").string()) + " --report " +
                                            quoted((scratch / "report.json").string()),
                                        scratch);
    ASSERT_EQ(baked.exitCode, 0) << baked.output;
    EXPECT_EQ(readJson(scratch / "report.json")["materials"]["count"].get<int>(), 1);
    EXPECT_TRUE(leftoverTemporaries(scratch).empty());
}

TEST(TextureCommand, ABadGraphIsOneLineAndWritesNothing) {
    const fs::path scratch = scratchDirectory("TextureCommand.Bad");
    std::ofstream(scratch / "graph.json") << R"({"nodes": [{"id": "a", "op": "load", "file": "none.jpg"},
        {"id": "s", "op": "save", "input": "a", "file": "out.png"}, {"id": "t", "op": "save", "input": "b", "file": "x.png"}]})";
    const RunResult result = runCitywall("texture run " + quoted((scratch / "graph.json").string()), scratch);
    EXPECT_EQ(result.exitCode, 1);
    EXPECT_NE(result.output.find("node 't' (save): input 'b' is no node of the graph"), std::string::npos) << result.output;
    EXPECT_EQ(std::count(result.output.begin(), result.output.end(), '\n'), 1) << result.output;
    EXPECT_FALSE(fs::exists(scratch / "out.png"));
}

}  // namespace
}  // namespace cw::test
