#include <cw/materials/MaterialMaps.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cw/core/Error.h>

#include "detail/Patterns.h"

namespace cw::materials {
namespace {

// Any open image to RGBA8 at its own size: grey is repeated into RGB, a missing alpha is opaque.
Image decodeOpened(OIIO::ImageInput& input, const std::string& name) {
    const OIIO::ImageSpec& spec = input.spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw Error(name, "image has no pixels");
    OIIO::ImageSpec source(spec.width, spec.height, spec.nchannels, OIIO::TypeDesc::UINT8);
    OIIO::ImageBuf decoded(source);
    if (!input.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, decoded.localpixels()))
        throw Error(name, "cannot decode image (" + input.geterror() + ")");
    const int n = spec.nchannels;
    const int order1[] = {0, 0, 0, -1}, order2[] = {0, 0, 0, 1}, order3[] = {0, 1, 2, -1}, order4[] = {0, 1, 2, 3};
    const int* order = n == 1 ? order1 : n == 2 ? order2 : n == 3 ? order3 : order4;
    const float values[] = {0.0f, 0.0f, 0.0f, 1.0f};
    OIIO::ImageBuf rgba;
    // One thread each: bakeTextures already loads maps on both cores.
    if (!OIIO::ImageBufAlgo::channels(rgba, decoded, 4, OIIO::cspan<int>(order, 4), OIIO::cspan<float>(values, 4), {}, false, 1))
        throw Error(name, "cannot convert image to RGBA (" + rgba.geterror() + ")");
    Image image;
    image.width = static_cast<std::uint32_t>(spec.width);
    image.height = static_cast<std::uint32_t>(spec.height);
    image.rgba.resize(static_cast<std::size_t>(image.width) * image.height * 4);
    if (!rgba.get_pixels(OIIO::ROI(0, spec.width, 0, spec.height, 0, 1, 0, 4), OIIO::TypeDesc::UINT8, image.rgba.data()))
        throw Error(name, "cannot read decoded pixels (" + rgba.geterror() + ")");
    return image;
}

}  // namespace

Image loadMap(const std::string& map, std::uint32_t size) {
    if (size == 0) throw Error(map, "map size must be at least 1 pixel");
    if (map.starts_with("builtin:")) {
        const auto builtIn = detail::parseBuiltInMap(map);
        if (!builtIn) throw Error(map, "no such built-in map");
        detail::PatternMaps maps = detail::generatePattern(*builtIn->pattern, size);
        switch (builtIn->kind) {
            case detail::MapKind::Albedo: return std::move(maps.albedo);
            case detail::MapKind::Normal: return std::move(maps.normal);
            case detail::MapKind::Orm: return std::move(maps.orm);
        }
    }
    return resizeImage(readImage(map), size, map);
}

Image readImage(const std::string& path) {
    auto input = OIIO::ImageInput::open(path);
    if (!input) throw Error(path, "cannot read image (" + OIIO::geterror() + ")");
    return decodeOpened(*input, path);
}

Image decodeImage(std::span<const std::uint8_t> encoded, const std::string& formatHint, const std::string& name) {
    // OpenImageIO picks the reader by the name's extension, and reads the bytes through the proxy.
    OIIO::Filesystem::IOMemReader memory(encoded.data(), encoded.size());
    auto input = OIIO::ImageInput::open("embedded." + (formatHint.empty() ? std::string("png") : formatHint), nullptr, &memory);
    if (!input) throw Error(name, "cannot decode embedded image (" + OIIO::geterror() + ")");
    return decodeOpened(*input, name);
}

Image resizeImage(const Image& image, std::uint32_t size, const std::string& name) {
    if (size == 0) throw Error(name, "map size must be at least 1 pixel");
    if (image.width == 0 || image.height == 0 || image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
        throw Error(name, "image has no pixels");
    if (image.width == size && image.height == size) return image;
    const OIIO::ImageSpec spec(static_cast<int>(image.width), static_cast<int>(image.height), 4, OIIO::TypeDesc::UINT8);
    const OIIO::ImageBuf source(spec, const_cast<std::uint8_t*>(image.rgba.data()));   // read only
    const int target = static_cast<int>(size);
    OIIO::ImageBuf resized(OIIO::ImageSpec(target, target, 4, OIIO::TypeDesc::UINT8));
    if (!OIIO::ImageBufAlgo::resize(resized, source, "", 0.0f, {}, 1))
        throw Error(name, "cannot resize image (" + resized.geterror() + ")");
    Image result;
    result.width = result.height = size;
    result.rgba.resize(static_cast<std::size_t>(size) * size * 4);
    if (!resized.get_pixels(OIIO::ROI(0, target, 0, target, 0, 1, 0, 4), OIIO::TypeDesc::UINT8, result.rgba.data()))
        throw Error(name, "cannot read resized pixels (" + resized.geterror() + ")");
    return result;
}

}  // namespace cw::materials
