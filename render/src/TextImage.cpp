#include <cw/render/TextImage.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <cw/core/Error.h>

#include "CairoText.h"

namespace cw::render {
namespace {

struct SurfaceDeleter {
    void operator()(cairo_surface_t* surface) const noexcept { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
    void operator()(cairo_t* cr) const noexcept { cairo_destroy(cr); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

}  // namespace

namespace detail {

void selectFont(cairo_t* cr, int fontSize_px) {
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, fontSize_px);
    cairo_font_options_t* options = cairo_font_options_create();
    cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
    cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_ON);
    cairo_font_options_set_subpixel_order(options, CAIRO_SUBPIXEL_ORDER_DEFAULT);
    cairo_set_font_options(cr, options);
    cairo_font_options_destroy(options);
}

bool measureText(const char* text, int fontSize_px, cairo_text_extents_t& textExtents, cairo_font_extents_t& fontExtents) {
    const Surface scratch(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
    const Context measure(cairo_create(scratch.get()));
    selectFont(measure.get(), fontSize_px);
    cairo_text_extents(measure.get(), text, &textExtents);
    cairo_font_extents(measure.get(), &fontExtents);
    return cairo_status(measure.get()) == CAIRO_STATUS_SUCCESS;
}

}  // namespace detail

Image rasteriseTextLine(std::string_view text, int fontSize_px, std::array<std::uint8_t, 3> colour_srgb, int maxWidth_px) {
    const std::string line(text);
    const auto fail = [&] { throw Error("text '" + line + "'", "cairo could not rasterise it"); };
    cairo_text_extents_t textExtents{};
    cairo_font_extents_t fontExtents{};
    if (!detail::measureText(line.c_str(), fontSize_px, textExtents, fontExtents)) fail();
    const int width_px = std::clamp(static_cast<int>(std::ceil(textExtents.x_advance)), 1, std::max(1, maxWidth_px));
    const int height_px = std::max(1, static_cast<int>(std::ceil(fontExtents.ascent + fontExtents.descent)));
    const Surface surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
    {
        const Context cr(cairo_create(surface.get()));
        detail::selectFont(cr.get(), fontSize_px);
        // White: the coverage ends up in every channel, and the colour is set below.
        cairo_set_source_rgba(cr.get(), 1.0, 1.0, 1.0, 1.0);
        cairo_move_to(cr.get(), 0.0, fontExtents.ascent);
        cairo_show_text(cr.get(), line.c_str());
        if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) fail();
    }
    cairo_surface_flush(surface.get());
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) fail();

    // ARGB32 is one native-endian 32-bit word per pixel, alpha in the high byte.
    Image image{width_px, height_px, 4, std::vector<std::uint8_t>(static_cast<std::size_t>(width_px) * height_px * 4)};
    const unsigned char* pixels = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    for (int y = 0; y < height_px; ++y) {
        const auto* source = reinterpret_cast<const std::uint32_t*>(pixels + static_cast<std::ptrdiff_t>(y) * stride);
        std::uint8_t* target = image.row(y);
        for (int x = 0; x < width_px; ++x) {
            target[4 * x + 0] = colour_srgb[0];
            target[4 * x + 1] = colour_srgb[1];
            target[4 * x + 2] = colour_srgb[2];
            target[4 * x + 3] = static_cast<std::uint8_t>(source[x] >> 24);
        }
    }
    return image;
}

void blendOver(Image& target, const Image& overlay, int x_px, int y_px) noexcept {
    if (overlay.channels != 4 || target.channels < 3) return;
    const int x0 = std::max(0, x_px), y0 = std::max(0, y_px);
    const int x1 = std::min(target.width, x_px + overlay.width), y1 = std::min(target.height, y_px + overlay.height);
    for (int y = y0; y < y1; ++y) {
        const std::uint8_t* source = overlay.row(y - y_px);
        std::uint8_t* destination = target.row(y);
        for (int x = x0; x < x1; ++x) {
            const std::uint8_t* s = source + 4 * (x - x_px);
            std::uint8_t* d = destination + target.channels * x;
            const int alpha = s[3];
            for (int c = 0; c < 3; ++c) d[c] = static_cast<std::uint8_t>((s[c] * alpha + d[c] * (255 - alpha) + 127) / 255);
        }
    }
}

}  // namespace cw::render
