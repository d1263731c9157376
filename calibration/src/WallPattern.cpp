#include <cw/calibration/WallPattern.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cw/core/Error.h>
#include <cw/tracking/AprilTagDetector.h>

namespace cw::calibration {
namespace {

/// tag36h11's black square is 8 code cells (6 data cells inside a 1-cell black border); the
/// white border outside it is the pattern's gap and margin.
constexpr int kTagCells = 8;
/// The gap between tags in cells: half a tag leaves each tag 2 white cells of its own, more than
/// the 1 cell the detector needs, so blur in the photos does not merge neighbouring tags.
constexpr int kGapCells = 4;
static_assert(2 * kGapCells == kTagCells, "the board spec below writes the spacing as 0.5");
/// The tag edge is about this fraction of the screen's smaller side: big enough to be decoded
/// across a room, small enough for a few dozen corners per screen.
constexpr int kTagsAcrossSmallerSide = 8;

struct FamilyDeleter {
    void operator()(apriltag_family_t* family) const noexcept { tag36h11_destroy(family); }
};
/// What image_u8_destroy() does: Debian's libapriltag does not export it, and both the image and
/// its pixels come from calloc().
struct ImageDeleter {
    void operator()(image_u8_t* image) const noexcept {
        if (!image) return;
        std::free(image->buf);
        std::free(image);
    }
};

}  // namespace

std::vector<ScreenPattern> planWallPatterns(std::span<const ScreenToCalibrate> screens) {
    std::vector<ScreenPattern> patterns;
    int nextId = 0;
    for (const ScreenToCalibrate& screen : screens) {
        const std::string where = "screen '" + screen.name + "'";
        if (screen.width_px <= 0 || screen.height_px <= 0) throw Error(where, "the viewport has no pixels");
        const int smaller = std::min(screen.width_px, screen.height_px);
        const int cell = std::max(kMinPatternCell_px, smaller / (kTagsAcrossSmallerSide * kTagCells));
        const int tag = kTagCells * cell;
        const int gap = kGapCells * cell;
        // At least half a gap of white around the board, so the outer tags keep their white border.
        const int margin = gap / 2;
        const int cols = (screen.width_px - 2 * margin + gap) / (tag + gap);
        const int rows = (screen.height_px - 2 * margin + gap) / (tag + gap);
        if (cols < 2 || rows < 2)
            throw Error(where, "the " + std::to_string(screen.width_px) + "x" + std::to_string(screen.height_px) +
                                   " px viewport is too small for 2 x 2 tags of " + std::to_string(tag) + " px");
        if (nextId + rows * cols > tracking::kTag36h11Count)
            throw Error(where, "the wall needs more than tag36h11's " + std::to_string(tracking::kTag36h11Count) + " tags (" +
                                   std::to_string(nextId + rows * cols) + " up to this screen); use fewer or smaller viewports");
        ScreenPattern pattern;
        pattern.screenName = screen.name;
        pattern.width_px = screen.width_px;
        pattern.height_px = screen.height_px;
        pattern.cell_px = cell;
        const std::string spec = "tags:" + std::to_string(rows) + "x" + std::to_string(cols) + ":" + std::to_string(tag) +
                                 ":0.5:" +
                                 std::to_string(nextId);
        // parseBoardSpec cannot throw for the numbers above; it still checks them, so that a change
        // here cannot go unnoticed (its message names the spec).
        pattern.board = parseBoardSpec(spec);
        const int boardWidth = cols * (tag + gap) - gap;
        const int boardHeight = rows * (tag + gap) - gap;
        pattern.origin_px = {(screen.width_px - boardWidth) / 2, (screen.height_px - boardHeight) / 2};
        nextId += rows * cols;
        patterns.push_back(std::move(pattern));
    }
    return patterns;
}

std::vector<PatternCorner> patternCorners(const ScreenPattern& pattern) {
    std::vector<PatternCorner> corners;
    const glm::dvec2 origin(pattern.origin_px);
    for (const BoardPoint& point : boardPoints(pattern.board))
        corners.push_back({point.id, point.corner, origin + glm::dvec2(point.p_board.x, point.p_board.y)});
    return corners;
}

GrayImage renderPattern(const ScreenPattern& pattern) {
    GrayImage image{pattern.width_px, pattern.height_px,
                    std::vector<std::uint8_t>(static_cast<std::size_t>(pattern.width_px) * pattern.height_px, 255)};
    const std::unique_ptr<apriltag_family_t, FamilyDeleter> family(tag36h11_create());
    const BoardSpec& board = pattern.board;
    const int cell = pattern.cell_px;
    const int pitch = (kTagCells + kGapCells) * cell;
    for (int r = 0; r < board.rows; ++r) {
        for (int c = 0; c < board.cols; ++c) {
            const int id = board.firstId + r * board.cols + c;
            // apriltag_to_image draws the tag upright with its 1-cell white border: 10 x 10 cells.
            const std::unique_ptr<image_u8_t, ImageDeleter> code(apriltag_to_image(family.get(), id));
            const int left = pattern.origin_px.x + c * pitch;
            const int top = pattern.origin_px.y + r * pitch;
            for (int cy = 0; cy < kTagCells; ++cy) {
                for (int cx = 0; cx < kTagCells; ++cx) {
                    const std::uint8_t value = code->buf[(cy + 1) * code->stride + (cx + 1)];
                    for (int y = 0; y < cell; ++y) {
                        std::uint8_t* row = image.pixels.data() + static_cast<std::size_t>(top + cy * cell + y) * image.width_px;
                        std::fill_n(row + left + cx * cell, cell, value);
                    }
                }
            }
        }
    }
    return image;
}

}  // namespace cw::calibration
