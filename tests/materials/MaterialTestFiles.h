#pragma once
// Writing the small inputs the material tests read: text files and PNGs (with OpenImageIO).

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

namespace cw::materials::test {

inline void writeText(const std::filesystem::path& path, std::string_view text) {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << path;
}

/// A `width` x `height` image of `channels` channels whose every byte is `value` + the pixel's column.
inline void writePng(const std::filesystem::path& path, int width, int height, int channels, std::uint8_t value) {
    std::filesystem::create_directories(path.parent_path());
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * channels);
    for (std::size_t i = 0; i < pixels.size(); ++i)
        pixels[i] = static_cast<std::uint8_t>(value + (i / static_cast<std::size_t>(channels)) % static_cast<std::size_t>(width));
    auto output = OIIO::ImageOutput::create(path.string());
    ASSERT_TRUE(output) << path;
    ASSERT_TRUE(output->open(path.string(), OIIO::ImageSpec(width, height, channels, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(output->write_image(OIIO::TypeDesc::UINT8, pixels.data()));
    ASSERT_TRUE(output->close());
}

}  // namespace cw::materials::test
