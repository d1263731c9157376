#include <cw/render/TextImage.h>

#include <algorithm>

#include <gtest/gtest.h>

namespace cw::render {
namespace {

int coveredPixels(const Image& image) {
    int covered = 0;
    for (std::size_t i = 3; i < image.pixels.size(); i += 4) covered += image.pixels[i] > 128;
    return covered;
}

TEST(TextImage, ALineIsItsColourWithCoverageInAlpha) {
    const Image text = rasteriseTextLine("Hello", 20, {200, 10, 30});
    ASSERT_EQ(text.channels, 4);
    EXPECT_GT(text.width, 30);
    EXPECT_GE(text.height, 20);
    EXPECT_GT(coveredPixels(text), 50);
    for (std::size_t i = 0; i < text.pixels.size(); i += 4) {
        ASSERT_EQ(text.pixels[i], 200);
        ASSERT_EQ(text.pixels[i + 2], 30);
    }
    // Deterministic, and longer text is wider until the limit cuts it.
    EXPECT_EQ(rasteriseTextLine("Hello", 20, {200, 10, 30}).pixels, text.pixels);
    EXPECT_GT(rasteriseTextLine("Hello, world", 20, {255, 255, 255}).width, text.width);
    EXPECT_EQ(rasteriseTextLine("Hello, world", 20, {255, 255, 255}, 25).width, 25);
    EXPECT_EQ(rasteriseTextLine("", 20, {255, 255, 255}).width, 1);
}

TEST(TextImage, BlendOverMixesByAlphaAndClipsAtTheEdges) {
    Image target{4, 2, 3, std::vector<std::uint8_t>(4 * 2 * 3, 100)};
    Image overlay{3, 1, 4, {255, 0, 0, 255, 0, 255, 0, 0, 0, 0, 255, 128}};
    blendOver(target, overlay, 2, 1);  // the third pixel falls outside
    EXPECT_EQ((std::vector<std::uint8_t>(target.row(1) + 6, target.row(1) + 12)), (std::vector<std::uint8_t>{255, 0, 0, 100, 100, 100}));
    EXPECT_TRUE(std::all_of(target.row(0), target.row(0) + 12, [](std::uint8_t v) { return v == 100; }));
    blendOver(target, Image{1, 1, 4, {0, 0, 200, 128}}, 0, 0);
    EXPECT_EQ(target.row(0)[2], 150);
    EXPECT_EQ(target.row(0)[0], 50);
}

}  // namespace
}  // namespace cw::render
