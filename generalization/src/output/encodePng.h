#pragma once
// PNG encoding of RGBA8 pixels for the files we embed (glTF textures).

#include <cstdint>
#include <vector>

#include <cw/materials/Image.h>

namespace cw::generalization {

/// `image` as a PNG of its first `channels` (3: RGB, alpha dropped; 4: RGBA) channels.
/// \throws cw::Error when the encoder fails (it only does on allocation failure).
std::vector<std::uint8_t> encodePng(const materials::Image& image, int channels);

}  // namespace cw::generalization
