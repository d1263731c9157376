// stb_image_write from Debian's libstb (the one libtinygltf itself links): OpenImageIO stays private
// to cw::materials, and in-memory PNG is all the glTF export needs.

#include "output/encodePng.h"

#include <cw/core/Error.h>

#include <string>

#include <stb_image_write.h>

namespace cw::generalization {
namespace {

void append(void* context, void* data, int size) {
    auto* bytes = static_cast<std::vector<std::uint8_t>*>(context);
    const auto* begin = static_cast<const std::uint8_t*>(data);
    bytes->insert(bytes->end(), begin, begin + size);
}

}  // namespace

std::vector<std::uint8_t> encodePng(const materials::Image& image, int channels) {
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    if (pixels == 0 || image.rgba.size() != pixels * 4 || (channels != 3 && channels != 4)) {
        throw Error("encodePng", "an image of " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                                     " pixels and " + std::to_string(image.rgba.size()) + " bytes is not RGBA8");
    }
    std::vector<std::uint8_t> packed;
    const std::uint8_t* source = image.rgba.data();
    if (channels == 3) {
        packed.resize(pixels * 3);
        for (std::size_t i = 0; i < pixels; ++i) {
            packed[3 * i] = source[4 * i], packed[3 * i + 1] = source[4 * i + 1], packed[3 * i + 2] = source[4 * i + 2];
        }
        source = packed.data();
    }
    std::vector<std::uint8_t> png;
    const int width = static_cast<int>(image.width), height = static_cast<int>(image.height);
    if (stbi_write_png_to_func(append, &png, width, height, channels, source, width * channels) == 0) {
        throw Error("encodePng", "stb_image_write failed on a " + std::to_string(width) + " x " +
                                     std::to_string(height) + " image");
    }
    return png;
}

}  // namespace cw::generalization
