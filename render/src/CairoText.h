#pragma once
// The one font setup for every text citywall rasterises with cairo (the legend, captions), so that
// they look alike and stay the same from run to run.

#include <cairo.h>

namespace cw::render::detail {

/// DejaVu Sans at `fontSize_px`, grey antialiasing, no hinting of outlines (metrics hinted): fixed
/// options, independent of the machine's fontconfig defaults, so output is reproducible for a given
/// font file.
void selectFont(cairo_t* cr, int fontSize_px);

/// The extents of one line of `text` (UTF-8) in that font, measured on a scratch surface; false when
/// cairo fails.
bool measureText(const char* text, int fontSize_px, cairo_text_extents_t& textExtents, cairo_font_extents_t& fontExtents);

}  // namespace cw::render::detail
