#include <cw/calibration/Board.h>

#include <charconv>

#include <cw/core/Error.h>
#include <cw/tracking/AprilTagDetector.h>

namespace cw::calibration {
namespace {

bool parseNumber(std::string_view text, double& value) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return ec == std::errc{} && end == text.data() + text.size();
}

bool parseInteger(std::string_view text, int& value) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    return ec == std::errc{} && end == text.data() + text.size();
}

std::vector<std::string_view> split(std::string_view text, char separator) {
    std::vector<std::string_view> parts;
    while (true) {
        const std::size_t at = text.find(separator);
        parts.push_back(text.substr(0, at));
        if (at == std::string_view::npos) return parts;
        text = text.substr(at + 1);
    }
}

/// The corner of a tag of edge `size` whose outer top-left is at (x, y), in a frame with y down,
/// in libapriltag's order: bottom-left, bottom-right, top-right, top-left as the tag is seen upright.
glm::dvec3 tagCorner(double x, double y, double size, int corner) {
    switch (corner) {
    case 0: return {x, y + size, 0.0};
    case 1: return {x + size, y + size, 0.0};
    case 2: return {x + size, y, 0.0};
    default: return {x, y, 0.0};
    }
}

}  // namespace

BoardSpec parseBoardSpec(std::string_view text) {
    const auto specError = [&](const std::string& what) { return Error("board '" + std::string(text) + "'", what); };
    const std::vector<std::string_view> parts = split(text, ':');
    BoardSpec board;
    board.text = std::string(text);
    if (parts[0] == "aprilgrid") board.kind = BoardKind::AprilGrid;
    else if (parts[0] == "tags") board.kind = BoardKind::TagGrid;
    else if (parts[0] == "chessboard") board.kind = BoardKind::Chessboard;
    else throw specError("unknown board '" + std::string(parts[0]) + "' (aprilgrid:ROWSxCOLS:TAG_M:SPACING, "
                         "tags:ROWSxCOLS:TAG:SPACING[:FIRST_ID], chessboard:COLSxROWS:SQUARE_M)");
    const std::size_t expected = board.kind == BoardKind::Chessboard ? 3 : board.kind == BoardKind::AprilGrid ? 4 : 0;
    if ((expected && parts.size() != expected) || (!expected && parts.size() != 4 && parts.size() != 5))
        throw specError("expected " + std::string(board.kind == BoardKind::Chessboard ? "chessboard:COLSxROWS:SQUARE_M"
                                                    : board.kind == BoardKind::AprilGrid ? "aprilgrid:ROWSxCOLS:TAG_M:SPACING"
                                                                                         : "tags:ROWSxCOLS:TAG:SPACING[:FIRST_ID]"));
    const std::vector<std::string_view> grid = split(parts[1], 'x');
    int first = 0, second = 0;
    if (grid.size() != 2 || !parseInteger(grid[0], first) || !parseInteger(grid[1], second))
        throw specError("'" + std::string(parts[1]) + "' is not " +
                        (board.kind == BoardKind::Chessboard ? "COLSxROWS" : "ROWSxCOLS"));
    if (board.kind == BoardKind::Chessboard) board.cols = first, board.rows = second;
    else board.rows = first, board.cols = second;
    const int minimum = board.kind == BoardKind::Chessboard ? 2 : 1;
    if (board.rows < minimum || board.cols < minimum || board.rows > 100 || board.cols > 100)
        throw specError("rows and columns must be " + std::to_string(minimum) + " to 100");
    if (!parseNumber(parts[2], board.size) || !(board.size > 0.0))
        throw specError("size '" + std::string(parts[2]) + "' is not a positive number");
    if (board.kind != BoardKind::Chessboard && (!parseNumber(parts[3], board.spacing) || !(board.spacing >= 0.0)))
        throw specError("spacing '" + std::string(parts[3]) + "' is not a ratio >= 0");
    if (parts.size() == 5 && (!parseInteger(parts[4], board.firstId) || board.firstId < 0))
        throw specError("first id '" + std::string(parts[4]) + "' is not an id");
    if (board.firstId + board.tagCount() > tracking::kTag36h11Count)
        throw specError("ids " + std::to_string(board.firstId) + " to " + std::to_string(board.firstId + board.tagCount() - 1) +
                        " exceed tag36h11's " + std::to_string(tracking::kTag36h11Count) + " codes");
    return board;
}

std::vector<BoardPoint> boardPoints(const BoardSpec& board) {
    std::vector<BoardPoint> points;
    switch (board.kind) {
    case BoardKind::Chessboard:
        for (int r = 0; r < board.rows; ++r)
            for (int c = 0; c < board.cols; ++c) points.push_back({r * board.cols + c, 0, {c * board.size, r * board.size, 0.0}});
        break;
    case BoardKind::TagGrid: {
        const double pitch = board.size * (1.0 + board.spacing);
        for (int r = 0; r < board.rows; ++r)
            for (int c = 0; c < board.cols; ++c)
                for (int corner = 0; corner < 4; ++corner)
                    points.push_back({board.firstId + r * board.cols + c, corner, tagCorner(c * pitch, r * pitch, board.size, corner)});
        break;
    }
    case BoardKind::AprilGrid: {
        const tracking::AprilTagBody body = tracking::aprilGridBody(board.rows, board.cols, board.size, board.spacing);
        for (const tracking::AprilTagOnBody& tag : body.tags) {
            // The tag's own corners (its frame: centre origin, x right, y down), carried onto the grid.
            const double h = tag.size_m / 2;
            const glm::dvec3 corners[4] = {{-h, h, 0.0}, {h, h, 0.0}, {h, -h, 0.0}, {-h, -h, 0.0}};
            for (int corner = 0; corner < 4; ++corner) points.push_back({tag.id, corner, tag.T_body_tag.apply(corners[corner])});
        }
        break;
    }
    }
    return points;
}

std::optional<tracking::AprilTagBody> tagBodyOf(const BoardSpec& board) {
    switch (board.kind) {
    case BoardKind::Chessboard: return std::nullopt;
    case BoardKind::AprilGrid: return tracking::aprilGridBody(board.rows, board.cols, board.size, board.spacing);
    case BoardKind::TagGrid: {
        tracking::AprilTagBody body;
        const double pitch = board.size * (1.0 + board.spacing);
        for (int r = 0; r < board.rows; ++r)
            for (int c = 0; c < board.cols; ++c)
                body.tags.push_back({board.firstId + r * board.cols + c, board.size,
                                     {glm::dquat(1.0, 0.0, 0.0, 0.0),
                                      glm::dvec3(c * pitch + board.size / 2, r * pitch + board.size / 2, 0.0)}});
        return body;
    }
    }
    return std::nullopt;
}

}  // namespace cw::calibration
