// generalize(): the pipeline of seed §4 over LOA1..n, one function per phase, in the paper's order:
//   prepareInputs()        §4.1  buildings, roads and water made ready, the frame around them
//   planLoas()             §4.2  LOA i keeps the roads of the i-th lowest weight and above
//   arrangeAndBuffer()     §4.2  per LOA the road arrangement (cells) and the buildings' location in
//                                LOA1; beside it the road buffers and the water tiles
//   locateInCoarserLoas()  §4.2  point-in-polygon for LOA2..n through the cells' parents
//   cellStatistics()       §4.2  per cell the buildings, their mean height and height variance
//   localLandmarks()       §4.2  eq. 1 on LOA1's cells (CAD models always count)
//   assignLandmarks()      §4.3  the landmark hierarchy's levels, one per LOA
//   buildBlocks()          §4.2  cells minus buffered roads, water and landmarks (Boolean
//                                operations), sparse cells shrunk, slivers removed, unchanged
//                                cells taken from the finer LOA (core/loaBlocks.h, core/blocks.h)
//   assembleLoas()         Fig. 4  ids for every feature of every LOA
//   linkGeneralizesTo()    Fig. 4  the generalizes-to links into the next LOA
//   dynamicLandmarks()     §5.1  the landmarks that stay visible across the LOAs
// Each phase is parallel where its items are independent (no global mutable state; every parallel
// item writes only its own slot).
// Loa::seconds: each stage time is summed over the workers that ran it (CPU-seconds of that LOA's
// stage, comparable with the single-core times of seed Table 1); the road buffers, made once and
// shared by all LOAs, count in LOA1's buffering; total_s adds statistics and assembly.
#include <cw/generalization/generalize.h>

#include "ClipperConvert.h"
#include "core/LoaWork.h"
#include "core/PreparedInputs.h"
#include "core/RoadArrangement.h"
#include "core/blocks.h"
#include "core/geometry.h"
#include "core/hierarchy.h"
#include "core/landmarks.h"
#include "core/loaBlocks.h"
#include "geometry/UniformGrid.h"
#include "parallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <string>

