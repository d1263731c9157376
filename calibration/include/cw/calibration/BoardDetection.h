#pragma once
/// \file
/// Finds a calibration board's corners in a grey photo and pairs each with its board point:
///
///     BoardDetector detector(parseBoardSpec("aprilgrid:6x6:0.088:0.3"));
///     const BoardView view = detector.detectFile("img0.jpg");  // throws cw::Error when unreadable
///     for (const BoardCorner& corner : view.corners) use(corner.point.p_board, corner.pixel_px);
///
/// Tag boards go through libapriltag (cw::tracking::AprilTagDetector at full resolution). Its
/// border lines bend where an AprilGrid's small squares touch the tags (corners off by a few
/// pixels), so each corner is found again: lines fitted to the middle half of the tag's sides
/// are intersected, then OpenCV's cornerSubPix refines the intersection (by at most 1.5 px).
/// On yac's D435i AprilGrid photos 95 % of the corners land within 0.3 px of yac's own. Chessboards
/// go through OpenCV's findChessboardCornersSB. Pixels: OpenCV's, (0, 0) the centre of the
/// top-left pixel.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include <cw/calibration/Board.h>
#include <cw/tracking/AprilTagDetector.h>

namespace cw::calibration {

/// One board point seen in an image.
struct BoardCorner {
    BoardPoint point;
    glm::dvec2 pixel_px{0.0};  ///< where it is seen (distorted pixels)
};

/// What one image shows of the board.
struct BoardView {
    std::string name;  ///< the image, as given (its path), for messages and reports
    int width_px = 0;
    int height_px = 0;
    std::vector<BoardCorner> corners;  ///< ordered by (id, corner); empty when the board is not seen
    int tagCount = 0;                  ///< board tags found (always 0 for chessboards)
};

/// Detects one board, image after image. Move-only (holds libapriltag's worker threads); one
/// call at a time.
class BoardDetector {
public:
    explicit BoardDetector(BoardSpec board);
    ~BoardDetector();
    BoardDetector(BoardDetector&&) noexcept;
    BoardDetector& operator=(BoardDetector&&) noexcept;
    BoardDetector(const BoardDetector&) = delete;
    BoardDetector& operator=(const BoardDetector&) = delete;

    /// The board's corners in `image` (named `name` in messages). Tags not on the board are
    /// ignored; a board not seen gives a view without corners (a result, not an error: a
    /// calibration drops it). Throws cw::Error naming the image and the id when a board tag is
    /// seen twice (a second board, or a reflection, in view: which of them is the board cannot be
    /// told).
    BoardView detect(const tracking::GrayImageView& image, std::string_view name);

    /// detect() on the file at `path` (any format OpenCV reads, turned grey). Also throws
    /// cw::Error "PATH: cannot read image" when it is not an image ("... (no such file)" when
    /// missing).
    BoardView detectFile(const std::filesystem::path& path);

    const BoardSpec& board() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace cw::calibration
