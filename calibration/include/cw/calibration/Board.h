#pragma once
/// \file
/// Calibration boards and where their corners are. One string names a board:
///
///   - `aprilgrid:ROWSxCOLS:TAG_M:SPACING`: Kalibr's AprilGrid (tag36h11 with a 2-cell black border,
///     tag edge TAG_M metres, gap SPACING x TAG_M, ids 0.. row by row), e.g. `aprilgrid:6x6:0.088:0.3`;
///   - `tags:ROWSxCOLS:TAG:SPACING[:FIRST_ID]`: our displayed board (what `citywall calibrate pattern`
///     shows): plain tag36h11 (1-cell border), tag edge TAG (metres, or pixels on a screen), gap
///     SPACING x TAG, ids FIRST_ID.. row by row from the top-left;
///   - `chessboard:COLSxROWS:SQUARE_M`: OpenCV's chessboard, COLS x ROWS *inner* corners.
///
/// Board frames. Tag grids (`tags:`): x right, y down, z into the board, origin at the outer corner
/// of the first tag, exactly the pixel frame of the pattern image when TAG is in pixels (so a
/// displayed pattern's corners in screen pixels are boardPoints() of its spec). AprilGrids: as
/// cw::tracking::aprilGridBody() (x along a row, y along a column, z out of the board). Chessboards:
/// x along a row of inner corners, y along a column, z into the board, origin at the first one.
///
/// Tag corners come in libapriltag's detection order (cw::tracking::AprilTagDetection), so a
/// detection's corner i matches the board point of the same id and corner i.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include <cw/tracking/AprilTagBody.h>

namespace cw::calibration {

enum class BoardKind { AprilGrid, TagGrid, Chessboard };

struct BoardSpec {
    std::string text;  ///< as given, for messages
    BoardKind kind = BoardKind::AprilGrid;
    int rows = 0;
    int cols = 0;
    double size = 0.0;     ///< tag edge or chessboard square, metres (or pixels for a displayed pattern)
    double spacing = 0.0;  ///< tag gap as a ratio of the tag edge (tag boards)
    int firstId = 0;       ///< the first tag id (tag grids)

    int tagCount() const noexcept { return kind == BoardKind::Chessboard ? 0 : rows * cols; }
    /// The tag36h11 border width in cells the detector must expect: 2 for AprilGrids, 1 otherwise.
    int borderCells() const noexcept { return kind == BoardKind::AprilGrid ? 2 : 1; }
};

/// The board `text` names (see the file comment). Throws cw::Error naming the spec and the bad part
/// ("board 'tags:2x2:-1:0.3': size '-1' is not a positive number") otherwise: sizes must be
/// positive, rows and columns 1 to 100 (2 to 100 inner corners for chessboards), ids within
/// tag36h11's 587 codes.
BoardSpec parseBoardSpec(std::string_view text);

/// One known point of a board: tag `id` corner `corner` (0..3), or a chessboard's inner corner
/// `id` (row by row, corner 0).
struct BoardPoint {
    int id = 0;
    int corner = 0;
    glm::dvec3 p_board{0.0};
};

/// Every corner of the board, in the board frame (units of BoardSpec::size).
std::vector<BoardPoint> boardPoints(const BoardSpec& board);

/// A tag board as a rigid body of tags (for cw::tracking::estimateBodyPose()); std::nullopt for a
/// chessboard.
std::optional<tracking::AprilTagBody> tagBodyOf(const BoardSpec& board);

}  // namespace cw::calibration