namespace cw::generalization {

namespace {

using namespace core;

constexpr const char* kSource = "generalization";

// LOA i uses the roads of the i-th lowest weight and above; one more LOA without roads ends it.
std::vector<LoaPlan> planLoas(const std::vector<PreparedRoad>& roads, int loas) {
    std::set<int> weightSet;
    for (const PreparedRoad& road : roads) weightSet.insert(road.weight);
    const std::vector<int> weights(weightSet.begin(), weightSet.end());
    std::vector<LoaPlan> plans;
    const std::size_t maxLoas = static_cast<std::size_t>(std::max(1, loas));
    for (std::size_t i = 0; i <= weights.size() && plans.size() < maxLoas; ++i) {
        LoaPlan plan;
        plan.minRoadWeight = i < weights.size() ? weights[i] : (weights.empty() ? 0 : weights.back() + 1);
        for (std::uint32_t r = 0; r < roads.size(); ++r)
            if (roads[r].weight >= plan.minRoadWeight) plan.roads.push_back(r);
        plans.push_back(std::move(plan));
    }
    return plans;
}

// Per building its representative point, NaN for the invalid ones (located nowhere).
std::vector<Point2> buildingPoints(const PreparedInputs& inputs) {
    std::vector<Point2> points(inputs.buildings.size(), Point2{std::numeric_limits<double>::quiet_NaN()});
    for (std::size_t b = 0; b < inputs.buildings.size(); ++b)
        if (inputs.buildings[b].valid) points[b] = inputs.buildings[b].point;
    return points;
}

Buffers bufferRoadsAndWater(Run& run, PreparedInputs& inputs) {
    run.report("buffering roads");
    Buffers buffers;
    const Clock::time_point start = Clock::now();
    for (PreparedRoad& road : inputs.roads) road.buffer = bufferRoad(road.line, halfWidthFor(run.options, road.weight));
    for (const PreparedWater& area : inputs.water) tileWater(area, inputs.frame, buffers.waterTiles);
    buffers.roads_s = secondsSince(start);
    return buffers;
}

// The cells of one LOA; LOA1 also locates every building (the coarser LOAs go through the parents).
void arrange(Run& run, const PreparedInputs& inputs, const LoaPlan& plan, std::size_t loa,
             const std::vector<Point2>& points, LoaWork& work) {
    run.report("LOA " + std::to_string(loa + 1) + ": arrangement");
    Clock::time_point start = Clock::now();
    std::vector<Segment2> segments;
    for (std::uint32_t r : plan.roads)
        for (std::size_t i = 0; i + 1 < inputs.roads[r].line.size(); ++i)
            segments.push_back({inputs.roads[r].line[i], inputs.roads[r].line[i + 1]});
    work.arrangement = RoadArrangement::build(segments, inputs.frame);
    work.seconds.arrangement_s = secondsSince(start);
    if (loa != 0) return;
    run.report("LOA 1: point location");
    start = Clock::now();
    work.cellOfBuilding = work.arrangement->locate(points);
    work.seconds.pointInPolygon_s += secondsSince(start);
}

// The arrangements of all LOAs and, beside them, the road buffers and water tiles.
Buffers arrangeAndBuffer(Run& run, PreparedInputs& inputs, const std::vector<LoaPlan>& plans, std::vector<LoaWork>& work) {
    const std::vector<Point2> points = buildingPoints(inputs);
    Buffers buffers;
    // Order: LOA1 (the largest) first, so the other worker takes the buffering and the smaller LOAs.
    parallelFor(plans.size() + 1, run.threads, [&](std::size_t task, unsigned) {
        if (task == 1) buffers = bufferRoadsAndWater(run, inputs);
        else {
            const std::size_t loa = task == 0 ? 0 : task - 1;
            arrange(run, inputs, plans[loa], loa, points, work[loa]);
        }
    });
    return buffers;
}

// The roads of LOA i+1 are a subset of those of LOA i, so each cell of LOA i lies in exactly one
// cell of LOA i+1: locating one interior point per cell gives that parent. parentCell[i][c] is the
// cell of LOA i+1 holding cell c of LOA i, or -1.
std::vector<std::vector<int>> parentCells(Run& run, std::vector<LoaWork>& work) {
    const std::size_t loaCount = work.size();
    std::vector<std::vector<int>> parentCell(loaCount);
    parallelFor(loaCount > 0 ? loaCount - 1 : 0, run.threads, [&](std::size_t loa, unsigned) {
        const Clock::time_point start = Clock::now();
        const std::vector<Polygon>& cells = work[loa].arrangement->cells();
        std::vector<Point2> probes;
        probes.reserve(cells.size());
        for (const Polygon& cell : cells)
            probes.push_back(interiorPointOf(cell).value_or(Point2{std::numeric_limits<double>::quiet_NaN()}));
        parentCell[loa] = work[loa + 1].arrangement->locate(probes);
        work[loa + 1].seconds.pointInPolygon_s += secondsSince(start);
    });
    return parentCell;
}

// Point-in-polygon for LOA2..n: a building's cell in LOA i+1 is the parent of its cell in LOA i,
// which replaces a sweep over all buildings per LOA by one over the (far fewer) cells. Returns the
// parents (for the generalizes-to links).
std::vector<std::vector<int>> locateInCoarserLoas(Run& run, const PreparedInputs& inputs, std::vector<LoaWork>& work) {
    std::vector<std::vector<int>> parentCell = parentCells(run, work);
    const std::size_t buildingCount = inputs.buildings.size();
    for (std::size_t loa = 1; loa < work.size(); ++loa) {
        const Clock::time_point start = Clock::now();
        std::vector<int>& cellOf = work[loa].cellOfBuilding;
        const std::vector<int>& below = work[loa - 1].cellOfBuilding;
        cellOf.assign(buildingCount, -1);
        std::vector<Point2> orphans;  // valid buildings whose cell below had no parent (degenerate faces)
        std::vector<std::size_t> orphanIndex;
        for (std::size_t b = 0; b < buildingCount; ++b) {
            if (below[b] >= 0) cellOf[b] = parentCell[loa - 1][static_cast<std::size_t>(below[b])];
            if (cellOf[b] < 0 && inputs.buildings[b].valid) {
                orphans.push_back(inputs.buildings[b].point);
                orphanIndex.push_back(b);
            }
        }
        if (!orphans.empty()) {
            const std::vector<int> located = work[loa].arrangement->locate(orphans);
            for (std::size_t i = 0; i < orphans.size(); ++i) cellOf[orphanIndex[i]] = located[i];
        }
        work[loa].seconds.pointInPolygon_s += secondsSince(start);
    }
    return parentCell;
}

// Files the buildings of each cell (CSR: LoaWork::cellStart, buildingsByCell).
void groupByCell(LoaWork& w, std::size_t buildingCount) {
    const std::size_t cellCount = w.arrangement->cells().size();
    w.cellStart.assign(cellCount + 1, 0);
    for (std::size_t b = 0; b < buildingCount; ++b)
        if (w.cellOfBuilding[b] >= 0) ++w.cellStart[static_cast<std::size_t>(w.cellOfBuilding[b]) + 1];
    for (std::size_t c = 0; c < cellCount; ++c) w.cellStart[c + 1] += w.cellStart[c];
    w.buildingsByCell.resize(w.cellStart.back());
    std::vector<std::uint32_t> fill(w.cellStart.begin(), w.cellStart.end() - 1);
    for (std::size_t b = 0; b < buildingCount; ++b)
        if (w.cellOfBuilding[b] >= 0)
            w.buildingsByCell[fill[static_cast<std::size_t>(w.cellOfBuilding[b])]++] = static_cast<std::uint32_t>(b);
}

// Per LOA and cell: the buildings' count, footprint area, mean height and height variance.
std::vector<std::vector<CellStats>> cellStatistics(const CityModel& city, const PreparedInputs& inputs,
                                                   std::vector<LoaWork>& work) {
    std::vector<std::vector<CellStats>> stats(work.size());
    for (std::size_t loa = 0; loa < work.size(); ++loa) {
        LoaWork& w = work[loa];
        const Clock::time_point start = Clock::now();
        groupByCell(w, inputs.buildings.size());
        const std::size_t cellCount = w.arrangement->cells().size();
        stats[loa].resize(cellCount);
        for (std::size_t c = 0; c < cellCount; ++c) {
            CellStats& s = stats[loa][c];
            double sum = 0.0;
            for (std::uint32_t i = w.cellStart[c]; i < w.cellStart[c + 1]; ++i) {
                const std::uint32_t b = w.buildingsByCell[i];
                sum += city.buildings[b].height_m;
                s.footprintArea_m2 += inputs.buildings[b].area_m2;
            }
            s.buildingCount = w.cellStart[c + 1] - w.cellStart[c];
            if (s.buildingCount == 0) continue;
            s.meanHeight_m = sum / s.buildingCount;
            double squares = 0.0;
            for (std::uint32_t i = w.cellStart[c]; i < w.cellStart[c + 1]; ++i) {
                const double d = city.buildings[w.buildingsByCell[i]].height_m - s.meanHeight_m;
                squares += d * d;
            }
            s.heightVariance_m2 = squares / s.buildingCount;
        }
        w.seconds.total_s += secondsSince(start);
    }
    return stats;
}

// §4.3: LOA i shows level i - 1 of the hierarchy (its top level beyond).
void assignLandmarks(const LandmarkHierarchy& hierarchy, std::size_t buildingCount, std::vector<LoaWork>& work) {
    for (std::size_t loa = 0; loa < work.size(); ++loa) {
        LoaWork& w = work[loa];
        if (!hierarchy.levels.empty()) w.landmarks = hierarchy.levels[std::min(loa, hierarchy.levels.size() - 1)];
        w.isLandmark.assign(buildingCount, 0);
        for (std::uint32_t b : w.landmarks) w.isLandmark[b] = 1;
    }
}

// Each LOA takes a contiguous id range after the buildings', known before any is assembled, so the
// LOAs are assembled side by side. firstIdOfLoa[loaCount] is the next free id.
std::vector<FeatureId> idRanges(const PreparedInputs& inputs, const std::vector<LoaPlan>& plans,
                                const std::vector<LoaWork>& work) {
    std::vector<FeatureId> firstIdOfLoa(work.size() + 1, static_cast<FeatureId>(inputs.buildings.size()));
    for (std::size_t loa = 0; loa < work.size(); ++loa) {
        std::size_t ids = work[loa].arrangement->cells().size() + inputs.water.size();
        for (const CellBlocks& blocks : work[loa].cellBlocks) ids += blocks.pieces.size();
        for (std::uint32_t r : plans[loa].roads) ids += inputs.roads[r].buffer.area.outer.empty() ? 0 : 1;
        firstIdOfLoa[loa + 1] = firstIdOfLoa[loa] + static_cast<FeatureId>(ids);
    }
    return firstIdOfLoa;
}

// The blocks of cell c into out.blocks, and each of the cell's ordinary buildings' link to its block.
// Adds the pieces' footprint and block areas to the sums.
void assembleCellBlocks(const CityModel& city, std::size_t c, LoaWork& w, Loa& out, FeatureId& nextId,
                        std::vector<Warning>& warnings, double& footprintInBlocks_m2, double& blockArea_m2) {
    CellBlocks& blocks = w.cellBlocks[c];
    w.blockStart[c] = static_cast<std::uint32_t>(out.blocks.size());
    out.slivers += blocks.slivers;
    out.shrunkCells += blocks.shrunk ? 1 : 0;
    out.reusedCells += blocks.reused ? 1 : 0;
    w.seconds.buffering_s += blocks.buffering_s;
    w.seconds.booleanOps_s += blocks.booleanOps_s;
    w.seconds.pointInPolygon_s += blocks.pointInPolygon_s;
    const FeatureId firstBlockId = nextId;
    for (BlockPiece& piece : blocks.pieces) {
        Block block;
        block.id = nextId++;
        block.cell = out.cells[c].id;
        block.polygon = std::move(piece.polygon);
        block.height_m = piece.height_m;
        block.coverage = piece.area_m2 > 0.0 ? piece.footprintArea_m2 / piece.area_m2 : 0.0;
        block.buildingCount = piece.buildingCount;
        footprintInBlocks_m2 += piece.footprintArea_m2;
        blockArea_m2 += piece.area_m2;
        out.blocks.push_back(std::move(block));
    }
    std::size_t ordinary = 0;  // the same order buildCellBlocks saw the cell's buildings in
    for (std::uint32_t i = w.cellStart[c]; i < w.cellStart[c + 1]; ++i) {
        const std::uint32_t b = w.buildingsByCell[i];
        if (w.isLandmark[b]) continue;
        const int piece = ordinary < blocks.pieceOfBuilding.size() ? blocks.pieceOfBuilding[ordinary] : -1;
        ++ordinary;
        if (piece >= 0) out.buildingGeneralizesTo[b] = firstBlockId + static_cast<FeatureId>(piece);
        else warnings.push_back({kSource, city.buildings[b].sourceId, "building not in any block"});
    }
}

// One LOA's features with ids from nextId on: cells, blocks, roads, water.
void assembleLoa(const CityModel& city, const PreparedInputs& inputs, const LoaPlan& plan,
                 const std::vector<CellStats>& stats, std::size_t loa, FeatureId nextId, LoaWork& w, Loa& out,
                 std::vector<Warning>& warnings) {
    const Clock::time_point start = Clock::now();
    const std::size_t buildingCount = inputs.buildings.size();
    out.level = static_cast<int>(loa) + 1;
    out.minRoadWeight = plan.minRoadWeight;
    out.streets = plan.roads.size();
    out.landmarks = w.landmarks;
    const std::vector<Polygon>& cellPolygons = w.arrangement->cells();
    out.cells.resize(cellPolygons.size());
    for (std::size_t c = 0; c < cellPolygons.size(); ++c) {
        out.cells[c].id = nextId++;
        out.cells[c].polygon = cellPolygons[c];
        out.cells[c].stats = stats[c];
    }
    out.buildingGeneralizesTo.assign(buildingCount, kNoFeature);
    for (std::uint32_t b : w.landmarks) out.buildingGeneralizesTo[b] = b;
    w.blockStart.assign(cellPolygons.size() + 1, 0);
    double footprintInBlocks_m2 = 0.0;
    double blockArea_m2 = 0.0;
    for (std::size_t c = 0; c < cellPolygons.size(); ++c)
        assembleCellBlocks(city, c, w, out, nextId, warnings, footprintInBlocks_m2, blockArea_m2);
    w.blockStart[cellPolygons.size()] = static_cast<std::uint32_t>(out.blocks.size());
    for (std::size_t b = 0; b < buildingCount; ++b)
        if (inputs.buildings[b].valid && w.cellOfBuilding[b] < 0 && !w.isLandmark[b])
            warnings.push_back({kSource, city.buildings[b].sourceId, "building not in any cell"});
    out.coverage = blockArea_m2 > 0.0 ? footprintInBlocks_m2 / blockArea_m2 : 0.0;
    for (std::uint32_t r : plan.roads) {
        if (inputs.roads[r].buffer.area.outer.empty()) continue;
        out.roads.push_back({nextId++, FeatureKind::Road, inputs.roads[r].buffer.area, inputs.roads[r].weight});
    }
    for (const PreparedWater& area : inputs.water)
        out.water.push_back({nextId++, FeatureKind::Water, city.water[area.water].area, 0});
    w.seconds.total_s += secondsSince(start);
}

// Every LOA's features, side by side; warnings in LOA order. Returns the next free id.
FeatureId assembleLoas(Run& run, const PreparedInputs& inputs, const std::vector<LoaPlan>& plans,
                       const std::vector<std::vector<CellStats>>& stats, std::vector<LoaWork>& work,
                       GeneralizedCity& result) {
    run.report("assembling LOAs");
    const std::vector<FeatureId> firstIdOfLoa = idRanges(inputs, plans, work);
    result.loas.resize(work.size());
    std::vector<std::vector<Warning>> loaWarnings(work.size());
    parallelFor(work.size(), run.threads, [&](std::size_t loa, unsigned) {
        assembleLoa(run.city, inputs, plans[loa], stats[loa], loa, firstIdOfLoa[loa], work[loa], result.loas[loa],
                    loaWarnings[loa]);
    });
    for (const std::vector<Warning>& warnings : loaWarnings)
        result.warnings.insert(result.warnings.end(), warnings.begin(), warnings.end());
    return firstIdOfLoa[work.size()];
}

// Generalizes-to from LOA `loa` into the next: a cell to its parent; a block to the next LOA's block
// holding an interior point of it, else to the largest block of the cell holding that point.
void linkToNextLoa(const std::vector<int>& parentCell, const LoaWork& nextWork, const Loa& next, Loa& out) {
    for (std::size_t c = 0; c < out.cells.size(); ++c)
        if (parentCell[c] >= 0) out.cells[c].generalizesTo = next.cells[static_cast<std::size_t>(parentCell[c])].id;
    std::vector<Point2> probes;
    probes.reserve(out.blocks.size());
    for (const Block& block : out.blocks)
        probes.push_back(interiorPointOf(block.polygon).value_or(Point2{std::numeric_limits<double>::quiet_NaN()}));
    const std::vector<int> located = nextWork.arrangement->locate(probes);
    // Per next-LOA block its box (a cheap reject before the point-in-polygon test), and per next-LOA
    // cell its largest block (the fallback target).
    std::vector<Box2> nextBoxes;
    nextBoxes.reserve(next.blocks.size());
    for (const Block& block : next.blocks) nextBoxes.push_back(boundsOf(block.polygon.outer));
    std::vector<FeatureId> largestOfCell(next.cells.size(), kNoFeature);
    for (std::size_t c = 0; c < next.cells.size(); ++c) {
        double largest = -1.0;
        for (std::uint32_t j = nextWork.blockStart[c]; j < nextWork.blockStart[c + 1]; ++j)
            if (const double area = area_m2(next.blocks[j].polygon); area > largest) {
                largest = area;
                largestOfCell[c] = next.blocks[j].id;
            }
    }
    // Built for the next-LOA blocks a probe falls into the box of: a huge cell's block is asked
    // about by thousands of finer blocks.
    std::vector<std::optional<PathsLocator>> locators(next.blocks.size());
    for (std::size_t i = 0; i < out.blocks.size(); ++i) {
        const int cell = located[i];
        if (cell < 0) continue;
        const std::uint32_t first = nextWork.blockStart[static_cast<std::size_t>(cell)];
        const std::uint32_t last = nextWork.blockStart[static_cast<std::size_t>(cell) + 1];
        const ClipperLib::IntPoint probe = toClipper(probes[i]);
        FeatureId target = kNoFeature;
        for (std::uint32_t j = first; j < last && target == kNoFeature; ++j) {
            if (!nextBoxes[j].contains(probes[i])) continue;
            if (!locators[j]) locators[j].emplace(toOrientedClipperPaths(next.blocks[j].polygon));
            if (locators[j]->locate(probe) != 0) target = next.blocks[j].id;
        }
        if (target == kNoFeature && largestOfCell[static_cast<std::size_t>(cell)] != kNoFeature)
            target = largestOfCell[static_cast<std::size_t>(cell)];
        out.blocks[i].generalizesTo = target;
    }
}

void linkGeneralizesTo(Run& run, const std::vector<std::vector<int>>& parentCell, std::vector<LoaWork>& work,
                       GeneralizedCity& result) {
    const std::size_t loaCount = work.size();
    parallelFor(loaCount > 0 ? loaCount - 1 : 0, run.threads, [&](std::size_t loa, unsigned) {
        const Clock::time_point start = Clock::now();
        linkToNextLoa(parentCell[loa], work[loa + 1], result.loas[loa + 1], result.loas[loa]);
        work[loa].seconds.pointInPolygon_s += secondsSince(start);
    });
}

// Each LOA's stage times, with the total over all of them.
void reportTimings(std::vector<LoaWork>& work, GeneralizedCity& result) {
    for (std::size_t loa = 0; loa < work.size(); ++loa) {
        LoaTimings& t = work[loa].seconds;
        t.total_s += t.arrangement_s + t.pointInPolygon_s + t.buffering_s + t.booleanOps_s;
        result.loas[loa].seconds = t;
    }
}

}  // namespace

GeneralizedCity generalize(const CityModel& city, const GeneralizationOptions& options, const ProgressSink& progress) {
    Run run(city, options, progress);
    GeneralizedCity result;
    run.report("preparing buildings");
    PreparedInputs inputs = prepareInputs(city, run.threads, result.warnings);
    const std::vector<LoaPlan> plans = planLoas(inputs.roads, options.loas);
    std::vector<LoaWork> work(plans.size());

    // §4.2: cells of the road network per LOA, and where the buildings lie in them.
    const Buffers buffers = arrangeAndBuffer(run, inputs, plans, work);
    const std::vector<std::vector<int>> parentCell = locateInCoarserLoas(run, inputs, work);

    // §4.2 eq. 1 and §4.3: local landmarks, their hierarchy, each LOA's level of it.
    run.report("landmarks and hierarchy");
    const std::vector<std::vector<CellStats>> stats = cellStatistics(city, inputs, work);
    const std::vector<Point2> centres = buildingCentres(inputs);
    const std::vector<double> score = salienceScores(city, options);
    const CellMembers loa1{work[0].cellStart, work[0].buildingsByCell, work[0].cellOfBuilding};
    result.hierarchy = buildLandmarkHierarchy(localLandmarks(city, options, inputs, loa1, score), centres,
                                              strictSalience(score));
    assignLandmarks(result.hierarchy, inputs.buildings.size(), work);

    // §4.2: blocks, each cell minus the buffered roads, water and landmarks, sparse cells shrunk,
    // slivers removed.
    buildBlocks(run, inputs, plans, indexObstacles(inputs, buffers, work), parentCell, work);

    // Fig. 4: ids, and the generalizes-to links between the LOAs.
    result.nextFeatureId = assembleLoas(run, inputs, plans, stats, work, result);
    work[0].seconds.buffering_s += buffers.roads_s;  // the shared road buffers serve every LOA; LOA1 made them
    linkGeneralizesTo(run, parentCell, work, result);
    reportTimings(work, result);

    result.dynamicLandmarks = dynamicLandmarks(city, options, inputs, centres, result.hierarchy);
    result.hierarchySpread = measureSpread(result.hierarchy, centres, cityArea_m2(inputs));
    return result;
}

}  // namespace cw::generalization
