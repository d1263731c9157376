#include <epoxy/gl.h>

#include <cw/render/GlWindow.h>
#include <cw/render/ImageFile.h>
#include <cw/shaders/ShaderLibrary.h>

#include <gtest/gtest.h>

#include "GlTestContext.h"
#include "ThrownError.h"

TEST(GlContext, IsOpenGl45Core) {
    CW_REQUIRE_GL();
    std::string error;
    const cw::render::GlWindow* window = cw::test::glTestWindow(error);
    EXPECT_NE(window->glVersion().find("4."), std::string::npos) << window->glVersion();
    EXPECT_FALSE(window->glRenderer().empty());
}

// Mesa (llvmpipe under Xvfb) offers no GLX_NV_swap_group: joining says so and the window swaps on.
TEST(GlContext, JoiningASwapGroupWithoutTheExtensionSaysNoAndChangesNothing) {
    CW_REQUIRE_GL();
    std::string error;
    cw::render::GlWindow* window = cw::test::glTestWindow(error);
    if (window->glRenderer().find("llvmpipe") == std::string::npos) GTEST_SKIP() << "not Mesa's llvmpipe: " << window->glRenderer();
    EXPECT_FALSE(window->joinSwapGroup());
    EXPECT_FALSE(window->joinSwapGroup()) << "asking twice is no different";
    window->swapBuffers();
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST(ImageFile, WritesAtomicallyAndReadsBack) {
    const auto dir = cw::test::scratchDirectory("image_file");
    cw::render::Image image;
    image.width = 3;
    image.height = 2;
    image.channels = 3;
    for (int i = 0; i < 18; ++i) image.pixels.push_back(static_cast<std::uint8_t>(i * 14));
    cw::render::writeImage(dir / "a.png", image);
    EXPECT_EQ(cw::render::readImage(dir / "a.png").pixels, image.pixels);
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1)
        << "no temporary file left behind";
    const std::string error =
        cw::test::thrownMessage([&] { cw::render::writeImage(dir / "missing-dir" / "b.png", image); });
    EXPECT_NE(error.find("b.png"), std::string::npos) << error;
    const std::string unreadable = cw::test::thrownMessage([&] { cw::render::readImage(dir / "none.png"); });
    EXPECT_NE(unreadable.find("none.png"), std::string::npos) << unreadable;
}

TEST(ImageFile, ComparesAndCountsPixelsAboveTheThreshold) {
    cw::render::Image a;
    a.width = 2;
    a.height = 1;
    a.channels = 3;
    a.pixels = {10, 10, 10, 200, 200, 200};
    cw::render::Image b = a;
    b.pixels[3] = 100;
    const auto diff = cw::render::compareImages(a, b, 8);
    ASSERT_TRUE(diff);
    EXPECT_EQ(diff->maxAbsolute, 100);
    EXPECT_DOUBLE_EQ(diff->fractionAbove, 0.5);
    EXPECT_EQ(diff->diff.pixels[3], 255);
    b.width = 1;
    EXPECT_FALSE(cw::render::compareImages(a, b, 8));
}
