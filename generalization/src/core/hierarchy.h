#pragma once
// Winter et al.'s landmark hierarchy as in seed §4.3 / Fig. 5: each vertex of the Delaunay
// triangulation of a level votes for the most salient of itself and its neighbours; the voted
// vertices form the next level, until one is left.
//
//     LandmarkHierarchy hierarchy = buildLandmarkHierarchy(localLandmarks, centreOfBuilding, strictSalience(score));

#include <cw/generalization/generalize.h>

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace cw::generalization::core {

/// A strict total order on building indices: true when a is less salient than b.
using IndexLess = std::function<bool(std::uint32_t a, std::uint32_t b)>;

/// Salience scores (indexed by building) as a strict total order: by score, ties broken by the
/// building index (the larger wins). A strict total order guarantees every level is smaller than
/// the one before (the least salient vertex of a level can win no vote). Keeps a reference to
/// `score`, which must outlive the order.
IndexLess strictSalience(std::span<const double> score);

/// levels[0] = level0 (in the given order); edges[l] are the Delaunay edges of level l as index
/// pairs into levels[l]. centreOfBuilding is indexed by building and must be finite for the members.
/// Landmarks sharing a centre share one vertex: the most salient of them stands for all (the others
/// would vote within the same neighbourhood, where it already wins, so they never rise). Collinear
/// centres triangulate to a chain. No landmarks: no levels; one: one level without edges.
LandmarkHierarchy buildLandmarkHierarchy(const std::vector<std::uint32_t>& level0,
                                         const std::vector<Point2>& centreOfBuilding, const IndexLess& lessSalient);

/// Each level's size, reduction and Clark-Evans ratio (LevelSpread) in a city of area_m2. A
/// landmark's nearest neighbour is one of its Delaunay neighbours, so the level's edges give it;
/// a landmark sharing its centre with another has distance 0.
std::vector<LevelSpread> measureSpread(const LandmarkHierarchy& hierarchy, const std::vector<Point2>& centreOfBuilding,
                                       double area_m2);

/// One dynamic landmark candidate (seed §5.1).
struct DynamicPick {
    std::uint32_t building = 0;
    int topLevel = 0;      ///< highest level the building is a member of
    double dEnd_m = 0.0;   ///< eq. 2 at the highest level where it has Delaunay neighbours; 0 if never
};

/// The members of the largest level with at most maxCount members (the top end of the hierarchy),
/// in that level's order.
std::vector<DynamicPick> pickDynamicLandmarks(const LandmarkHierarchy& hierarchy,
                                              const std::vector<Point2>& centreOfBuilding, int maxCount);

}  // namespace cw::generalization::core
