// Footprints from loose edges (seed 001 §2: "basic graph algorithms for cycle detection").
//
// The rules, in order:
//  1. Endpoints within snapTolerance_m of each other (transitively) are one vertex at their mean.
//  2. Edges whose ends snapped together are dropped; edges drawn twice are kept once.
//  3. An edge is cut at every vertex lying within the tolerance of its interior (T-junctions,
//     undershoots onto a wall, collinear overlaps, which then merge as duplicates).
//  4. Edges that properly cross are cut at a new shared vertex (overshoots past a corner).
//  5. Every bounded face of the resulting planar graph is a loop. Edges on no loop (trees hanging
//     off, bridges) are dangling: reported, never part of a footprint.
//  6. A loop below minFootprintArea_m2 is a sliver: reported, not a footprint.
//  7. A connected group of loops lying inside a loop of another group is ambiguous (courtyard or
//     building in a courtyard?): by default both the outer loop and the inner loops are reported
//     and left out; NestedLoopRule::Holes or ::Separate decide it the one way or the other. Only
//     the innermost enclosing loop counts. A courtyard closed by several connected buildings is a
//     face like any other and becomes a footprint: the data cannot tell them apart.
//  8. Vertices within snapTolerance_m / 2 of the line through their neighbours are removed from
//     the outlines (the cut points of step 3 that turned out collinear).

#include <cw/generalization/repair.h>

#include "geometry/Box2.h"
#include "geometry/UniformGrid.h"
#include "geometry/predicates.h"
#include "repair/PlanarFaces.h"
#include "repair/SegmentGraph.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cw::generalization {
namespace {

using repair::Face;

using geometry::Box2;

// A uniform grid over the loops' boxes for point queries (which loops may contain this point?), with
// cells of about a loop's size: a point meets the few loops around it.
geometry::UniformGrid loopIndex(const std::vector<Box2>& boxes) {
    if (boxes.empty()) return {};
    Box2 all;
    double sumSide_m = 0.0;
    for (const Box2& box : boxes) {
        all.add(box);
        sumSide_m += std::max(box.max.x - box.min.x, box.max.y - box.min.y);
    }
    const Point2 extent = glm::max(all.max - all.min, Point2(1e-6));
    const double minCell_m = std::sqrt(extent.x * extent.y / (4.0 * static_cast<double>(boxes.size())));
    const double cell_m = std::max({sumSide_m / static_cast<double>(boxes.size()), minCell_m, 1e-6});
    return geometry::UniformGrid(geometry::GridCells(all.min, extent, cell_m, geometry::GridCells::kUncapped), boxes);
}

bool insideRing(Point2 p, const std::vector<std::uint32_t>& ring, const std::vector<Point2>& vertices) {
    bool inside = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
        if (geometry::rayCrossesEdge(p, vertices[ring[i]], vertices[ring[j]])) inside = !inside;
    return inside;
}

Ring ringOf(const Face& face, const std::vector<Point2>& vertices) {
    Ring ring;
    ring.reserve(face.vertices.size());
    for (const std::uint32_t v : face.vertices) ring.push_back(vertices[v]);
    return ring;
}

void removeRedundantVertices(Ring& ring, double tolerance_m, std::vector<Repair>& repairs) {
    bool changed = true;
    while (changed && ring.size() > 3) {
        changed = false;
        for (std::size_t i = 0; i < ring.size() && ring.size() > 3; ++i) {
            const Point2 prev = ring[(i + ring.size() - 1) % ring.size()];
            const Point2 next = ring[(i + 1) % ring.size()];
            const Point2 chord = next - prev;
            const double length = glm::length(chord);
            if (length <= 0.0) continue;
            const double along = glm::dot(ring[i] - prev, chord);
            if (along <= 0.0 || along >= length * length) continue;
            if (std::abs(geometry::orientation(prev, next, ring[i])) / length > tolerance_m) continue;
            repairs.push_back({RepairKind::RemovedRedundantVertex, ring[i], {}});
            ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
            changed = true;
        }
    }
}

}  // namespace

const char* nameOf(RepairKind kind) {
    switch (kind) {
        case RepairKind::RemovedZeroLength: return "removed zero-length edge";
        case RepairKind::MergedDuplicate: return "merged duplicate";
        case RepairKind::SplitAtTouch: return "cut at touch";
        case RepairKind::SplitAtCrossing: return "cut at crossing";
        case RepairKind::RemovedRedundantVertex: return "removed redundant vertex";
        case RepairKind::ExtendedStreet: return "extended street";
        case RepairKind::ManualJoin: return "manual join";
    }
    return "unknown";
}

const char* nameOf(AmbiguityKind kind) {
    switch (kind) {
        case AmbiguityKind::DanglingEdge: return "dangling edge";
        case AmbiguityKind::NestedLoop: return "nested loop";
        case AmbiguityKind::SliverLoop: return "sliver loop";
        case AmbiguityKind::DeadEndNearStreet: return "dead end near street";
        case AmbiguityKind::UnmatchedJoin: return "unmatched join";
    }
    return "unknown";
}

