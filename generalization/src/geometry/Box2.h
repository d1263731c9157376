#pragma once
// The axis-aligned box of the generalization code (one for every sub-folder): closed, in the city
// frame, empty until something is added.
//
//     Box2 box = boundsOf(ring);          // or Box2::around(a, b) for a segment
//     if (box.expanded(gap_m).overlaps(other)) ...

#include <cw/generalization/CityModel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace cw::generalization::geometry {

/// A closed axis-aligned box (its edges belong to it). The default box is empty (min +inf, max
/// -inf): add() of a first point makes it that point, and an empty box overlaps and contains nothing.
struct Box2 {
    Point2 min{std::numeric_limits<double>::infinity()};
    Point2 max{-std::numeric_limits<double>::infinity()};

    /// The smallest box holding both points: a segment's box.
    static Box2 around(Point2 a, Point2 b) {
        Box2 box;
        box.add(a);
        box.add(b);
        return box;
    }

    bool empty() const { return !(min.x <= max.x && min.y <= max.y); }
    /// Both corners finite (a non-empty box of real coordinates).
    bool finite() const {
        return std::isfinite(min.x) && std::isfinite(min.y) && std::isfinite(max.x) && std::isfinite(max.y);
    }

    /// Grows the box to hold `point`.
    void add(Point2 point) {
        min = {std::min(min.x, point.x), std::min(min.y, point.y)};
        max = {std::max(max.x, point.x), std::max(max.y, point.y)};
    }
    /// Grows the box to hold `box` (the union's bounds); an empty box adds nothing.
    void add(const Box2& box) {
        if (box.empty()) return;
        add(box.min);
        add(box.max);
    }

    /// Grown by margin_m on every side (shrunk for a negative margin); an empty box stays empty.
    Box2 expanded(double margin_m) const {
        if (empty()) return *this;
        return {min - Point2{margin_m}, max + Point2{margin_m}};
    }

    /// The boxes share at least one point (touching edges count).
    bool overlaps(const Box2& other) const {
        return !empty() && !other.empty() && min.x <= other.max.x && other.min.x <= max.x && min.y <= other.max.y &&
               other.min.y <= max.y;
    }

    /// `point` lies in the box or on its edges.
    bool contains(Point2 point) const {
        return point.x >= min.x && point.x <= max.x && point.y >= min.y && point.y <= max.y;
    }

    /// Width and height (meaningless for an empty box).
    Point2 size() const { return max - min; }

    /// Squared distance from `point` to the box, 0 inside or on it.
    double squaredDistanceTo(Point2 point) const {
        const double dx = std::max({min.x - point.x, 0.0, point.x - max.x});
        const double dy = std::max({min.y - point.y, 0.0, point.y - max.y});
        return dx * dx + dy * dy;
    }
};

/// The box of a point sequence (a ring, a line); empty for none.
inline Box2 boundsOf(std::span<const Point2> points) {
    Box2 box;
    for (const Point2& point : points) box.add(point);
    return box;
}

}  // namespace cw::generalization::geometry
