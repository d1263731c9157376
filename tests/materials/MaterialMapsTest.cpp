#include <cw/materials/MaterialMaps.h>

#include <fstream>
#include <iterator>
#include <vector>

#include <gtest/gtest.h>

#include "MaterialTestFiles.h"
#include "TestData.h"
#include "ThrownError.h"

namespace cw::materials {
namespace {

using cw::test::thrownMessage;

TEST(MaterialMaps, ExpandsAnyChannelCountToRgba) {
    const auto folder = cw::test::scratchDirectory("MaterialMaps");
    test::writePng(folder / "grey.png", 16, 16, 1, 10);
    test::writePng(folder / "grey_alpha.png", 16, 16, 2, 10);
    test::writePng(folder / "rgb.png", 16, 16, 3, 10);
    test::writePng(folder / "rgba.png", 16, 16, 4, 10);
    const Image grey = loadMap((folder / "grey.png").string(), 16);
    ASSERT_EQ(grey.rgba.size(), 16u * 16u * 4u);
    EXPECT_EQ(grey.rgba[5 * 4 + 0], 15);   // column 5
    EXPECT_EQ(grey.rgba[5 * 4 + 1], 15);
    EXPECT_EQ(grey.rgba[5 * 4 + 2], 15);
    EXPECT_EQ(grey.rgba[5 * 4 + 3], 255);
    const Image greyAlpha = loadMap((folder / "grey_alpha.png").string(), 16);
    EXPECT_EQ(greyAlpha.rgba[5 * 4 + 2], 15);
    EXPECT_EQ(greyAlpha.rgba[5 * 4 + 3], 15);
    EXPECT_EQ(loadMap((folder / "rgb.png").string(), 16).rgba[5 * 4 + 3], 255);
    EXPECT_EQ(loadMap((folder / "rgba.png").string(), 16).rgba[5 * 4 + 3], 15);
}

TEST(MaterialMaps, ResizesToTheRequestedSize) {
    const auto folder = cw::test::scratchDirectory("MaterialMapsResize");
    test::writePng(folder / "wide.png", 40, 10, 3, 0);
    const Image image = loadMap((folder / "wide.png").string(), 32);
    EXPECT_EQ(image.width, 32u);
    EXPECT_EQ(image.height, 32u);
    ASSERT_EQ(image.rgba.size(), 32u * 32u * 4u);
    EXPECT_LT(image.rgba[0], image.rgba[31 * 4]);   // the ramp from left to right survives
}

TEST(MaterialMaps, FailuresNameTheMap) {
    const std::string missing = (cw::test::scratchDirectory("MaterialMapsMissing") / "none.png").string();
    EXPECT_TRUE(thrownMessage([&] { loadMap(missing, 16); }).starts_with(missing + ": cannot read image"));
    EXPECT_EQ(thrownMessage([] { loadMap("builtin:marble", 16); }), "builtin:marble: no such built-in map");
    EXPECT_EQ(thrownMessage([] { loadMap("builtin:brick_x", 16); }), "builtin:brick_x: no such built-in map");
}

TEST(MaterialMaps, EncodedImagesInMemoryDecodeLikeTheirFiles) {
    // CAD models embed their textures (GLB): the same PNG read from memory and from its file.
    const auto folder = cw::test::scratchDirectory("MaterialMapsDecode");
    test::writePng(folder / "ramp.png", 24, 8, 3, 20);
    std::ifstream in(folder / "ramp.png", std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const Image decoded = decodeImage(bytes, "png", "model.glb#texture0");
    const Image read = readImage((folder / "ramp.png").string());
    EXPECT_EQ(decoded.width, 24u);
    EXPECT_EQ(decoded.height, 8u);
    EXPECT_EQ(decoded.rgba, read.rgba);
    EXPECT_EQ(decoded.rgba[3 * 4], 23);   // column 3, red
    const Image square = resizeImage(decoded, 16, "model.glb#texture0");
    EXPECT_EQ(square.rgba.size(), 16u * 16u * 4u);
    EXPECT_EQ(resizeImage(square, 16, "same").rgba, square.rgba);
    const std::vector<std::uint8_t> garbage{1, 2, 3, 4};
    EXPECT_TRUE(thrownMessage([&] { decodeImage(garbage, "png", "model.glb#texture1"); }).starts_with("model.glb#texture1: "));
    EXPECT_TRUE(thrownMessage([] { resizeImage(Image{}, 16, "empty"); }).starts_with("empty: image has no pixels"));
}

TEST(MaterialMaps, BuiltInMapsHaveTheirKinds) {
    const Image albedo = loadMap("builtin:plaster", 32), normal = loadMap("builtin:plaster_n", 32), orm = loadMap("builtin:plaster_orm", 32);
    EXPECT_NE(albedo.rgba, normal.rgba);
    EXPECT_NE(normal.rgba, orm.rgba);
    EXPECT_GT(normal.rgba[2], 200);   // mostly facing out: blue
    EXPECT_EQ(orm.rgba[2], 0);         // plaster is no metal
}

}  // namespace
}  // namespace cw::materials
