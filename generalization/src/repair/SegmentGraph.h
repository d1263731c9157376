#pragma once
// The planar segment graph both repairs build: loose segments become edges between shared vertices,
// with duplicates merged and touches and crossings cut, so that every meeting of two lines is a
// vertex of both. Each step is a free function so that the footprint and street repairs can run the
// ones they need in the order they need (streets also extend dead ends in between).

#include <cw/generalization/repair.h>

#include "geometry/UniformGrid.h"

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace cw::generalization::repair {

struct GraphEdge {
    std::uint32_t a;
    std::uint32_t b;
    std::int64_t source;  ///< LineSegment::sourceId of the segment it came from
};

struct SegmentGraph {
    std::vector<Point2> vertices;
    std::vector<GraphEdge> edges;
};

/// Names a source for street reports ("street B"); empty for the bulk building repairs, which
/// then leave Repair::what empty.
using DescribeSource = std::function<std::string(std::int64_t source)>;

/// Endpoints within `tolerance_m` of each other (transitively) become one vertex at their mean;
/// edges whose ends snap together are dropped (RemovedZeroLength). Non-finite segments are skipped.
SegmentGraph snapEndpoints(std::span<const LineSegment> segments, double tolerance_m, RepairReport& report);

/// Keeps the first of the edges joining the same two vertices (MergedDuplicate for the others).
void mergeDuplicates(SegmentGraph& graph, RepairReport& report, const DescribeSource& describe);

/// Cuts every edge at the vertices lying within `tolerance_m` of its interior (SplitAtTouch):
/// T-junctions, undershoots onto a wall, and collinear overlaps (which mergeDuplicates then merges).
void splitAtTouches(SegmentGraph& graph, double tolerance_m, RepairReport& report, const DescribeSource& describe);

/// Cuts pairs of edges that properly cross at a shared new vertex (SplitAtCrossing); a crossing
/// within `tolerance_m` of an endpoint reuses that endpoint.
void splitAtCrossings(SegmentGraph& graph, double tolerance_m, RepairReport& report, const DescribeSource& describe);

/// A cut of edge `edge` at vertex `vertex`, `t` along it (0 at a, 1 at b).
struct EdgeCut {
    std::uint32_t edge;
    double t;
    std::uint32_t vertex;
};

/// Replaces every cut edge by its pieces between the cut vertices, keeping its source.
void applyCuts(SegmentGraph& graph, std::vector<EdgeCut> cuts);

/// The kernel's uniform grid over the edges, with cells of about an edge's length: each edge is filed
/// under the cells its segment, grown by pad_m, passes through (not its whole box, so a long diagonal
/// street fills a band of cells). Item ids are edge indices.
geometry::UniformGrid segmentGrid(const SegmentGraph& graph, double pad_m);

}  // namespace cw::generalization::repair
