#pragma once
/// \file
/// A photo as 8-bit sRGB RGBA pixels: what `citywall texture pick` shows and proposes a facade
/// quad on. Pixel coordinates throughout have pixel centres at integers and the origin at the
/// centre of the top-left pixel (TextureGraph.h's corners_px convention).

#include <cstdint>
#include <filesystem>
#include <vector>

namespace cw::textures {

struct PhotoPixels {
    int width_px = 0;
    int height_px = 0;
    std::vector<std::uint8_t> rgba;  ///< rows top first, 4 bytes a pixel, straight alpha
};

/// Decodes an image file as the graph's `load` does (a JPEG turned upright by its EXIF
/// orientation), so corners picked on it are corners of the node's input.
/// \throws cw::Error naming the file.
PhotoPixels loadPhoto(const std::filesystem::path& file);

}  // namespace cw::textures
