// Rows of lots along a street: the per-district row styles (frontage, gaps, footprint kinds) and
// the walk that cuts a polyline into lots and tries a footprint on each.

#include "CityBuilder.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace cw::generalization::synthetic {

namespace {

/// Arc-length access to a polyline.
class Walker {
public:
    explicit Walker(const std::vector<Point2>& points) : m_points(points) {
        m_cumulative.reserve(points.size());
        double total = 0.0;
        m_cumulative.push_back(0.0);
        for (std::size_t k = 1; k < points.size(); ++k) {
            total += length(points[k] - points[k - 1]);
            m_cumulative.push_back(total);
        }
    }
    double total() const { return m_cumulative.back(); }
    Point2 at(double s, Point2& tangent) const {
        s = std::clamp(s, 0.0, total());
        auto it = std::upper_bound(m_cumulative.begin(), m_cumulative.end(), s);
        std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - m_cumulative.begin()));
        k = std::min(k, m_points.size() - 1);
        const double segmentLength = m_cumulative[k] - m_cumulative[k - 1];
        const double t = segmentLength > 0.0 ? (s - m_cumulative[k - 1]) / segmentLength : 0.0;
        tangent = normalized(m_points[k] - m_points[k - 1]);
        return m_points[k - 1] + t * (m_points[k] - m_points[k - 1]);
    }

private:
    const std::vector<Point2>& m_points;
    std::vector<double> m_cumulative;
};

}  // namespace

RowStyle CityBuilder::rowStyle(District type, double lotScale) const {
    RowStyle style;
    switch (type) {
    case District::Centre:
        style = {24.0 * lotScale, 42.0 * lotScale, 0.8, 0.8, true, {}, 0.0, 0.0};
        style.shape = [](Random& random, double w) {
            const double d = random.uniform(11.0, 15.0);
            if (w > 12.0 && random.chance(0.25))
                return lShape(w, d, random.uniform(5.0, 7.0), random.uniform(6.0, 12.0), random.chance(0.5));
            return rectShape(-w / 2.0, 0.0, w / 2.0, d);
        };
        break;
    case District::Suburb:
        style = {30.0 * lotScale, 48.0 * lotScale, 0.0, 0.0, false, {}, 0.14, 0.3};
        style.shape = [](Random& random, double lot) {
            // Detached houses and small apartment villas: the wider the lot, the bigger the house.
            const double w = std::clamp(lot * random.uniform(0.35, 0.5), std::min(8.0, lot - 4.0), lot - 4.0);
            const double d = std::min(w, random.uniform(9.0, 14.0));
            const double garden = random.uniform(3.0, 7.0);
            if (random.chance(0.15))
                return lShape(w, d, random.uniform(4.0, 5.0), random.uniform(4.0, 6.0), random.chance(0.5));
            Shape shape = rectShape(-w / 2.0, garden, w / 2.0, garden + d);
            return shape;
        };
        break;
    case District::Industrial:
        style = {35.0 * std::sqrt(lotScale),
                 100.0 * std::sqrt(lotScale),
                 8.0 * lotScale,
                 20.0 * lotScale,
                 false,
                 {},
                 0.0,
                 0.0};
        style.shape = [](Random& random, double w) {
            if (random.chance(0.2)) return rectShape(-std::min(w, 18.0) / 2.0, 0.0, std::min(w, 18.0) / 2.0, 12.0);
            const double d = random.uniform(25.0, 60.0);
            if (random.chance(0.2)) return lShape(w, d, w * 0.3, random.uniform(10.0, 25.0), random.chance(0.5));
            return rectShape(-w / 2.0, 0.0, w / 2.0, d);
        };
        break;
    default:  // Residential, and the frontage along parks
        style = {25.0 * lotScale, 42.0 * lotScale, 4.0 * lotScale, 12.0 * lotScale, false, {}, 0.0, 0.0};
        style.shape = [](Random& random, double w) {
            const double d = random.uniform(10.0, 14.0);
            const double pick = random.uniform();
            if (pick < 0.15) {
                const double slab = random.uniform(35.0, 60.0);
                return rectShape(-slab / 2.0, 0.0, slab / 2.0, random.uniform(10.0, 13.0));
            }
            if (pick < 0.35)
                return lShape(w, d, random.uniform(5.0, 8.0), random.uniform(6.0, 12.0), random.chance(0.5));
            if (pick < 0.47 && w >= 16.0) return uShape(w, d, random.uniform(5.0, 6.5), random.uniform(6.0, 10.0));
            return rectShape(-w / 2.0, 0.0, w / 2.0, d);
        };
        break;
    }
    return style;
}

void CityBuilder::placeRow(const std::vector<Point2>& polyline, double startOffset_m, double endOffset_m,
                           double setback_m, const RowStyle& style, Random& random, int group,
                           const Region* membership) {
    if (polyline.size() < 2) return;
    const Walker walker(polyline);
    const double available = walker.total() - startOffset_m - endOffset_m;
    if (available < style.frontageMin_m) return;
    std::vector<double> widths;
    std::vector<double> gaps;
    if (style.fill) {
        const double mean = 0.5 * (style.frontageMin_m + style.frontageMax_m);
        const int count =
            std::max(1, static_cast<int>(std::round((available + style.gapMin_m) / (mean + style.gapMin_m))));
        double sum = 0.0;
        for (int n = 0; n < count; ++n) {
            widths.push_back(random.uniform(0.75, 1.25));
            sum += widths.back();
        }
        const double usable = available - style.gapMin_m * (count - 1);
        for (double& w : widths) w *= usable / sum;
        gaps.assign(widths.size(), style.gapMin_m);
    } else {
        double used = 0.0;
        while (true) {
            const double w = random.uniform(style.frontageMin_m, style.frontageMax_m);
            if (used + w > available) break;
            const double gap = random.uniform(style.gapMin_m, style.gapMax_m);
            widths.push_back(w);
            gaps.push_back(gap);
            used += w + gap;
        }
        // Centre the row so both ends keep the same distance to the cross streets.
        startOffset_m += 0.5 * (available - (used - (gaps.empty() ? 0.0 : gaps.back())));
    }
    double s = startOffset_m;
    for (std::size_t n = 0; n < widths.size(); ++n) {
        const double w = widths[n];
        Point2 tangent;
        const Point2 p = walker.at(s + w / 2.0, tangent);
        Frame frame{p + setback_m * perpLeft(tangent), tangent, perpLeft(tangent)};
        Shape shape = style.shape(random, w);
        if (style.rotationChance > 0.0 && random.chance(style.rotationChance)) {
            // Rotate about the footprint's middle: turn the frame and move its origin to match.
            const double angle = random.uniform(-style.rotationJitter_rad, style.rotationJitter_rad);
            const LocalRect& body = shape.parts.front();
            const Point2 pivot{0.5 * (body.x0 + body.x1), 0.5 * (body.y0 + body.y1)};
            const Point2 pivotWorld = frame.map(pivot.x, pivot.y);
            const Point2 a = std::cos(angle) * frame.a + std::sin(angle) * frame.b;
            const Point2 b = perpLeft(a);
            frame = {pivotWorld - pivot.x * a - pivot.y * b, a, b};
        }
        tryPlace(shape, frame, group, membership);
        s += w + gaps[n];
    }
}

}  // namespace cw::generalization::synthetic
