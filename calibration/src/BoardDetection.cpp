#include <cw/calibration/BoardDetection.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cw/core/Error.h>

#include "GrayImageFile.h"

namespace cw::calibration {
namespace {

// Calibration wants every corner it can get at full accuracy, and time is no concern: no
// decimation, and only confident decodes (a false id on the board would be an outlier, or a
// "seen twice" error).
tracking::AprilTagDetectorSettings calibrationDetectorSettings(const BoardSpec& board) {
    tracking::AprilTagDetectorSettings settings;
    settings.threads = 2;
    settings.quadDecimate = 1.0f;
    settings.quadSigma = 0.0f;
    settings.refineEdges = true;
    settings.maxHamming = 1;
    settings.minDecisionMargin = 15.0f;
    settings.borderCells = board.borderCells();
    return settings;
}

// The largest cornerSubPix half-window for a tag: the window must not reach the next edge seen
// from the corner, which is the inner edge of the black border, borderCells code cells away
// (a tag36h11 black square spans 6 + 2 * borderCells cells).
int refinementHalfWindow_px(const tracking::AprilTagDetection& tag, int borderCells) {
    double edge_px = 1e9;
    for (std::size_t i = 0; i < 4; ++i) edge_px = std::min(edge_px, glm::length(tag.corners_px[i] - tag.corners_px[(i + 1) % 4]));
    const double cell_px = edge_px / (6.0 + 2.0 * borderCells);
    return std::min(8, static_cast<int>(0.75 * borderCells * cell_px));
}

double bilinear(const cv::Mat& gray, cv::Point2d p) {
    const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
    if (x < 0 || y < 0 || x + 1 >= gray.cols || y + 1 >= gray.rows) return -1.0;
    const double fx = p.x - x, fy = p.y - y;
    const auto at = [&](int row, int column) { return static_cast<double>(gray.at<std::uint8_t>(row, column)); };
    return (1 - fy) * ((1 - fx) * at(y, x) + fx * at(y, x + 1)) + fy * ((1 - fx) * at(y + 1, x) + fx * at(y + 1, x + 1));
}

// The tag's corners as the intersections of lines fitted to the middle half of each side of its
// black square. libapriltag fits whole sides, and where an AprilGrid's small squares touch the
// tag corners its lines bend towards them (corners off by a few pixels, too far for
// cornerSubPix to recover); the middle of a side sees only the dark-to-light step. A side
// without enough clear edge points keeps libapriltag's corners.
std::array<cv::Point2d, 4> cornersFromSideMiddles(const cv::Mat& gray, const tracking::AprilTagDetection& tag, int borderCells) {
    std::array<cv::Point2d, 4> corners;
    for (std::size_t i = 0; i < 4; ++i) corners[i] = {tag.corners_px[i].x, tag.corners_px[i].y};
    const cv::Point2d centre = (corners[0] + corners[1] + corners[2] + corners[3]) * 0.25;
    std::array<cv::Vec4f, 4> lines;  // (direction, point) of side i: corner i to corner i + 1
    for (std::size_t i = 0; i < 4; ++i) {
        const cv::Point2d a = corners[i], b = corners[(i + 1) % 4];
        const double length_px = cv::norm(b - a);
        const double cell_px = length_px / (6.0 + 2.0 * borderCells);
        const cv::Point2d along = (b - a) / length_px;
        cv::Point2d outward(along.y, -along.x);
        if (outward.dot(a - centre) < 0) outward = -outward;
        const double reach_px = std::clamp(cell_px, 1.5, 3.0);
        std::vector<cv::Point2f> edge;
        for (double t = 0.25 * length_px; t <= 0.75 * length_px; t += 0.5) {
            const cv::Point2d base = a + along * t;
            // The strongest dark-to-light step across the side, to a quarter pixel, then a parabola.
            double best = 0.0, bestAt = 0.0, before = 0.0, after = 0.0;
            constexpr double kStep = 0.25;
            for (double offset = -reach_px; offset <= reach_px; offset += kStep) {
                const double inner = bilinear(gray, base + outward * (offset - 0.5)), outer = bilinear(gray, base + outward * (offset + 0.5));
                if (inner < 0 || outer < 0) continue;
                if (outer - inner > best) {
                    best = outer - inner, bestAt = offset;
                    before = bilinear(gray, base + outward * (offset - kStep + 0.5)) - bilinear(gray, base + outward * (offset - kStep - 0.5));
                    after = bilinear(gray, base + outward * (offset + kStep + 0.5)) - bilinear(gray, base + outward * (offset + kStep - 0.5));
                }
            }
            if (best < 15.0) continue;  // grey levels: no clear edge here
            const double curvature = before - 2 * best + after;
            const double shift = curvature < 0 ? std::clamp(0.5 * (before - after) / curvature * kStep, -kStep, kStep) : 0.0;
            const cv::Point2d point = base + outward * (bestAt + shift);
            edge.emplace_back(static_cast<float>(point.x), static_cast<float>(point.y));
        }
        if (edge.size() < 6) return corners;
        cv::fitLine(edge, lines[i], cv::DIST_HUBER, 0, 0.01, 0.01);
    }
    std::array<cv::Point2d, 4> fitted;
    for (std::size_t i = 0; i < 4; ++i) {
        const cv::Vec4f& p = lines[(i + 3) % 4];  // the side ending at corner i
        const cv::Vec4f& q = lines[i];            // the side starting at it
        const double denominator = p[0] * q[1] - p[1] * q[0];
        if (std::abs(denominator) < 1e-3) return corners;
        const double s = ((q[2] - p[2]) * q[1] - (q[3] - p[3]) * q[0]) / denominator;
        fitted[i] = {p[2] + s * p[0], p[3] + s * p[1]};
        const double cell_px = cv::norm(corners[(i + 1) % 4] - corners[i]) / (6.0 + 2.0 * borderCells);
        if (cv::norm(fitted[i] - corners[i]) > 2.5 * cell_px) return corners;  // a line locked onto something else
    }
    return fitted;
}

// cornerSubPix may move a corner this far from the side-line intersection; beyond it, it has
// found the corner of an AprilGrid's small square next to the tag (low-resolution junctions).
constexpr double kMaxRefinement_px = 1.5;

cv::Mat matOf(const tracking::GrayImageView& image) {
    return cv::Mat(image.height_px, image.width_px, CV_8UC1, const_cast<std::uint8_t*>(image.pixels),
                   static_cast<std::size_t>(image.stride_bytes));
}

}  // namespace

struct BoardDetector::Impl {
    BoardSpec board;
    std::map<std::pair<int, int>, BoardPoint> points;  // by (id, corner)
    std::optional<tracking::AprilTagDetector> tags;     // tag boards only

