#include <cw/generalization/polygon.h>

#include <cmath>

namespace cw::generalization {
namespace {

// Accumulates the first moments of one ring relative to `origin` (keeps precision far from 0).
void accumulateMoments(const Ring& ring, Point2 origin, double sign, double& twiceArea, Point2& moment) {
    double ringArea = 0.0;
    Point2 ringMoment{0.0};
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Point2 a = ring[i] - origin;
        const Point2 b = ring[(i + 1) % n] - origin;
        const double cross = a.x * b.y - b.x * a.y;
        ringArea += cross;
        ringMoment += (a + b) * cross;
    }
    // Holes subtract whatever their orientation: make each ring's contribution sign * |area|.
    const double orientation = ringArea < 0.0 ? -1.0 : 1.0;
    twiceArea += sign * orientation * ringArea;
    moment += sign * orientation * ringMoment;
}

}  // namespace

double signedArea_m2(const Ring& ring) {
    double twiceArea = 0.0;
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Point2& a = ring[i];
        const Point2& b = ring[(i + 1) % n];
        twiceArea += (a.x - b.x) * (a.y + b.y);  // shoelace, shifted form: fewer cancellations far from the origin
    }
    return 0.5 * twiceArea;
}

double area_m2(const Polygon& polygon) {
    double area = std::abs(signedArea_m2(polygon.outer));
    for (const Ring& hole : polygon.holes) area -= std::abs(signedArea_m2(hole));
    return area;
}


Point2 centroidOf(const Polygon& polygon) {
    if (polygon.outer.empty()) return Point2{0.0};
    const Point2 origin = polygon.outer.front();
    double twiceArea = 0.0;
    Point2 moment{0.0};
    accumulateMoments(polygon.outer, origin, 1.0, twiceArea, moment);
    for (const Ring& hole : polygon.holes) accumulateMoments(hole, origin, -1.0, twiceArea, moment);
    if (std::abs(twiceArea) > 1e-12) return origin + moment / (3.0 * twiceArea);
    Point2 mean{0.0};
    for (const Point2& point : polygon.outer) mean += point;
    return mean / static_cast<double>(polygon.outer.size());
}

}  // namespace cw::generalization
