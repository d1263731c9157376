#include "geometry/predicates.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace cw::generalization::geometry::detail {

int exactOrientationSign(Point2 a, Point2 b, Point2 c) {
    using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
    for (const Point2& p : {a, b, c})
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) return 0;
    const CGAL::Orientation sign =
        CGAL::orientation(Kernel::Point_2(a.x, a.y), Kernel::Point_2(b.x, b.y), Kernel::Point_2(c.x, c.y));
    return sign == CGAL::LEFT_TURN ? 1 : sign == CGAL::RIGHT_TURN ? -1 : 0;
}

}  // namespace cw::generalization::geometry::detail
