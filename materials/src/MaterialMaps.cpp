#include <cw/materials/MaterialMaps.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <cw/core/Error.h>

#include "detail/Patterns.h"

namespace cw::materials {
namespace {

Image readFile(const std::string& path, std::uint32_t size) {
    auto input = OIIO::ImageInput::open(path);
    if (!input) throw Error(path, "cannot read image (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec& spec = input->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw Error(path, "image has no pixels");
    OIIO::ImageSpec source(spec.width, spec.height, spec.nchannels, OIIO::TypeDesc::UINT8);
    OIIO::ImageBuf decoded(source);
    if (!input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, decoded.localpixels()))
        throw Error(path, "cannot decode image (" + input->geterror() + ")");
    // Any channel count to RGBA: grey is repeated into RGB, a missing alpha is opaque.
    const int n = spec.nchannels;
    const int order1[] = {0, 0, 0, -1}, order2[] = {0, 0, 0, 1}, order3[] = {0, 1, 2, -1}, order4[] = {0, 1, 2, 3};
    const int* order = n == 1 ? order1 : n == 2 ? order2 : n == 3 ? order3 : order4;
    const float values[] = {0.0f, 0.0f, 0.0f, 1.0f};
    OIIO::ImageBuf rgba;
    // One thread each: bakeTextures already loads maps on both cores.
    if (!OIIO::ImageBufAlgo::channels(rgba, decoded, 4, OIIO::cspan<int>(order, 4), OIIO::cspan<float>(values, 4), {}, false, 1))
        throw Error(path, "cannot convert image to RGBA (" + rgba.geterror() + ")");
    const int target = static_cast<int>(size);
    OIIO::ImageBuf resized;
    const OIIO::ImageBuf* result = &rgba;
    if (spec.width != target || spec.height != target) {
        resized.reset(OIIO::ImageSpec(target, target, 4, OIIO::TypeDesc::UINT8));
        if (!OIIO::ImageBufAlgo::resize(resized, rgba, "", 0.0f, {}, 1))
            throw Error(path, "cannot resize image (" + resized.geterror() + ")");
        result = &resized;
    }
    Image image;
    image.width = image.height = size;
    image.rgba.resize(static_cast<std::size_t>(size) * size * 4);
    if (!result->get_pixels(OIIO::ROI(0, target, 0, target, 0, 1, 0, 4), OIIO::TypeDesc::UINT8, image.rgba.data()))
        throw Error(path, "cannot read resized pixels (" + result->geterror() + ")");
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
    return readFile(map, size);
}

}  // namespace cw::materials
