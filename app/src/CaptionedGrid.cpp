#include "CaptionedGrid.h"

#include <algorithm>
#include <array>
#include <cstdint>

#include <cw/core/Error.h>
#include <cw/render/TextImage.h>

namespace cw::app {
namespace {

constexpr std::array<std::uint8_t, 3> kSheetColour{38, 40, 44};
constexpr std::array<std::uint8_t, 3> kCaptionColour{236, 236, 236};
// Light and dark squares under a picture's transparent parts (a window mask), 8 px each.
constexpr std::uint8_t kCheckerLight = 170, kCheckerDark = 120;
constexpr int kCheckerSquare_px = 8;

/// `picture` at (x, y) on the sheet; alpha over the checkerboard.
void drawPicture(render::Image& sheet, const render::Image& picture, int x_px, int y_px) {
    for (int y = 0; y < picture.height; ++y) {
        const std::uint8_t* source = picture.row(y);
        std::uint8_t* target = sheet.row(y_px + y) + 3 * x_px;
        for (int x = 0; x < picture.width; ++x) {
            const std::uint8_t* s = source + picture.channels * x;
            const int alpha = picture.channels == 4 ? s[3] : 255;
            const int checker = ((x / kCheckerSquare_px + y / kCheckerSquare_px) % 2) ? kCheckerDark : kCheckerLight;
            for (int c = 0; c < 3; ++c) target[3 * x + c] = static_cast<std::uint8_t>((s[c] * alpha + checker * (255 - alpha) + 127) / 255);
        }
    }
}

}  // namespace

CaptionedGrid composeCaptionedGrid(const std::vector<CaptionedTile>& tiles, const CaptionedGridLayout& layout) {
    std::size_t captionLines = 0;
    for (const CaptionedTile& tile : tiles) captionLines = std::max(captionLines, tile.caption.size());
    // One line's height as cairo sets it; the same for every line of this font size.
    const int lineHeight_px = render::rasteriseTextLine("Ag", layout.fontSize_px, kCaptionColour).height;
    const int columns = std::max(1, layout.columns);
    const int rows = std::max(1, static_cast<int>((tiles.size() + columns - 1) / columns));
    const int cellWidth_px = layout.tileWidth_px + layout.margin_px;
    const int cellHeight_px = layout.tileHeight_px + static_cast<int>(captionLines) * lineHeight_px + layout.margin_px + 4;
    const int usedColumns = std::min(columns, std::max(1, static_cast<int>(tiles.size())));

    CaptionedGrid grid;
    render::Image& sheet = grid.sheet;
    sheet.width = layout.margin_px + usedColumns * cellWidth_px;
    sheet.height = layout.margin_px + rows * cellHeight_px;
    sheet.channels = 3;
    sheet.pixels.resize(static_cast<std::size_t>(sheet.width) * sheet.height * 3);
    for (std::size_t i = 0; i < sheet.pixels.size(); ++i) sheet.pixels[i] = kSheetColour[i % 3];

    for (std::size_t i = 0; i < tiles.size(); ++i) {
        const CaptionedTile& tile = tiles[i];
        if (tile.picture.width != layout.tileWidth_px || tile.picture.height != layout.tileHeight_px ||
            (tile.picture.channels != 3 && tile.picture.channels != 4))
            throw Error("tile " + std::to_string(i) + (tile.caption.empty() ? "" : " '" + tile.caption.front() + "'"),
                        "picture is " + std::to_string(tile.picture.width) + "x" + std::to_string(tile.picture.height) + "x" +
                            std::to_string(tile.picture.channels) + ", the grid wants " + std::to_string(layout.tileWidth_px) +
                            "x" + std::to_string(layout.tileHeight_px) + " RGB or RGBA");
        const int x_px = layout.margin_px + static_cast<int>(i % columns) * cellWidth_px;
        const int y_px = layout.margin_px + static_cast<int>(i / columns) * cellHeight_px;
        drawPicture(sheet, tile.picture, x_px, y_px);
        grid.pictureOrigin_px.emplace_back(x_px, y_px);
        int lineY_px = y_px + layout.tileHeight_px + 4;
        for (const std::string& line : tile.caption) {
            render::blendOver(sheet, render::rasteriseTextLine(line, layout.fontSize_px, kCaptionColour, layout.tileWidth_px), x_px,
                              lineY_px);
            lineY_px += lineHeight_px;
        }
    }
    return grid;
}

}  // namespace cw::app
