#pragma once
/// \file
/// A plain 8-bit RGBA image, the form every material map takes once loaded.

#include <cstdint>
#include <vector>

namespace cw::materials {

/// RGBA8, rows top to bottom, `width * height * 4` bytes.
struct Image {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
};

}  // namespace cw::materials
