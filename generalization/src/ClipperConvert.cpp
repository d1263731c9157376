#include "ClipperConvert.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace cw::generalization {

ClipperLib::IntPoint toClipper(Point2 point) {
    return {static_cast<ClipperLib::cInt>(std::llround(point.x * kClipperUnitsPerMetre)),
            static_cast<ClipperLib::cInt>(std::llround(point.y * kClipperUnitsPerMetre))};
}

Point2 fromClipper(const ClipperLib::IntPoint& point) {
    return {static_cast<double>(point.X) / kClipperUnitsPerMetre, static_cast<double>(point.Y) / kClipperUnitsPerMetre};
}

ClipperLib::Path toClipperPath(const Ring& ring) {
    ClipperLib::Path path;
    path.reserve(ring.size());
    for (const Point2& point : ring) {
        const ClipperLib::IntPoint converted = toClipper(point);
        if (path.empty() || path.back() != converted) path.push_back(converted);
    }
    if (path.size() > 1 && path.front() == path.back()) path.pop_back();
    return path;
}

void appendClipperPaths(const Polygon& polygon, ClipperLib::Paths& paths) {
    paths.push_back(toClipperPath(polygon.outer));
    for (const Ring& hole : polygon.holes) paths.push_back(toClipperPath(hole));
}

ClipperLib::Paths toClipperPaths(const Polygon& polygon) {
    ClipperLib::Paths paths;
    appendClipperPaths(polygon, paths);
    return paths;
}

namespace {

Ring ringFromPath(const ClipperLib::Path& path) {
    Ring ring;
    ring.reserve(path.size());
    for (const ClipperLib::IntPoint& point : path) ring.push_back(fromClipper(point));
    return ring;
}

void collectOuter(const ClipperLib::PolyNode& node, std::vector<Polygon>& out) {
    // node is an outer ring: its children are holes, their children outers again.
    Polygon polygon;
    polygon.outer = ringFromPath(node.Contour);
    if (signedArea_m2(polygon.outer) < 0.0) std::reverse(polygon.outer.begin(), polygon.outer.end());
    for (const ClipperLib::PolyNode* hole : node.Childs) {
        Ring ring = ringFromPath(hole->Contour);
        if (signedArea_m2(ring) > 0.0) std::reverse(ring.begin(), ring.end());
        polygon.holes.push_back(std::move(ring));
        for (const ClipperLib::PolyNode* island : hole->Childs) collectOuter(*island, out);
    }
    out.push_back(std::move(polygon));
}

}  // namespace

std::vector<Polygon> polygonsFromTree(const ClipperLib::PolyTree& tree) {
    std::vector<Polygon> polygons;
    for (const ClipperLib::PolyNode* outer : tree.Childs) collectOuter(*outer, polygons);
    return polygons;
}

std::vector<Polygon> polygonsFromPaths(const ClipperLib::Paths& paths) {
    ClipperLib::Clipper clipper;
    clipper.AddPaths(paths, ClipperLib::ptSubject, true);
    ClipperLib::PolyTree tree;
    clipper.Execute(ClipperLib::ctUnion, tree, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    return polygonsFromTree(tree);
}

geometry::Box2 boundsOf(const ClipperLib::Paths& paths) {
    geometry::Box2 box;
    for (const ClipperLib::Path& path : paths)
        for (const ClipperLib::IntPoint& point : path) box.add(fromClipper(point));
    return box;
}

}  // namespace cw::generalization