    BoardView detectTags(const tracking::GrayImageView& image, BoardView view);
    BoardView detectChessboard(const tracking::GrayImageView& image, BoardView view) const;
};

BoardDetector::BoardDetector(BoardSpec board) : m_impl(std::make_unique<Impl>()) {
    m_impl->board = std::move(board);
    for (const BoardPoint& point : boardPoints(m_impl->board)) m_impl->points[{point.id, point.corner}] = point;
    if (m_impl->board.kind != BoardKind::Chessboard) m_impl->tags.emplace(calibrationDetectorSettings(m_impl->board));
}

BoardDetector::~BoardDetector() = default;
BoardDetector::BoardDetector(BoardDetector&&) noexcept = default;
BoardDetector& BoardDetector::operator=(BoardDetector&&) noexcept = default;

const BoardSpec& BoardDetector::board() const noexcept { return m_impl->board; }

BoardView BoardDetector::detect(const tracking::GrayImageView& image, std::string_view name) {
    BoardView view;
    view.name = std::string(name);
    view.width_px = image.width_px;
    view.height_px = image.height_px;
    if (image.width_px <= 0 || image.height_px <= 0 || !image.pixels) return view;
    if (m_impl->board.kind == BoardKind::Chessboard) return m_impl->detectChessboard(image, std::move(view));
    return m_impl->detectTags(image, std::move(view));
}

BoardView BoardDetector::detectFile(const std::filesystem::path& path) {
    const cv::Mat gray = detail::readGrayImage(path);
    const tracking::GrayImageView image{gray.cols, gray.rows, static_cast<int>(gray.step[0]), gray.data};
    return detect(image, path.string());
}

BoardView BoardDetector::Impl::detectTags(const tracking::GrayImageView& image, BoardView view) {
    std::map<int, tracking::AprilTagDetection> found;
    for (const tracking::AprilTagDetection& tag : tags->detect(image)) {
        if (!points.contains({tag.id, 0})) continue;
        if (!found.try_emplace(tag.id, tag).second)
            throw Error(view.name, "tag id " + std::to_string(tag.id) + " of board '" + board.text +
                                       "' seen twice (a second board or a reflection in view?)");
    }
    const cv::Mat gray = matOf(image);
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 0.01);
    for (const auto& [id, tag] : found) {
        std::vector<cv::Point2f> corners;
        for (const cv::Point2d& corner : cornersFromSideMiddles(gray, tag, board.borderCells()))
            corners.emplace_back(static_cast<float>(corner.x), static_cast<float>(corner.y));
        const int halfWindow = refinementHalfWindow_px(tag, board.borderCells());
        // Below 2 px the window holds too few gradients to do better than the side lines.
        if (halfWindow >= 2) {
            std::vector<cv::Point2f> refined = corners;
            cv::cornerSubPix(gray, refined, cv::Size(halfWindow, halfWindow), cv::Size(-1, -1), criteria);
            // A corner that wandered further locked onto another feature: keep the line fit.
            for (std::size_t i = 0; i < corners.size(); ++i)
                if (cv::norm(refined[i] - corners[i]) <= kMaxRefinement_px) corners[i] = refined[i];
        }
        for (int corner = 0; corner < 4; ++corner)
            view.corners.push_back({points.at({id, corner}), glm::dvec2(corners[static_cast<std::size_t>(corner)].x,
                                                                        corners[static_cast<std::size_t>(corner)].y)});
    }
    view.tagCount = static_cast<int>(found.size());
    return view;
}

BoardView BoardDetector::Impl::detectChessboard(const tracking::GrayImageView& image, BoardView view) const {
    const cv::Mat gray = matOf(image);
    const cv::Size pattern(board.cols, board.rows);
    std::vector<cv::Point2f> corners;
    bool seen = false;
    try {
        seen = cv::findChessboardCornersSB(gray, pattern, corners, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
        if (!seen) {
            // The sector-based detector wants a clear quiet zone; the classic one copes with
            // some boards it misses.
            seen = cv::findChessboardCorners(gray, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
            if (seen)
                cv::cornerSubPix(gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
                                 cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 0.01));
        }
    } catch (const cv::Exception&) {
        seen = false;
    }
    if (!seen || corners.size() != static_cast<std::size_t>(board.rows * board.cols)) return view;
    // OpenCV lists the corners row by row, cols per row: the ids of boardPoints().
    for (std::size_t id = 0; id < corners.size(); ++id)
        view.corners.push_back({points.at({static_cast<int>(id), 0}), glm::dvec2(corners[id].x, corners[id].y)});
    return view;
}

}  // namespace cw::calibration
