#pragma once
// Point-to-segment distance of the generalization code (one for every sub-folder), in doubles: the
// callers compare it against tolerances and gaps of centimetres or more.

#include <cw/generalization/CityModel.h>

#include <algorithm>
#include <cmath>

namespace cw::generalization::geometry {

/// The point of the closed segment a-b nearest to `point` (a degenerate segment is its point).
inline Point2 closestPointOnSegment(Point2 point, Point2 a, Point2 b) {
    const Point2 ab = b - a;
    const double length2 = ab.x * ab.x + ab.y * ab.y;
    const double along = (point.x - a.x) * ab.x + (point.y - a.y) * ab.y;
    const double t = length2 > 0.0 ? std::clamp(along / length2, 0.0, 1.0) : 0.0;
    return a + t * ab;
}

/// Squared distance from `point` to the closed segment a-b.
inline double squaredDistanceToSegment(Point2 point, Point2 a, Point2 b) {
    const Point2 offset = point - closestPointOnSegment(point, a, b);
    return offset.x * offset.x + offset.y * offset.y;
}

/// Distance from `point` to the closed segment a-b.
inline double distanceToSegment(Point2 point, Point2 a, Point2 b) {
    return std::sqrt(squaredDistanceToSegment(point, a, b));
}

}  // namespace cw::generalization::geometry
