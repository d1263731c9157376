#include <cw/render/ImageFile.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

#include <OpenImageIO/imageio.h>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>

namespace cw::render {

void writeImage(const std::filesystem::path& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 ||
        image.pixels.size() != image.rowBytes() * static_cast<std::size_t>(image.height)) {
        throw Error(path.string(), "image to write is empty or inconsistent");
    }
    auto output = OIIO::ImageOutput::create(path.string());
    if (!output) throw Error(path.string(), "no image writer for this extension (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
    writeFileAtomically(path, [&](const std::filesystem::path& temporary) {
        if (!output->open(temporary.string(), spec) ||
            !output->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) || !output->close())
            throw Error(path.string(), "cannot write image: " + output->geterror());
    });
}

Image readImage(const std::filesystem::path& path) {
    auto input = OIIO::ImageInput::open(path.string());
    if (!input) throw Error(path.string(), "cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = input->spec();
    Image image;
    image.width = spec.width;
    image.height = spec.height;
    image.channels = std::min(spec.nchannels, 4);
    image.pixels.resize(image.rowBytes() * static_cast<std::size_t>(image.height));
    if (!input->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::UINT8, image.pixels.data())) {
        throw Error(path.string(), "cannot decode image: " + input->geterror());
    }
    return image;
}

std::optional<ImageDifference> compareImages(const Image& a, const Image& b, int threshold) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels || a.pixels.size() != b.pixels.size())
        return std::nullopt;
    ImageDifference result;
    result.diff.width = a.width;
    result.diff.height = a.height;
    result.diff.channels = 3;
    result.diff.pixels.assign(static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height) * 3, 0);
    const std::size_t pixelCount = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
    const auto channels = static_cast<std::size_t>(a.channels);
    std::uint64_t sum = 0;
    std::size_t above = 0;
    for (std::size_t pixel = 0; pixel < pixelCount; ++pixel) {
        int worst = 0;
        for (std::size_t c = 0; c < channels; ++c) {
            const int delta = std::abs(int(a.pixels[pixel * channels + c]) - int(b.pixels[pixel * channels + c]));
            sum += static_cast<std::uint64_t>(delta);
            worst = std::max(worst, delta);
            if (c < 3) result.diff.pixels[pixel * 3 + c] = static_cast<std::uint8_t>(std::min(255, delta * 4));
        }
        result.maxAbsolute = std::max(result.maxAbsolute, worst);
        if (worst > threshold) ++above;
    }
    const double values = static_cast<double>(pixelCount * channels);
    result.meanAbsolute = values > 0 ? static_cast<double>(sum) / values : 0.0;
    result.fractionAbove = pixelCount > 0 ? static_cast<double>(above) / static_cast<double>(pixelCount) : 0.0;
    return result;
}

}  // namespace cw::render
