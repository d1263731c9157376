// The facade quad from line segments and vanishing points (FacadeQuad.h).

#include <cw/textures/FacadeQuad.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace cw::textures {
namespace {

// Large enough to hold a facade's edges, small enough for LSD to take well under a second.
constexpr double kWorkingSide_px = 1200.0;
// Segments shorter than this share of the working image's larger side (about 10 px) do not vote:
// noise and texture. Longer ones must count, since LSD breaks a facade's edges where window rows
// and mullions meet them (on a glass-block facade, every 20 px or so).
constexpr double kMinSegmentShare = 0.008;
// How far from vertical (or horizontal) a segment may lean and still belong to that family.
constexpr double kVerticalFamily_deg = 30.0;
constexpr double kHorizontalFamily_deg = 40.0;
// A segment supports a vanishing point when it points at it within this angle.
constexpr double kInlierAngle_deg = 1.5;
constexpr int kRansacIterations = 600;
// Bin width and peak separation of the line histogram, in working pixels.
constexpr double kLineBin_px = 1.0;
constexpr double kLineSeparation_px = 6.0;
// A strong line has at least this share of the family's strongest line's support.
constexpr double kStrongShare = 1.0 / 3.0;

// A segment in normalised coordinates (working pixels about the centre, divided by the larger side),
// where homogeneous products stay well conditioned.
struct Segment {
    cv::Vec3d line;  // a x + b y + c = 0, a^2 + b^2 = 1
    cv::Vec2d mid;
    cv::Vec2d dir;   // unit
    double length = 0.0;
};

cv::Vec3d homogeneous(const cv::Vec2d& p) { return {p[0], p[1], 1.0}; }

// The sine of the angle between the segment and the direction from its middle to `vanishing`.
double misalignment(const Segment& s, const cv::Vec3d& vanishing) {
    const cv::Vec2d toward(vanishing[0] - s.mid[0] * vanishing[2], vanishing[1] - s.mid[1] * vanishing[2]);
    const double norm = std::hypot(toward[0], toward[1]);
    if (norm < 1e-12) return 1.0;
    return std::abs(s.dir[0] * toward[1] - s.dir[1] * toward[0]) / norm;
}

double support(const std::vector<Segment>& family, const cv::Vec3d& vanishing, double maxSine) {
    double total = 0.0;
    for (const Segment& s : family)
        if (misalignment(s, vanishing) < maxSine) total += s.length;
    return total;
}

// The point nearest every inlier's line (weighted by length): the smallest eigenvector of
// sum w l l^T, a unit homogeneous vector, so a vanishing point at infinity is no special case.
cv::Vec3d refineVanishing(const std::vector<Segment>& family, cv::Vec3d vanishing, double maxSine) {
    for (int round = 0; round < 3; ++round) {
        cv::Matx33d scatter = cv::Matx33d::zeros();
        for (const Segment& s : family)
            if (misalignment(s, vanishing) < maxSine) scatter += s.length * (s.line * s.line.t());
        cv::Mat values, vectors;
        cv::eigen(cv::Mat(scatter), values, vectors);
        vanishing = cv::Vec3d(vectors.at<double>(2, 0), vectors.at<double>(2, 1), vectors.at<double>(2, 2));
    }
    return vanishing;
}

// RANSAC over pairs of the longest segments (the long ones are the building's, the short ones
// texture), with a fixed seed: the same photo always gets the same proposal.
std::optional<cv::Vec3d> vanishingPoint(std::vector<Segment> family) {
    if (family.size() < 2) return std::nullopt;
    std::sort(family.begin(), family.end(), [](const Segment& a, const Segment& b) { return a.length > b.length; });
    const int candidates = static_cast<int>(std::min<std::size_t>(family.size(), 150));
    const double maxSine = std::sin(kInlierAngle_deg * std::numbers::pi / 180.0);
    cv::RNG random(0x5eed);
    cv::Vec3d best(0.0, 0.0, 0.0);
    double bestSupport = -1.0;
    for (int i = 0; i < kRansacIterations; ++i) {
        const int a = random.uniform(0, candidates), b = random.uniform(0, candidates);
        if (a == b) continue;
        cv::Vec3d hypothesis = family[static_cast<std::size_t>(a)].line.cross(family[static_cast<std::size_t>(b)].line);
        const double norm = cv::norm(hypothesis);
        if (norm < 1e-12) continue;
        hypothesis /= norm;
        const double score = support(family, hypothesis, maxSine);
        if (score > bestSupport) {
            bestSupport = score;
            best = hypothesis;
        }
    }
    if (bestSupport <= 0.0) return std::nullopt;
    return refineVanishing(family, best, maxSine);
}

// The lines of one family as positions along a reference line (the image's middle row for
// verticals, its middle column for horizontals), each with the segment length behind it.
struct LineCandidate {
    double position = 0.0;
    double support = 0.0;
};

double positionOn(const cv::Vec3d& line, bool vertical) {
    // The middle row y = 0 is (0, 1, 0), the middle column x = 0 is (1, 0, 0).
    const cv::Vec3d crossing = line.cross(vertical ? cv::Vec3d(0, 1, 0) : cv::Vec3d(1, 0, 0));
    return (vertical ? crossing[0] : crossing[1]) / crossing[2];
}

cv::Vec3d lineAt(const cv::Vec3d& vanishing, double position, bool vertical) {
    const cv::Vec3d point = vertical ? cv::Vec3d(position, 0.0, 1.0) : cv::Vec3d(0.0, position, 1.0);
    return point.cross(vanishing);
}

std::vector<LineCandidate> strongLines(const std::vector<Segment>& family, const cv::Vec3d& vanishing, bool vertical,
                                       double px) {
    const double maxSine = std::sin(kInlierAngle_deg * std::numbers::pi / 180.0);
    struct Vote {
        double position, length;
    };
    std::vector<Vote> votes;
    for (const Segment& s : family) {
        if (misalignment(s, vanishing) >= maxSine) continue;
        const double position = positionOn(homogeneous(s.mid).cross(vanishing), vertical);
        if (std::isfinite(position) && std::abs(position) < 4.0) votes.push_back({position, s.length});
    }
    if (votes.empty()) return {};
    // A histogram, smoothed over a few bins so that an edge's two sides (LSD finds a thin line
    // twice) and noise in its position add up, then its local maxima.
    const double bin = kLineBin_px * px;
    const int bins = static_cast<int>(std::ceil(8.0 / bin));
    std::vector<double> histogram(static_cast<std::size_t>(bins), 0.0);
    const auto binOf = [&](double position) { return std::clamp(static_cast<int>((position + 4.0) / bin), 0, bins - 1); };
    constexpr int spread = 2;  // bins of smoothing either side
    for (const Vote& vote : votes)
        for (int d = -spread; d <= spread; ++d) {
            const int at = binOf(vote.position) + d;
            if (at >= 0 && at < bins) histogram[static_cast<std::size_t>(at)] += vote.length * std::exp(-0.5 * d * d);
        }
    const int separation = static_cast<int>(std::ceil(kLineSeparation_px / kLineBin_px));
    std::vector<LineCandidate> peaks;
    for (int i = 0; i < bins; ++i) {
        const double value = histogram[static_cast<std::size_t>(i)];
        if (value <= 0.0) continue;
        bool maximum = true;
        for (int d = -separation; d <= separation && maximum; ++d) {
            const int at = i + d;
            if (d == 0 || at < 0 || at >= bins) continue;
            const double other = histogram[static_cast<std::size_t>(at)];
            maximum = value > other || (value == other && d > 0);
        }
        if (!maximum) continue;
        // The peak's position: the length-weighted mean of the votes near it, finer than a bin.
        double sum = 0.0, weight = 0.0;
        for (const Vote& vote : votes)
            if (std::abs(binOf(vote.position) - i) <= spread) {
                sum += vote.position * vote.length;
                weight += vote.length;
            }
        peaks.push_back({weight > 0.0 ? sum / weight : (i + 0.5) * bin - 4.0, value});
    }
    const double strongest = std::max_element(peaks.begin(), peaks.end(), [](auto& a, auto& b) { return a.support < b.support; })->support;
    std::erase_if(peaks, [&](const LineCandidate& c) { return c.support < kStrongShare * strongest; });
    return peaks;  // by position
}

// The two lines that bound the quad: the outermost, or the nearest on either side of `click`.
std::optional<std::pair<double, double>> bounds(const std::vector<LineCandidate>& lines, std::optional<double> click) {
    if (lines.size() < 2) return std::nullopt;
    if (!click) return std::pair{lines.front().position, lines.back().position};
    std::optional<double> before, after;
    for (const LineCandidate& line : lines) {
        if (line.position < *click) before = line.position;
        else if (!after) after = line.position;
    }
    if (!before || !after) return std::nullopt;
    return std::pair{*before, *after};
}

}  // namespace

