#pragma once
// Orientation and segment predicates of the generalization code (one for every sub-folder).
//
// Two kinds, chosen per use:
// - orientation() is the plain double value, for measures that compare it against a tolerance
//   (distance of a vertex from a chord, convex hulls of footprints): there an error of a few ulps is
//   far below the tolerance, so exactness would change nothing.
// - orientationSign(), segmentsCrossProperly() and segmentsIntersect() decide topology (is this a
//   crossing? does this polygon touch itself?), where a wrong sign cuts an edge that does not cross or
//   keeps a self-touching ring. They are exact: the double value decides when it is clear of its
//   rounding error, CGAL's exact predicate (Exact_predicates_inexact_constructions_kernel) otherwise,
//   so they cost about as much as the double test on ordinary input.

#include <cw/generalization/CityModel.h>

#include <algorithm>
#include <cmath>
#include <span>

namespace cw::generalization::geometry {

/// The z component of the cross product of two vectors (twice the signed area of the triangle they
/// span), in doubles.
inline double cross(Point2 u, Point2 v) { return u.x * v.y - u.y * v.x; }

/// Twice the signed area of triangle (a, b, c), in doubles: positive when c is left of a -> b. Its
/// sign may be wrong within rounding of 0; use orientationSign() where the sign decides topology.
inline double orientation(Point2 a, Point2 b, Point2 c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

namespace detail {
/// CGAL's exact orientation (1 left, -1 right, 0 collinear); 0 for non-finite input.
int exactOrientationSign(Point2 a, Point2 b, Point2 c);
}  // namespace detail

/// The exact sign of orientation(a, b, c): 1 when c is left of a -> b, -1 right, 0 collinear.
/// The double value is returned where it exceeds its rounding error (Shewchuk's bound for
/// orient2d, taken over |left| + |right|); otherwise CGAL decides exactly.
inline int orientationSign(Point2 a, Point2 b, Point2 c) {
    const double left = (b.x - a.x) * (c.y - a.y);
    const double right = (b.y - a.y) * (c.x - a.x);
    const double value = left - right;
    constexpr double kEpsilon = 0x1p-53;  // half an ulp of 1
    constexpr double kErrorBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;
    const double bound = kErrorBound * (std::abs(left) + std::abs(right));
    if (value > bound) return 1;
    if (-value > bound) return -1;
    return detail::exactOrientationSign(a, b, c);
}

/// The open segments a-b and c-d cross at one point interior to both (touching, end on the other
/// segment and collinear overlap do not count). Exact.
inline bool segmentsCrossProperly(Point2 a, Point2 b, Point2 c, Point2 d) {
    if (orientationSign(a, b, c) * orientationSign(a, b, d) >= 0) return false;
    return orientationSign(c, d, a) * orientationSign(c, d, b) < 0;
}

/// The closed segments p1-p2 and q1-q2 share at least one point: they cross, touch, or overlap
/// collinearly. Exact.
inline bool segmentsIntersect(Point2 p1, Point2 p2, Point2 q1, Point2 q2) {
    const int d1 = orientationSign(q1, q2, p1), d2 = orientationSign(q1, q2, p2);
    const int d3 = orientationSign(p1, p2, q1), d4 = orientationSign(p1, p2, q2);
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    // A point collinear with a segment lies on it exactly when it lies in the segment's box.
    auto onSegment = [](Point2 a, Point2 b, Point2 p) {
        return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
               p.y <= std::max(a.y, b.y);
    };
    return (d1 == 0 && onSegment(q1, q2, p1)) || (d2 == 0 && onSegment(q1, q2, p2)) ||
           (d3 == 0 && onSegment(p1, p2, q1)) || (d4 == 0 && onSegment(p1, p2, q2));
}

/// Where a crossing lies along a segment whose ends have the orientations `from` and `to` with
/// respect to the other segment (of opposite signs for a crossing): from / (from - to), clamped to
/// [0, 1], and 0.5 where the doubles cannot tell (both ends within rounding of the other line, which
/// the exact sign may still call a crossing).
inline double crossingParameter(double from, double to) {
    const double difference = from - to;
    if (difference == 0.0) return 0.5;
    return std::clamp(from / difference, 0.0, 1.0);
}

/// One step of the even-odd rule: the ray from `point` towards +x crosses edge a-b. Half-open in y,
/// so a vertex on the ray counts once. In doubles: points within rounding of the edge may go either
/// way, which callers that need a side demand a clearance for.
inline bool rayCrossesEdge(Point2 point, Point2 a, Point2 b) {
    return (a.y > point.y) != (b.y > point.y) && point.x < (b.x - a.x) * (point.y - a.y) / (b.y - a.y) + a.x;
}

/// Even-odd containment of `point` in a closed ring (the last vertex joins the first); a point on
/// an edge may go either way.
inline bool ringContains(std::span<const Point2> ring, Point2 point) {
    bool inside = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
        if (rayCrossesEdge(point, ring[i], ring[j])) inside = !inside;
    return inside;
}

}  // namespace cw::generalization::geometry
