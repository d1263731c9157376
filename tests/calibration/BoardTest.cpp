// Board specs (parsing and its errors) and where boardPoints() puts every corner.

#include <cw/calibration/Board.h>

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "ThrownError.h"

namespace {

using cw::calibration::BoardKind;
using cw::calibration::BoardPoint;
using cw::calibration::BoardSpec;
using cw::calibration::boardPoints;
using cw::calibration::parseBoardSpec;

BoardSpec parsed(const char* text) { return parseBoardSpec(text); }

std::string parseError(const char* text) {
    SCOPED_TRACE(text);
    return cw::test::thrownMessage([&] { parseBoardSpec(text); });
}

const BoardPoint& pointOf(const std::vector<BoardPoint>& points, int id, int corner) {
    const auto found = std::find_if(points.begin(), points.end(), [&](const BoardPoint& p) { return p.id == id && p.corner == corner; });
    EXPECT_NE(found, points.end()) << "id " << id << " corner " << corner;
    return *found;
}

TEST(BoardSpec, ParsesTheThreeKinds) {
    const BoardSpec grid = parsed("aprilgrid:6x7:0.088:0.3");
    EXPECT_EQ(grid.kind, BoardKind::AprilGrid);
    EXPECT_EQ(grid.rows, 6);
    EXPECT_EQ(grid.cols, 7);
    EXPECT_DOUBLE_EQ(grid.size, 0.088);
    EXPECT_DOUBLE_EQ(grid.spacing, 0.3);
    EXPECT_EQ(grid.tagCount(), 42);
    EXPECT_EQ(grid.borderCells(), 2);

    const BoardSpec tags = parsed("tags:3x4:120:0.25:10");
    EXPECT_EQ(tags.kind, BoardKind::TagGrid);
    EXPECT_EQ(tags.firstId, 10);
    EXPECT_EQ(tags.borderCells(), 1);
    EXPECT_EQ(parsed("tags:3x4:120:0.25").firstId, 0);

    const BoardSpec chess = parsed("chessboard:9x6:0.025");
    EXPECT_EQ(chess.kind, BoardKind::Chessboard);
    EXPECT_EQ(chess.cols, 9);  // COLSxROWS, OpenCV's pattern size
    EXPECT_EQ(chess.rows, 6);
    EXPECT_EQ(chess.tagCount(), 0);
    EXPECT_EQ(chess.text, "chessboard:9x6:0.025");
}

TEST(BoardSpec, ErrorsNameTheSpecAndTheBadPart) {
    EXPECT_EQ(parseError("checkers:9x6:0.025"),
              "board 'checkers:9x6:0.025': unknown board 'checkers' (aprilgrid:ROWSxCOLS:TAG_M:SPACING, "
              "tags:ROWSxCOLS:TAG:SPACING[:FIRST_ID], chessboard:COLSxROWS:SQUARE_M)");
    EXPECT_EQ(parseError("aprilgrid:6x6:0.088"), "board 'aprilgrid:6x6:0.088': expected aprilgrid:ROWSxCOLS:TAG_M:SPACING");
    EXPECT_EQ(parseError("chessboard:9by6:0.025"), "board 'chessboard:9by6:0.025': '9by6' is not COLSxROWS");
    EXPECT_EQ(parseError("chessboard:1x6:0.025"), "board 'chessboard:1x6:0.025': rows and columns must be 2 to 100");
    EXPECT_EQ(parseError("tags:0x6:0.02:0.3"), "board 'tags:0x6:0.02:0.3': rows and columns must be 1 to 100");
    EXPECT_EQ(parseError("tags:2x2:-1:0.3"), "board 'tags:2x2:-1:0.3': size '-1' is not a positive number");
    EXPECT_EQ(parseError("tags:2x2:0.02:x"), "board 'tags:2x2:0.02:x': spacing 'x' is not a ratio >= 0");
    EXPECT_EQ(parseError("tags:2x2:0.02:0.3:-4"), "board 'tags:2x2:0.02:0.3:-4': first id '-4' is not an id");
    EXPECT_EQ(parseError("tags:10x10:0.02:0.3:500"),
              "board 'tags:10x10:0.02:0.3:500': ids 500 to 599 exceed tag36h11's 587 codes");
}

TEST(BoardPoints, TagGridCornersSitOnTheTagPitch) {
    const BoardSpec board = parsed("tags:2x3:100:0.5:7");
    const auto points = boardPoints(board);
    ASSERT_EQ(points.size(), 2u * 3u * 4u);
    std::set<std::pair<int, int>> keys;
    for (const BoardPoint& p : points) {
        keys.insert({p.id, p.corner});
        EXPECT_EQ(p.p_board.z, 0.0);
    }
    EXPECT_EQ(keys.size(), points.size());  // every (id, corner) once
    // Tag 7 is the first one: top-left outer corner (corner 3) at the origin, bottom-left (0) below it.
    EXPECT_EQ(pointOf(points, 7, 3).p_board, glm::dvec3(0, 0, 0));
    EXPECT_EQ(pointOf(points, 7, 0).p_board, glm::dvec3(0, 100, 0));
    EXPECT_EQ(pointOf(points, 7, 1).p_board, glm::dvec3(100, 100, 0));
    EXPECT_EQ(pointOf(points, 7, 2).p_board, glm::dvec3(100, 0, 0));
    // Id 12 is row 1, column 2: pitch 150.
    EXPECT_EQ(pointOf(points, 12, 3).p_board, glm::dvec3(300, 150, 0));
}

TEST(BoardPoints, AprilGridFollowsKalibrsFrame) {
    const BoardSpec board = parsed("aprilgrid:2x2:0.1:0.2");
    const auto points = boardPoints(board);
    ASSERT_EQ(points.size(), 16u);
    // Kalibr: tag 0's corner 0 at the grid origin, x along the row, y along the column.
    const glm::dvec3 origin = pointOf(points, 0, 0).p_board;
    EXPECT_NEAR(glm::length(origin), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(pointOf(points, 0, 1).p_board - glm::dvec3(0.1, 0, 0)), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(pointOf(points, 0, 2).p_board - glm::dvec3(0.1, 0.1, 0)), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(pointOf(points, 3, 0).p_board - glm::dvec3(0.12, 0.12, 0)), 0.0, 1e-12);
    for (const BoardPoint& p : points) EXPECT_NEAR(p.p_board.z, 0.0, 1e-12);
}

TEST(BoardPoints, ChessboardCornersRowByRow) {
    const BoardSpec board = parsed("chessboard:4x3:0.02");
    const auto points = boardPoints(board);
    ASSERT_EQ(points.size(), 12u);
    for (std::size_t i = 0; i < points.size(); ++i) {
        EXPECT_EQ(points[i].id, static_cast<int>(i));
        EXPECT_EQ(points[i].corner, 0);
        EXPECT_NEAR(points[i].p_board.x, 0.02 * static_cast<double>(i % 4), 1e-12);
        EXPECT_NEAR(points[i].p_board.y, 0.02 * static_cast<double>(i / 4), 1e-12);
    }
    EXPECT_FALSE(cw::calibration::tagBodyOf(board));
}

TEST(BoardPoints, TagBodyAgreesWithTheCorners) {
    const BoardSpec board = parsed("tags:2x2:0.04:0.25:3");
    const auto body = cw::calibration::tagBodyOf(board);
    ASSERT_TRUE(body);
    ASSERT_EQ(body->tags.size(), 4u);
    const auto points = boardPoints(board);
    for (const auto& tag : body->tags) {
        // Tag frame corner 3 is (-s/2, -s/2): the outer top-left.
        const glm::dvec3 corner3 = tag.T_body_tag.apply(glm::dvec3(-0.02, -0.02, 0.0));
        EXPECT_NEAR(glm::length(corner3 - pointOf(points, tag.id, 3).p_board), 0.0, 1e-12);
    }
}

}  // namespace
