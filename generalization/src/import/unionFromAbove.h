#pragma once
// The footprint of 3D geometry seen from above, shared by the CityGML and CAD readers.

#include "ClipperConvert.h"

#include <algorithm>
#include <vector>

#include <polyclipping/clipper.hpp>

namespace cw::generalization::detail {

/// Gaps narrower than twice this close in a footprint: surfaces of one building that were
/// digitized separately meet only to within centimetres, which leaves sliver holes and
/// hair-thin separate parts in a plain union.
inline constexpr double kFootprintClosing_m = 0.05;

/// The union (non-zero rule) of counter-clockwise outer paths and clockwise holes, closed by
/// kFootprintClosing_m; polygons largest first.
inline std::vector<Polygon> unionFromAbove(const ClipperLib::Paths& paths) {
    if (paths.empty()) return {};
    ClipperLib::Clipper clipper;
    clipper.AddPaths(paths, ClipperLib::ptSubject, true);
    ClipperLib::Paths merged;
    clipper.Execute(ClipperLib::ctUnion, merged, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    const double delta = kFootprintClosing_m * kClipperUnitsPerMetre;
    ClipperLib::ClipperOffset grow(2.0);
    grow.AddPaths(merged, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    ClipperLib::Paths grown;
    grow.Execute(grown, delta);
    ClipperLib::ClipperOffset shrink(2.0);
    shrink.AddPaths(grown, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    ClipperLib::PolyTree tree;
    shrink.Execute(tree, -delta);
    std::vector<Polygon> polygons = polygonsFromTree(tree);
    std::sort(polygons.begin(), polygons.end(), [](const Polygon& a, const Polygon& b) { return area_m2(a) > area_m2(b); });
    return polygons;
}

}  // namespace cw::generalization::detail
