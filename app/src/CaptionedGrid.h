#pragma once
// Pictures in a grid, each with a caption of a few lines under it, on one dark sheet: the contact
// sheet of a material library and the row of style previews (`citywall materials preview`).

#include <string>
#include <vector>

#include <cw/render/ImageFile.h>

namespace cw::app {

struct CaptionedTile {
    render::Image picture;              ///< RGB or RGBA (alpha shown over a grey checkerboard)
    std::vector<std::string> caption;   ///< lines under the picture; cut at the tile's width
};

struct CaptionedGridLayout {
    int columns = 1;
    int tileWidth_px = 256;   ///< every picture is drawn at this size (pictures must already have it)
    int tileHeight_px = 256;
    int fontSize_px = 14;
    int margin_px = 16;       ///< around the sheet and between tiles
};

/// The sheet and where each tile's picture went (top-left pixel, in tile order).
struct CaptionedGrid {
    render::Image sheet;   ///< RGB
    std::vector<std::pair<int, int>> pictureOrigin_px;
};

/// Lays `tiles` out row by row, `layout.columns` to a row. Deterministic. \throws cw::Error when a
/// picture is not tileWidth_px x tileHeight_px or has neither 3 nor 4 channels.
CaptionedGrid composeCaptionedGrid(const std::vector<CaptionedTile>& tiles, const CaptionedGridLayout& layout);

}  // namespace cw::app
