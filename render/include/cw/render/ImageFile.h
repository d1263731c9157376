#pragma once
/// \file
/// 8-bit images written and read through OpenImageIO (PNG for frames and golden images; any
/// format OpenImageIO reads for input), and the comparison the golden-image tests use.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cw::render {

/// Rows top to bottom, channels interleaved (RGB or RGBA), 8 bits each.
struct Image {
    int width = 0;
    int height = 0;
    int channels = 0;
    std::vector<std::uint8_t> pixels;

    std::uint8_t* row(int y) noexcept { return pixels.data() + static_cast<std::size_t>(y) * rowBytes(); }
    const std::uint8_t* row(int y) const noexcept { return pixels.data() + static_cast<std::size_t>(y) * rowBytes(); }
    std::size_t rowBytes() const noexcept { return static_cast<std::size_t>(width) * static_cast<std::size_t>(channels); }
};

/// Writes `image` atomically (a temporary file in the same directory, then rename): a failed or
/// interrupted write leaves no partial file. The format follows the extension. Throws cw::Error
/// naming the file when the image is empty or inconsistent, no writer takes the extension, or the
/// write fails.
void writeImage(const std::filesystem::path& path, const Image& image);

/// Reads an image as 8-bit; throws cw::Error naming the file when it cannot be opened or decoded.
Image readImage(const std::filesystem::path& path);

struct ImageDifference {
    double meanAbsolute = 0.0;        ///< mean over all channels of |a - b|, in 0..255
    double fractionAbove = 0.0;       ///< share of pixels with any channel differing by more than the threshold
    int maxAbsolute = 0;
    Image diff;                       ///< RGB: |a - b| per channel, amplified x4, for humans
};

/// Compares two images of equal size and channel count (std::nullopt otherwise); pixels differing
/// in some channel by more than `threshold` count toward fractionAbove.
std::optional<ImageDifference> compareImages(const Image& a, const Image& b, int threshold);

}  // namespace cw::render