std::size_t RepairReport::count(RepairKind kind) const {
    return static_cast<std::size_t>(
        std::count_if(repairs.begin(), repairs.end(), [kind](const Repair& r) { return r.kind == kind; }));
}

std::size_t RepairReport::count(AmbiguityKind kind) const {
    return static_cast<std::size_t>(
        std::count_if(ambiguities.begin(), ambiguities.end(), [kind](const Ambiguity& a) { return a.kind == kind; }));
}

FootprintRepair repairFootprints(std::span<const LineSegment> edges, const RepairOptions& options) {
    FootprintRepair result;
    RepairReport& report = result.report;
    report.inputEdges = edges.size();
    const double tolerance_m = options.snapTolerance_m;
    repair::SegmentGraph graph = repair::snapEndpoints(edges, tolerance_m, report);
    repair::mergeDuplicates(graph, report, {});
    repair::splitAtTouches(graph, tolerance_m, report, {});
    repair::mergeDuplicates(graph, report, {});
    repair::splitAtCrossings(graph, tolerance_m, report, {});
    repair::mergeDuplicates(graph, report, {});
    const repair::PlanarFaces planar = repair::findFaces(graph);

    for (const std::uint32_t e : planar.danglingEdges) {
        const repair::GraphEdge& edge = graph.edges[e];
        report.ambiguities.push_back({AmbiguityKind::DanglingEdge,
                                      {graph.vertices[edge.a], graph.vertices[edge.b]},
                                      false,
                                      "edge on no loop"});
    }

    // The outline of each component is its one face of non-positive area.
    constexpr std::uint32_t kNone = 0xffffffffu;
    std::vector<std::uint32_t> outlineOf(planar.componentCount, kNone);
    std::vector<std::uint32_t> bounded;
    for (std::uint32_t f = 0; f < planar.faces.size(); ++f) {
        const Face& face = planar.faces[f];
        if (face.signedArea_m2 > 0.0) {
            bounded.push_back(f);
        } else if (outlineOf[face.component] == kNone ||
                   face.signedArea_m2 < planar.faces[outlineOf[face.component]].signedArea_m2) {
            outlineOf[face.component] = f;
        }
    }

    // Which loop (of another component) encloses each component, the innermost one.
    std::vector<Box2> boxes(bounded.size());
    for (std::size_t i = 0; i < bounded.size(); ++i)
        for (const std::uint32_t v : planar.faces[bounded[i]].vertices) boxes[i].add(graph.vertices[v]);
    const geometry::UniformGrid index = loopIndex(boxes);
    std::vector<std::uint32_t> enclosingOf(planar.componentCount, kNone);  // index into `bounded`
    std::vector<std::vector<std::uint32_t>> enclosedBy(bounded.size());     // components
    for (std::uint32_t c = 0; c < planar.componentCount; ++c) {
        if (outlineOf[c] == kNone) continue;
        const Point2 probe = graph.vertices[planar.faces[outlineOf[c]].vertices.front()];
        double smallest = std::numeric_limits<double>::max();
        for (const std::uint32_t i : index.itemsAt(probe)) {
            const Face& candidate = planar.faces[bounded[i]];
            if (candidate.component == c || !boxes[i].contains(probe)) continue;
            if (candidate.signedArea_m2 >= smallest || !insideRing(probe, candidate.vertices, graph.vertices)) continue;
            smallest = candidate.signedArea_m2;
            enclosingOf[c] = i;
        }
        if (enclosingOf[c] != kNone) enclosedBy[enclosingOf[c]].push_back(c);
    }

    const double redundant_m = 0.5 * tolerance_m;
    for (std::size_t i = 0; i < bounded.size(); ++i) {
        const Face& face = planar.faces[bounded[i]];
        Polygon footprint;
        footprint.outer = ringOf(face, graph.vertices);
        const bool inner = enclosingOf[face.component] != kNone;
        const bool outer = !enclosedBy[i].empty();
        if (face.signedArea_m2 < options.minFootprintArea_m2) {
            report.ambiguities.push_back({AmbiguityKind::SliverLoop, std::move(footprint.outer), true,
                                          "loop smaller than the minimum footprint area"});
            continue;
        }
        if (options.nestedLoops == NestedLoopRule::Report && (inner || outer)) {
            report.ambiguities.push_back({AmbiguityKind::NestedLoop, std::move(footprint.outer), true,
                                          inner ? "loop inside another loop: courtyard or building?"
                                                : "loop around other loops: courtyard or building?"});
            continue;
        }
        if (options.nestedLoops == NestedLoopRule::Holes) {
            // A loop inside is a courtyard, unless its enclosing loop is itself a courtyard.
            if (inner && enclosingOf[planar.faces[bounded[enclosingOf[face.component]]].component] == kNone) continue;
            for (const std::uint32_t c : enclosedBy[i]) {
                Ring hole = ringOf(planar.faces[outlineOf[c]], graph.vertices);
                removeRedundantVertices(hole, redundant_m, report.repairs);
                footprint.holes.push_back(std::move(hole));
            }
        }
        removeRedundantVertices(footprint.outer, redundant_m, report.repairs);
        result.footprints.push_back(std::move(footprint));
    }
    return result;
}

}  // namespace cw::generalization