bool isClockwiseConvexQuad(const Quad_px& corners_px) noexcept {
    for (std::size_t i = 0; i < 4; ++i) {
        const glm::dvec2 a = corners_px[(i + 1) % 4] - corners_px[i], b = corners_px[(i + 2) % 4] - corners_px[(i + 1) % 4];
        if (!(a.x * b.y - a.y * b.x > 0.0)) return false;
    }
    return true;
}

std::optional<FacadeQuadProposal> proposeFacadeQuad(const PhotoPixels& photo, std::optional<glm::dvec2> click_px) {
    if (photo.width_px < 16 || photo.height_px < 16) return std::nullopt;
    const cv::Mat rgba(photo.height_px, photo.width_px, CV_8UC4, const_cast<std::uint8_t*>(photo.rgba.data()));
    cv::Mat grey;
    cv::cvtColor(rgba, grey, cv::COLOR_RGBA2GRAY);
    const double scale = std::min(1.0, kWorkingSide_px / std::max(photo.width_px, photo.height_px));
    if (scale < 1.0) cv::resize(grey, grey, cv::Size(), scale, scale, cv::INTER_AREA);

    std::vector<cv::Vec4f> found;
    cv::createLineSegmentDetector(cv::LSD_REFINE_STD)->detect(grey, found);
    // Working pixels (x, y) to normalised coordinates and back.
    const double side = std::max(grey.cols, grey.rows);
    const cv::Vec2d centre(0.5 * (grey.cols - 1), 0.5 * (grey.rows - 1));
    const auto normalised = [&](double x, double y) { return cv::Vec2d((x - centre[0]) / side, (y - centre[1]) / side); };
    std::vector<Segment> verticals, horizontals;
    int voting = 0;
    for (const cv::Vec4f& f : found) {
        const cv::Vec2d a = normalised(f[0], f[1]), b = normalised(f[2], f[3]);
        const cv::Vec2d d = b - a;
        const double length = std::hypot(d[0], d[1]);
        if (length < kMinSegmentShare) continue;
        Segment s;
        s.length = length;
        s.dir = d / length;
        s.mid = 0.5 * (a + b);
        s.line = homogeneous(a).cross(homogeneous(b));
        s.line /= std::hypot(s.line[0], s.line[1]);
        const double fromHorizontal_deg = std::atan2(std::abs(d[1]), std::abs(d[0])) * 180.0 / std::numbers::pi;
        ++voting;
        if (fromHorizontal_deg > 90.0 - kVerticalFamily_deg) verticals.push_back(s);
        else if (fromHorizontal_deg < kHorizontalFamily_deg) horizontals.push_back(s);
    }
    const std::optional<cv::Vec3d> vertical = vanishingPoint(verticals);
    const std::optional<cv::Vec3d> horizontal = vanishingPoint(horizontals);
    if (!vertical || !horizontal) return std::nullopt;

    const double px = 1.0 / side;  // one working pixel in normalised units
    std::optional<cv::Vec2d> click;
    if (click_px) click = normalised((click_px->x + 0.5) * scale - 0.5, (click_px->y + 0.5) * scale - 0.5);
    const auto clickOn = [&](const cv::Vec3d& vanishing, bool isVertical) -> std::optional<double> {
        if (!click) return std::nullopt;
        return positionOn(homogeneous(*click).cross(vanishing), isVertical);
    };
    const auto sides = bounds(strongLines(verticals, *vertical, true, px), clickOn(*vertical, true));
    const auto rows = bounds(strongLines(horizontals, *horizontal, false, px), clickOn(*horizontal, false));
    if (!sides || !rows) return std::nullopt;
    const cv::Vec3d left = lineAt(*vertical, sides->first, true), right = lineAt(*vertical, sides->second, true);
    const cv::Vec3d top = lineAt(*horizontal, rows->first, false), bottom = lineAt(*horizontal, rows->second, false);

    // Back to full-resolution pixel centres: a working pixel covers 1/scale photo pixels.
    const auto toPhoto = [&](const cv::Vec3d& a, const cv::Vec3d& b) {
        const cv::Vec3d p = a.cross(b);
        const double x = p[0] / p[2] * side + centre[0], y = p[1] / p[2] * side + centre[1];
        return glm::dvec2((x + 0.5) / scale - 0.5, (y + 0.5) / scale - 0.5);
    };
    FacadeQuadProposal proposal;
    proposal.corners_px = {toPhoto(top, left), toPhoto(top, right), toPhoto(bottom, right), toPhoto(bottom, left)};
    if (!isClockwiseConvexQuad(proposal.corners_px)) return std::nullopt;
    const auto vanishingInPhoto = [&](const cv::Vec3d& v) {
        // x_photo = ((x_n side + c) + 0.5) / scale - 0.5, homogeneous in v's z.
        const double w = v[2];
        return glm::dvec3(((v[0] * side + centre[0] * w) + 0.5 * w) / scale - 0.5 * w,
                          ((v[1] * side + centre[1] * w) + 0.5 * w) / scale - 0.5 * w, w);
    };
    proposal.verticalVanishing_px = vanishingInPhoto(*vertical);
    proposal.horizontalVanishing_px = vanishingInPhoto(*horizontal);
    proposal.segmentCount = voting;
    return proposal;
}

}  // namespace cw::textures
