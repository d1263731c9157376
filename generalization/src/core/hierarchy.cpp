#include "core/hierarchy.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace cw::generalization::core {

namespace {

// Only predicates are needed (the triangulation constructs no points): Epick is exact for them.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

struct Level {
    std::vector<std::uint32_t> members;                          // building indices
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  // local index pairs
};

// Triangulates one level and returns its edges and the next level.
Level triangulateAndVote(const std::vector<std::uint32_t>& members, const std::vector<Point2>& centreOfBuilding,
                         const IndexLess& lessSalient, std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
    // Group equal centres; the most salient member represents its group.
    std::vector<std::uint32_t> order(members.size());
    std::iota(order.begin(), order.end(), 0u);
    auto centre = [&](std::uint32_t local) { return centreOfBuilding[members[local]]; };
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        const Point2 pa = centre(a), pb = centre(b);
        return pa.x != pb.x ? pa.x < pb.x : (pa.y != pb.y ? pa.y < pb.y : a < b);
    });
    std::vector<std::pair<Kernel::Point_2, std::uint32_t>> sites;
    for (std::size_t i = 0; i < order.size();) {
        std::uint32_t representative = order[i];
        std::size_t j = i + 1;
        for (; j < order.size() && centre(order[j]) == centre(order[i]); ++j)
            if (lessSalient(members[representative], members[order[j]])) representative = order[j];
        sites.emplace_back(Kernel::Point_2(centre(order[i]).x, centre(order[i]).y), representative);
        i = j;
    }

    Delaunay triangulation;
    triangulation.insert(sites.begin(), sites.end());

    std::vector<std::vector<std::uint32_t>> neighbours(members.size());
    for (auto edge = triangulation.finite_edges_begin(); edge != triangulation.finite_edges_end(); ++edge) {
        const std::uint32_t a = edge->first->vertex(Delaunay::ccw(edge->second))->info();
        const std::uint32_t b = edge->first->vertex(Delaunay::cw(edge->second))->info();
        edges.emplace_back(std::min(a, b), std::max(a, b));
        neighbours[a].push_back(b);
        neighbours[b].push_back(a);
    }
    std::sort(edges.begin(), edges.end());

    std::vector<char> voted(members.size(), 0);
    for (const auto& site : sites) {
        std::uint32_t vote = site.second;
        for (std::uint32_t neighbour : neighbours[site.second])
            if (lessSalient(members[vote], members[neighbour])) vote = neighbour;
        voted[vote] = 1;
    }
    Level next;
    for (std::uint32_t local = 0; local < members.size(); ++local)
        if (voted[local]) next.members.push_back(members[local]);
    return next;
}

}  // namespace

IndexLess strictSalience(std::span<const double> score) {
    return [score](std::uint32_t a, std::uint32_t b) {
        if (a == b) return false;
        if (score[a] != score[b]) return score[a] < score[b];
        return a < b;
    };
}

LandmarkHierarchy buildLandmarkHierarchy(const std::vector<std::uint32_t>& level0,
                                         const std::vector<Point2>& centreOfBuilding, const IndexLess& lessSalient) {
    LandmarkHierarchy hierarchy;
    if (level0.empty()) return hierarchy;
    std::vector<std::uint32_t> current = level0;
    try {
        while (true) {
            hierarchy.levels.push_back(current);
            hierarchy.edges.emplace_back();
            if (current.size() <= 1) break;
            Level next = triangulateAndVote(current, centreOfBuilding, lessSalient, hierarchy.edges.back());
            // A strict total order always shrinks the level; the check only guards a broken comparator.
            if (next.members.empty() || next.members.size() >= current.size()) break;
            current = std::move(next.members);
        }
    } catch (const CGAL::Failure_exception& error) {
        throw std::runtime_error("landmark hierarchy failed in CGAL: " + error.message());
    }
    return hierarchy;
}

std::vector<LevelSpread> measureSpread(const LandmarkHierarchy& hierarchy, const std::vector<Point2>& centreOfBuilding,
                                       double area_m2) {
    std::vector<LevelSpread> spread(hierarchy.levels.size());
    for (std::size_t level = 0; level < hierarchy.levels.size(); ++level) {
        const auto& members = hierarchy.levels[level];
        spread[level].landmarks = members.size();
        if (level > 0 && !members.empty()) spread[level].reduction = double(hierarchy.levels[level - 1].size()) / members.size();
        if (members.size() < 2 || !(area_m2 > 0.0)) continue;
        // Members without an edge share a centre with their level's representative: distance 0.
        std::vector<double> nearest_m(members.size(), std::numeric_limits<double>::infinity());
        for (const auto& [a, b] : hierarchy.edges[level]) {
            const double d = std::hypot(centreOfBuilding[members[a]].x - centreOfBuilding[members[b]].x,
                                        centreOfBuilding[members[a]].y - centreOfBuilding[members[b]].y);
            nearest_m[a] = std::min(nearest_m[a], d);
            nearest_m[b] = std::min(nearest_m[b], d);
        }
        double sum_m = 0.0;
        for (double d : nearest_m) sum_m += std::isfinite(d) ? d : 0.0;
        const double expected_m = 0.5 * std::sqrt(area_m2 / members.size());
        spread[level].clarkEvans = sum_m / members.size() / expected_m;
    }
    return spread;
}

std::vector<DynamicPick> pickDynamicLandmarks(const LandmarkHierarchy& hierarchy,
                                              const std::vector<Point2>& centreOfBuilding, int maxCount) {
    std::vector<DynamicPick> picks;
    if (hierarchy.levels.empty() || maxCount <= 0) return picks;
    std::size_t chosen = hierarchy.levels.size() - 1;
    for (std::size_t level = 0; level < hierarchy.levels.size(); ++level)
        if (hierarchy.levels[level].size() <= static_cast<std::size_t>(maxCount)) {
            chosen = level;
            break;
        }
    if (hierarchy.levels[chosen].size() > static_cast<std::size_t>(maxCount)) return picks;
    for (std::uint32_t building : hierarchy.levels[chosen]) {
        DynamicPick pick;
        pick.building = building;
        for (std::size_t level = chosen; level < hierarchy.levels.size(); ++level) {
            const auto& members = hierarchy.levels[level];
            const auto it = std::find(members.begin(), members.end(), building);
            if (it == members.end()) break;  // levels are nested: absent here means absent above
            pick.topLevel = static_cast<int>(level);
            // Match edges by centre, not by index: a landmark sharing its centre with a more salient
            // one has no vertex of its own and borrows the neighbours of that vertex.
            const Point2 own = centreOfBuilding[building];
            double farthest = 0.0;
            bool hasNeighbour = false;
            for (const auto& [a, b] : hierarchy.edges[level]) {
                const Point2 pa = centreOfBuilding[members[a]];
                const Point2 pb = centreOfBuilding[members[b]];
                if (pa != own && pb != own) continue;
                const Point2 d = (pa == own ? pb : pa) - own;
                farthest = std::max(farthest, std::sqrt(d.x * d.x + d.y * d.y));
                hasNeighbour = true;
            }
            if (hasNeighbour) pick.dEnd_m = farthest;
        }
        picks.push_back(pick);
    }
    return picks;
}

}  // namespace cw::generalization::core
