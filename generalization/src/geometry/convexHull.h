#pragma once
// The convex hull of the generalization code (one for footprints in metres and for Clipper paths).

#include <algorithm>
#include <cstddef>
#include <vector>

namespace cw::generalization::geometry {

/// Andrew's monotone chain: the convex hull of `points`, counter-clockwise, without collinear
/// points. `less` orders the points lexicographically (x, then y); `orientation(o, a, b)` is twice
/// the signed area of (o, a, b). Fewer than three distinct points come back sorted, each once.
///
/// The orientation is the plain double one on purpose: the hulls stand for footprints (a roof's
/// rectangle, a coarse built-up area), where keeping or dropping a vertex that is collinear within
/// rounding changes nothing visible.
template <typename Point, typename Less, typename Orientation>
std::vector<Point> convexHull(std::vector<Point> points, Less less, Orientation orientation) {
    std::sort(points.begin(), points.end(), less);
    points.erase(std::unique(points.begin(), points.end()), points.end());
    if (points.size() < 3) return points;
    std::vector<Point> hull(2 * points.size());
    std::size_t k = 0;
    for (const Point& point : points) {  // lower chain
        while (k >= 2 && orientation(hull[k - 2], hull[k - 1], point) <= 0.0) --k;
        hull[k++] = point;
    }
    for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
        while (k >= lower && orientation(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
        hull[k++] = points[i];
    }
    hull.resize(k - 1);
    return hull;
}

}  // namespace cw::generalization::geometry
