// The calibration display must show each pattern pixel for pixel where its screen is: what a
// camera then photographs is compared with the pattern's known corners.

#include <cw/render/ImageWall.h>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include "GlTestContext.h"

namespace cw::render {
namespace {

TEST(ImageWall, ShowsEachImagePixelExactInItsViewport) {
    CW_REQUIRE_GL();
    // A grey gradient (one channel) and an RGB checker, in the two halves of the 64x64 test window.
    Image grey{20, 10, 1, {}};
    for (int y = 0; y < grey.height; ++y)
        for (int x = 0; x < grey.width; ++x) grey.pixels.push_back(static_cast<std::uint8_t>(10 * x + y));
    Image colour{16, 16, 3, {}};
    for (int y = 0; y < colour.height; ++y)
        for (int x = 0; x < colour.width; ++x)
            for (const std::uint8_t c : {std::uint8_t((x + y) % 2 ? 255 : 0), std::uint8_t(x * 16), std::uint8_t(y * 16)})
                colour.pixels.push_back(c);
    const std::vector<Image> images{grey, colour};
    const std::vector<Viewport> viewports{{2, 40, 24, 20}, {34, 4, 16, 16}};
    const ImageWall wall(images, viewports);
    wall.draw();
    glFinish();

    std::vector<std::uint8_t> pixels(64 * 64 * 3);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, 64, 64, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
    const auto at = [&](int x, int y, int c) { return pixels[(static_cast<std::size_t>(y) * 64 + x) * 3 + c]; };
    // Image rows are top first, GL rows bottom up: image row r is at window row y0 + height - 1 - r.
    for (int r = 0; r < grey.height; ++r)
        for (int x = 0; x < grey.width; ++x)
            for (int c = 0; c < 3; ++c) ASSERT_EQ(at(2 + x, 40 + grey.height - 1 - r, c), 10 * x + r) << x << "," << r;
    for (int r = 0; r < colour.height; ++r)
        for (int x = 0; x < colour.width; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(at(34 + x, 4 + colour.height - 1 - r, c), colour.pixels[(static_cast<std::size_t>(r) * 16 + x) * 3 + c]);
    EXPECT_EQ(at(30, 30, 0), 0) << "black between the screens";
    EXPECT_EQ(at(2 + 21, 45, 1), 0) << "a smaller image leaves the rest of its viewport black";
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

}  // namespace
}  // namespace cw::render
