#include "cutIntoTiles.h"

#include <cmath>

namespace cw::generalization {

namespace {

ClipperLib::Paths clipToRectangle(const ClipperLib::Paths& subject, Point2 low, Point2 high) {
    const ClipperLib::Path rectangle{toClipper(low), toClipper({high.x, low.y}), toClipper(high), toClipper({low.x, high.y})};
    ClipperLib::Clipper clipper;
    clipper.AddPaths(subject, ClipperLib::ptSubject, true);
    clipper.AddPath(rectangle, ClipperLib::ptClip, true);
    ClipperLib::Paths piece;
    clipper.Execute(ClipperLib::ctIntersection, piece, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    return piece;
}

}  // namespace

std::vector<ClipperLib::Paths> cutIntoTiles(const ClipperLib::Paths& paths, Point2 gridOrigin, double tile_m) {
    std::vector<ClipperLib::Paths> tiles;
    const geometry::Box2 box = boundsOf(paths);
    if (box.empty()) return tiles;
    const auto tileIndex = [&](double value, double origin) { return static_cast<long>(std::floor((value - origin) / tile_m)); };
    // Row strips first, then tiles of each strip: a long river clipped tile by tile against its whole
    // outline cost tiles x vertices.
    const long firstColumn = tileIndex(box.min.x, gridOrigin.x), lastColumn = tileIndex(box.max.x, gridOrigin.x);
    for (long ty = tileIndex(box.min.y, gridOrigin.y); ty <= tileIndex(box.max.y, gridOrigin.y); ++ty) {
        const double low_y = gridOrigin.y + static_cast<double>(ty) * tile_m;
        const ClipperLib::Paths strip =
            clipToRectangle(paths, {gridOrigin.x + static_cast<double>(firstColumn) * tile_m, low_y},
                            {gridOrigin.x + static_cast<double>(lastColumn + 1) * tile_m, low_y + tile_m});
        if (strip.empty()) continue;
        for (long tx = firstColumn; tx <= lastColumn; ++tx) {
            const Point2 low = gridOrigin + Point2{static_cast<double>(tx), static_cast<double>(ty)} * tile_m;
            ClipperLib::Paths piece = clipToRectangle(strip, low, low + Point2{tile_m});
            if (!piece.empty()) tiles.push_back(std::move(piece));
        }
    }
    return tiles;
}

}  // namespace cw::generalization
