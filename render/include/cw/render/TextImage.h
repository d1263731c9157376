#pragma once
/// \file
/// One line of text as an image, rasterised the way the viewer's legend is (DejaVu Sans, grey
/// antialiasing, no hinting), for captions burnt into PNGs (`citywall materials preview`).
///
///     const cw::render::Image caption = cw::render::rasteriseTextLine("brick 2.0 x 2.0 m", 14, {240, 240, 240});
///     // RGBA: RGB the colour, A the coverage; blend it over a picture with blendOver().

#include <array>
#include <cstdint>
#include <string_view>

#include <cw/render/ImageFile.h>

namespace cw::render {

/// `text` (UTF-8) in `colour_srgb` at `fontSize_px` (> 0), on a transparent RGBA image (straight
/// alpha) one line high (the font's ascent + descent) and as wide as the text's advance, at most
/// `maxWidth_px` (> 0; longer text is cut at the right). Empty text gives a 1-pixel-wide image.
/// Deterministic for a given font installation. \throws cw::Error naming the text when cairo fails.
Image rasteriseTextLine(std::string_view text, int fontSize_px, std::array<std::uint8_t, 3> colour_srgb, int maxWidth_px = 8192);

/// Blends `overlay` (RGBA, straight alpha) over `target` (RGB or RGBA) with its top-left pixel at
/// (x_px, y_px); what falls outside `target` is dropped. Alpha blending in sRGB values, as a caption
/// wants (no linearisation: text edges look as they do in any image viewer).
void blendOver(Image& target, const Image& overlay, int x_px, int y_px) noexcept;

}  // namespace cw::render
