// generalize(): the pipeline of seed §4 over LOA1..n. Phases, each parallel where its items are
// independent (no global mutable state; every parallel item writes only its own slot):
//   A  road buffers, and per LOA the road arrangement with the location of every building in it
//   B  cell statistics, local landmarks (LOA1), the landmark hierarchy and each LOA's landmarks
//   C  blocks, one work item per (LOA, cell)
//   D  ids and the generalizes-to links into the next LOA
// Loa::seconds: each stage time is summed over the workers that ran it (CPU-seconds of that LOA's
// stage, comparable with the single-core times of seed Table 1); the road buffers, made once and
// shared by all LOAs, count in LOA1's buffering; total_s adds statistics and assembly.
#include <cw/generalization/generalize.h>

#include "ClipperConvert.h"
#include "core/RoadArrangement.h"
#include "core/blocks.h"
#include "core/geometry.h"
#include "core/hierarchy.h"
#include "geometry/UniformGrid.h"
#include "parallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>

namespace cw::generalization {

bool lessTall(const Building& a, const Building& b) { return a.height_m < b.height_m; }

namespace {

using namespace core;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

constexpr const char* kSource = "generalization";
/// Margin of the bounding frame around the data: every building lies in a bounded cell.
constexpr double kFrameMargin_m = 50.0;
/// Bucket size of the obstacle grids: about a street block, so a cell queries a handful of buckets.
constexpr double kGridCell_m = 200.0;

struct PreparedBuilding {
    bool valid = false;
    Point2 point{0.0};   // representative point, inside the footprint
    Point2 centre{0.0};  // footprint centroid (the hierarchy's vertex, the dynamic landmark's centre)
    double area_m2 = 0.0;
    ClipperLib::Paths paths;
    Box2 box;
};

struct PreparedRoad {
    std::uint32_t road = 0;  // index into CityModel::roads
    int weight = 0;
    std::vector<Point2> line;  // finite, no repeated points
    RoadBuffer buffer;
};

struct PreparedWater {
    std::uint32_t water = 0;  // index into CityModel::water
    ClipperLib::Paths paths;
};

struct ObstacleChunk {
    const ClipperLib::Paths* paths = nullptr;
    int weight = 0;  // roads: the road's weight; water: INT_MAX so every LOA subtracts it
    Box2 box;
};

struct LoaPlan {
    int minRoadWeight = 0;
    std::vector<std::uint32_t> roads;  // indices into prepared roads
};

struct LoaWork {
    std::optional<RoadArrangement> arrangement;
    std::vector<int> cellOfBuilding;
    std::vector<std::uint32_t> cellStart;        // CSR: buildings of cell c are
    std::vector<std::uint32_t> buildingsByCell;  // buildingsByCell[cellStart[c] .. cellStart[c + 1])
    std::vector<char> isLandmark;
    std::vector<std::uint32_t> landmarks;
    std::vector<CellBlocks> cellBlocks;
    std::vector<std::uint32_t> blockStart;  // blocks of cell c: [blockStart[c], blockStart[c + 1])
    LoaTimings seconds;
};

std::vector<Point2> cleanLine(const std::vector<Point2>& line, bool& finite) {
    finite = true;
    std::vector<Point2> cleaned;
    cleaned.reserve(line.size());
    for (const Point2& point : line) {
        if (!isFinite(point)) {
            finite = false;
            return {};
        }
        // Compare on the 1 mm grid the arrangement and Clipper use: closer points are the same node.
        if (cleaned.empty() || snapToGrid(cleaned.back()) != snapToGrid(point)) cleaned.push_back(point);
    }
    return cleaned;
}

double halfWidthFor(const GeneralizationOptions& options, int weight) {
    if (options.roadHalfWidth_m.empty()) return 0.0;
    const int index = std::clamp(weight, 0, static_cast<int>(options.roadHalfWidth_m.size()) - 1);
    return options.roadHalfWidth_m[static_cast<std::size_t>(index)];
}

std::vector<PreparedBuilding> prepareBuildings(const CityModel& city, unsigned threads, std::vector<Warning>& warnings) {
    std::vector<PreparedBuilding> prepared(city.buildings.size());
    std::vector<const char*> reasons(city.buildings.size(), nullptr);
    constexpr std::size_t kBatch = 1024;
    parallelFor((city.buildings.size() + kBatch - 1) / kBatch, threads, [&](std::size_t batch, unsigned) {
        const std::size_t end = std::min(city.buildings.size(), (batch + 1) * kBatch);
        for (std::size_t i = batch * kBatch; i < end; ++i) {
            const Building& building = city.buildings[i];
            PreparedBuilding& out = prepared[i];
            if (!isFinite(building.footprint) || !std::isfinite(building.height_m)) {
                reasons[i] = "building has non-finite coordinates or height";
                continue;
            }
            if (building.footprint.outer.size() < 3) {
                reasons[i] = "building footprint has fewer than three points";
                continue;
            }
            const std::optional<Point2> point = interiorPointOf(building.footprint);
            out.paths = toOrientedClipperPaths(building.footprint);
            out.area_m2 = area_m2(building.footprint);
            if (!point || out.paths.empty() || !(out.area_m2 > 0.0)) {
                reasons[i] = "building footprint has no interior";
                out.paths.clear();
                continue;
            }
            out.point = *point;
            out.centre = centroidOf(building.footprint);
            out.box = boundsOf(building.footprint.outer);
            out.valid = true;
        }
    });
    for (std::size_t i = 0; i < reasons.size(); ++i)
        if (reasons[i]) warnings.push_back({kSource, city.buildings[i].sourceId, reasons[i]});
    return prepared;
}

// Splits large water polygons along the grid, so a cell subtracts only the water near it.
void tileWater(const PreparedWater& water, const Box2& frame, std::vector<ClipperLib::Paths>& tiles) {
    const Box2 box = boundsOf(water.paths);
    const bool small = box.max.x - box.min.x <= kGridCell_m && box.max.y - box.min.y <= kGridCell_m;
    if (small) {
        tiles.push_back(water.paths);
        return;
    }
    const auto tileIndex = [&](double value, double origin) { return static_cast<long>(std::floor((value - origin) / kGridCell_m)); };
    const auto clip = [](const ClipperLib::Paths& subject, Point2 low, Point2 high) {
        const ClipperLib::Path rectangle{toClipper(low), toClipper({high.x, low.y}), toClipper(high), toClipper({low.x, high.y})};
        ClipperLib::Clipper clipper;
        clipper.AddPaths(subject, ClipperLib::ptSubject, true);
        clipper.AddPath(rectangle, ClipperLib::ptClip, true);
        ClipperLib::Paths piece;
        clipper.Execute(ClipperLib::ctIntersection, piece, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
        return piece;
    };
    // Row strips first, then tiles of each strip: a long river clipped tile by tile against its whole
    // outline cost tiles x vertices.
    const long firstColumn = tileIndex(box.min.x, frame.min.x), lastColumn = tileIndex(box.max.x, frame.min.x);
    for (long ty = tileIndex(box.min.y, frame.min.y); ty <= tileIndex(box.max.y, frame.min.y); ++ty) {
        const double low_y = frame.min.y + static_cast<double>(ty) * kGridCell_m;
        const ClipperLib::Paths strip =
            clip(water.paths, {frame.min.x + static_cast<double>(firstColumn) * kGridCell_m, low_y},
                 {frame.min.x + static_cast<double>(lastColumn + 1) * kGridCell_m, low_y + kGridCell_m});
        if (strip.empty()) continue;
        for (long tx = firstColumn; tx <= lastColumn; ++tx) {
            const Point2 low = frame.min + Point2{static_cast<double>(tx), static_cast<double>(ty)} * kGridCell_m;
            ClipperLib::Paths piece = clip(strip, low, low + Point2{kGridCell_m});
            if (!piece.empty()) tiles.push_back(std::move(piece));
        }
    }
}

}  // namespace

GeneralizedCity generalize(const CityModel& city, const GeneralizationOptions& options, const ProgressSink& progress) {
    GeneralizedCity result;
    const unsigned threads = resolveThreadCount(options.threads);
    std::mutex progressMutex;
    auto report = [&](const std::string& stage) {
        if (!progress) return;
        const std::lock_guard lock(progressMutex);
        progress(stage);
    };
    const std::size_t buildingCount = city.buildings.size();
    const FeatureId firstId = static_cast<FeatureId>(buildingCount);

    // --- inputs ------------------------------------------------------------------------------
    report("preparing buildings");
    const std::vector<PreparedBuilding> buildings = prepareBuildings(city, threads, result.warnings);

    std::vector<PreparedRoad> roads;
    for (std::size_t r = 0; r < city.roads.size(); ++r) {
        const Road& road = city.roads[r];
        bool finite = true;
        std::vector<Point2> line = cleanLine(road.line, finite);
        if (!finite) {
            result.warnings.push_back({kSource, road.sourceId, "road has non-finite coordinates"});
            continue;
        }
        if (line.size() < 2) {
            result.warnings.push_back({kSource, road.sourceId, "road has fewer than two distinct points"});
            continue;
        }
        roads.push_back({static_cast<std::uint32_t>(r), road.weight, std::move(line), {}});
    }

    std::vector<PreparedWater> water;
    for (std::size_t w = 0; w < city.water.size(); ++w) {
        const WaterArea& area = city.water[w];
        ClipperLib::Paths paths = isFinite(area.area) ? toOrientedClipperPaths(area.area) : ClipperLib::Paths{};
        if (paths.empty() || !(pathsArea_m2(paths) > 0.0)) {
            result.warnings.push_back({kSource, area.sourceId, "water area is degenerate"});
            continue;
        }
        water.push_back({static_cast<std::uint32_t>(w), std::move(paths)});
    }

    Box2 data;
    for (const PreparedBuilding& building : buildings)
        if (building.valid) data.add(building.box);
    for (const PreparedRoad& road : roads)
        for (const Point2& point : road.line) data.add(point);
    for (const PreparedWater& area : water) data.add(boundsOf(area.paths));
    const Box2 frame = data.expanded(kFrameMargin_m);

    // LOA i uses the roads of the i-th lowest weight and above; one more LOA without roads ends it.
    std::set<int> weightSet;
    for (const PreparedRoad& road : roads) weightSet.insert(road.weight);
    const std::vector<int> weights(weightSet.begin(), weightSet.end());
    std::vector<LoaPlan> plans;
    const std::size_t maxLoas = static_cast<std::size_t>(std::max(1, options.loas));
    for (std::size_t i = 0; i <= weights.size() && plans.size() < maxLoas; ++i) {
        LoaPlan plan;
        plan.minRoadWeight = i < weights.size() ? weights[i] : (weights.empty() ? 0 : weights.back() + 1);
        for (std::uint32_t r = 0; r < roads.size(); ++r)
            if (roads[r].weight >= plan.minRoadWeight) plan.roads.push_back(r);
        plans.push_back(std::move(plan));
    }
    const std::size_t loaCount = plans.size();
    std::vector<LoaWork> work(loaCount);

    // --- A: road buffers and arrangements -----------------------------------------------------
    std::vector<Point2> points(buildingCount, Point2{std::numeric_limits<double>::quiet_NaN()});
    for (std::size_t b = 0; b < buildingCount; ++b)
        if (buildings[b].valid) points[b] = buildings[b].point;

    std::vector<ClipperLib::Paths> waterTiles;
    double roadBuffering_s = 0.0;
    auto bufferAll = [&] {
        report("buffering roads");
        const Clock::time_point start = Clock::now();
        for (PreparedRoad& road : roads) road.buffer = bufferRoad(road.line, halfWidthFor(options, road.weight));
        for (const PreparedWater& area : water) tileWater(area, frame, waterTiles);
        roadBuffering_s = secondsSince(start);
    };
    auto arrange = [&](std::size_t loa) {
        report("LOA " + std::to_string(loa + 1) + ": arrangement");
        Clock::time_point start = Clock::now();
        std::vector<Segment2> segments;
        for (std::uint32_t r : plans[loa].roads)
            for (std::size_t i = 0; i + 1 < roads[r].line.size(); ++i) segments.push_back({roads[r].line[i], roads[r].line[i + 1]});
        work[loa].arrangement = RoadArrangement::build(segments, frame);
        work[loa].seconds.arrangement_s = secondsSince(start);
        if (loa != 0) return;
        report("LOA 1: point location");
        start = Clock::now();
        work[0].cellOfBuilding = work[0].arrangement->locate(points);
        work[0].seconds.pointInPolygon_s += secondsSince(start);
    };
    // Order: LOA1 (the largest) first, so the other worker takes the buffering and the smaller LOAs.
    parallelFor(loaCount + 1, threads, [&](std::size_t task, unsigned) {
        if (task == 1) bufferAll();
        else arrange(task == 0 ? 0 : task - 1);
    });

    // The roads of LOA i+1 are a subset of those of LOA i, so each cell of LOA i lies in exactly one
    // cell of LOA i+1: locating one interior point per cell gives that parent, and a building's cell
    // in LOA i+1 is the parent of its cell in LOA i. That replaces a sweep over all buildings per LOA
    // by one over the (far fewer) cells.
    std::vector<std::vector<int>> parentCell(loaCount);
    parallelFor(loaCount > 0 ? loaCount - 1 : 0, threads, [&](std::size_t loa, unsigned) {
        const Clock::time_point start = Clock::now();
        const std::vector<Polygon>& cells = work[loa].arrangement->cells();
        std::vector<Point2> probes;
        probes.reserve(cells.size());
        for (const Polygon& cell : cells)
            probes.push_back(interiorPointOf(cell).value_or(Point2{std::numeric_limits<double>::quiet_NaN()}));
        parentCell[loa] = work[loa + 1].arrangement->locate(probes);
        work[loa + 1].seconds.pointInPolygon_s += secondsSince(start);
    });
    for (std::size_t loa = 1; loa < loaCount; ++loa) {
        const Clock::time_point start = Clock::now();
        std::vector<int>& cellOf = work[loa].cellOfBuilding;
        const std::vector<int>& below = work[loa - 1].cellOfBuilding;
        cellOf.assign(buildingCount, -1);
        std::vector<Point2> orphans;  // valid buildings whose cell below had no parent (degenerate faces)
        std::vector<std::size_t> orphanIndex;
        for (std::size_t b = 0; b < buildingCount; ++b) {
            if (below[b] >= 0) cellOf[b] = parentCell[loa - 1][static_cast<std::size_t>(below[b])];
            if (cellOf[b] < 0 && buildings[b].valid) {
                orphans.push_back(points[b]);
                orphanIndex.push_back(b);
            }
        }
        if (!orphans.empty()) {
            const std::vector<int> located = work[loa].arrangement->locate(orphans);
            for (std::size_t i = 0; i < orphans.size(); ++i) cellOf[orphanIndex[i]] = located[i];
        }
        work[loa].seconds.pointInPolygon_s += secondsSince(start);
    }

    // --- B: statistics, landmarks, hierarchy ----------------------------------------------------
    report("landmarks and hierarchy");
    std::vector<std::vector<CellStats>> stats(loaCount);
    for (std::size_t loa = 0; loa < loaCount; ++loa) {
        LoaWork& w = work[loa];
        const Clock::time_point start = Clock::now();
        const std::size_t cellCount = w.arrangement->cells().size();
        w.cellStart.assign(cellCount + 1, 0);
        for (std::size_t b = 0; b < buildingCount; ++b)
            if (w.cellOfBuilding[b] >= 0) ++w.cellStart[static_cast<std::size_t>(w.cellOfBuilding[b]) + 1];
        for (std::size_t c = 0; c < cellCount; ++c) w.cellStart[c + 1] += w.cellStart[c];
        w.buildingsByCell.resize(w.cellStart.back());
        std::vector<std::uint32_t> fill(w.cellStart.begin(), w.cellStart.end() - 1);
        for (std::size_t b = 0; b < buildingCount; ++b)
            if (w.cellOfBuilding[b] >= 0) w.buildingsByCell[fill[static_cast<std::size_t>(w.cellOfBuilding[b])]++] = static_cast<std::uint32_t>(b);
        stats[loa].resize(cellCount);
        for (std::size_t c = 0; c < cellCount; ++c) {
            CellStats& s = stats[loa][c];
            double sum = 0.0;
            for (std::uint32_t i = w.cellStart[c]; i < w.cellStart[c + 1]; ++i) {
                const std::uint32_t b = w.buildingsByCell[i];
                sum += city.buildings[b].height_m;
                s.footprintArea_m2 += buildings[b].area_m2;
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

    // Local landmarks of LOA1 (eq. 1); CAD models are the detailed landmarks and always count.
    std::vector<std::uint32_t> level0;
    for (std::size_t b = 0; b < buildingCount; ++b) {
        if (!buildings[b].valid) continue;
        bool landmark = city.buildings[b].cadModel >= 0;
        const int cell = work[0].cellOfBuilding[b];
        if (!landmark && cell >= 0) {
            const CellStats& s = stats[0][static_cast<std::size_t>(cell)];
            landmark = city.buildings[b].height_m > s.meanHeight_m + options.k * std::sqrt(s.heightVariance_m2);
        }
        if (landmark) level0.push_back(static_cast<std::uint32_t>(b));
    }
    std::vector<Point2> centres(buildingCount, Point2{0.0});
    for (std::size_t b = 0; b < buildingCount; ++b) centres[b] = buildings[b].centre;
    const IndexLess salience = strictSalience(city.buildings, options.lessSalient);
    result.hierarchy = buildLandmarkHierarchy(level0, centres, salience);

    for (std::size_t loa = 0; loa < loaCount; ++loa) {
        LoaWork& w = work[loa];
        if (!result.hierarchy.levels.empty())
            w.landmarks = result.hierarchy.levels[std::min(loa, result.hierarchy.levels.size() - 1)];
        w.isLandmark.assign(buildingCount, 0);
        for (std::uint32_t b : w.landmarks) w.isLandmark[b] = 1;
    }

    // --- C: blocks ---------------------------------------------------------------------------
    const geometry::GridCells gridCells = geometry::GridCells::covering(frame, kGridCell_m);
    std::vector<ObstacleChunk> chunks;
    for (const PreparedRoad& road : roads)
        for (const ClipperLib::Paths& chunk : road.buffer.chunks) chunks.push_back({&chunk, road.weight, boundsOf(chunk)});
    for (const ClipperLib::Paths& tile : waterTiles) chunks.push_back({&tile, std::numeric_limits<int>::max(), boundsOf(tile)});
    std::vector<Box2> chunkBoxes;
    chunkBoxes.reserve(chunks.size());
    for (const ObstacleChunk& chunk : chunks) chunkBoxes.push_back(chunk.box);
    const geometry::UniformGrid roadGrid(gridCells, chunkBoxes);
    std::vector<geometry::UniformGrid> landmarkGrids;
    for (std::size_t loa = 0; loa < loaCount; ++loa) {
        std::vector<Box2> landmarkBoxes(buildingCount);  // empty (not filed) but for this LOA's landmarks
        for (std::uint32_t b : work[loa].landmarks) landmarkBoxes[b] = buildings[b].box;
        landmarkGrids.emplace_back(gridCells, landmarkBoxes);
    }

    const BlockParameters blockParameters{options.minCoverage, options.builtUpRadius_m, options.sliverWidth_m,
                                          options.minBlockArea_m2, options.simplifyTolerance_m};
    std::vector<std::pair<std::uint32_t, std::uint32_t>> cellTasks;  // (LOA, cell)
    for (std::size_t loa = 0; loa < loaCount; ++loa) {
        report("LOA " + std::to_string(loa + 1) + ": blocks");
        work[loa].cellBlocks.resize(work[loa].arrangement->cells().size());
        for (std::uint32_t c = 0; c < work[loa].cellBlocks.size(); ++c) cellTasks.emplace_back(static_cast<std::uint32_t>(loa), c);
    }
    // Largest cells first: a few cells of thousands of buildings dominate, and handed out last they
    // would leave one worker finishing alone.
    const auto cellSize = [&](const std::pair<std::uint32_t, std::uint32_t>& task) {
        const LoaWork& w = work[task.first];
        return w.cellStart[task.second + 1] - w.cellStart[task.second];
    };
    std::stable_sort(cellTasks.begin(), cellTasks.end(),
                     [&](const auto& a, const auto& b) { return cellSize(a) > cellSize(b); });
    struct Scratch {
        std::vector<std::uint32_t> items;
        std::vector<const ClipperLib::Paths*> obstacles;
        std::vector<CellBuilding> cellBuildings;
    };
    std::vector<Scratch> scratch(threads);
    parallelFor(cellTasks.size(), threads, [&](std::size_t task, unsigned worker) {
        const auto [loa, cell] = cellTasks[task];
        const LoaWork& w = work[loa];
        Scratch& s = scratch[worker];
        s.cellBuildings.clear();
        for (std::uint32_t i = w.cellStart[cell]; i < w.cellStart[cell + 1]; ++i) {
            const std::uint32_t b = w.buildingsByCell[i];
            if (w.isLandmark[b]) continue;
            s.cellBuildings.push_back({&buildings[b].paths, buildings[b].point, buildings[b].area_m2, city.buildings[b].height_m});
        }
        if (s.cellBuildings.empty()) return;  // a cell without ordinary buildings has no block
        const Polygon& polygon = w.arrangement->cells()[cell];
        const Box2 box = boundsOf(polygon.outer);
        s.obstacles.clear();
        roadGrid.query(box, s.items);
        for (std::uint32_t i : s.items)
            if (chunks[i].weight >= plans[loa].minRoadWeight && chunks[i].box.overlaps(box))
                s.obstacles.push_back(chunks[i].paths);
        landmarkGrids[loa].query(box, s.items);
        for (std::uint32_t b : s.items)
            if (buildings[b].box.overlaps(box)) s.obstacles.push_back(&buildings[b].paths);
        BlockParameters parameters = blockParameters;
        parameters.simplifyTolerance_m *= static_cast<double>(loa + 1);  // LOA n is seen from n times higher
        work[loa].cellBlocks[cell] = buildCellBlocks(toOrientedClipperPaths(polygon), s.obstacles, s.cellBuildings, parameters);
        // pieceOfBuilding refers to s.cellBuildings, which is rebuilt in phase D in the same order.
    });

    // --- D: assemble, ids, generalizes-to -------------------------------------------------------
    report("assembling LOAs");
    // Each LOA takes a contiguous id range, known before any is assembled, so the LOAs are assembled
    // side by side: most of the work is copying polygons.
    std::vector<FeatureId> firstIdOfLoa(loaCount + 1, firstId);
    for (std::size_t loa = 0; loa < loaCount; ++loa) {
        std::size_t ids = work[loa].arrangement->cells().size() + water.size();
        for (const CellBlocks& blocks : work[loa].cellBlocks) ids += blocks.pieces.size();
        for (std::uint32_t r : plans[loa].roads) ids += roads[r].buffer.area.outer.empty() ? 0 : 1;
        firstIdOfLoa[loa + 1] = firstIdOfLoa[loa] + static_cast<FeatureId>(ids);
    }
    result.loas.resize(loaCount);
    std::vector<std::vector<Warning>> loaWarnings(loaCount);
    parallelFor(loaCount, threads, [&](std::size_t loa, unsigned) {
        LoaWork& w = work[loa];
        Loa& out = result.loas[loa];
        std::vector<Warning>& warnings = loaWarnings[loa];
        FeatureId nextId = firstIdOfLoa[loa];
        const Clock::time_point start = Clock::now();
        out.level = static_cast<int>(loa) + 1;
        out.minRoadWeight = plans[loa].minRoadWeight;
        out.streets = plans[loa].roads.size();
        out.landmarks = w.landmarks;
        const std::vector<Polygon>& cellPolygons = w.arrangement->cells();
        out.cells.resize(cellPolygons.size());
        for (std::size_t c = 0; c < cellPolygons.size(); ++c) {
            out.cells[c].id = nextId++;
            out.cells[c].polygon = cellPolygons[c];
            out.cells[c].stats = stats[loa][c];
        }
        out.buildingGeneralizesTo.assign(buildingCount, kNoFeature);
        for (std::uint32_t b : w.landmarks) out.buildingGeneralizesTo[b] = b;
        w.blockStart.assign(cellPolygons.size() + 1, 0);
        double footprintInBlocks_m2 = 0.0;
        double blockArea_m2 = 0.0;
        for (std::size_t c = 0; c < cellPolygons.size(); ++c) {
            CellBlocks& blocks = w.cellBlocks[c];
            w.blockStart[c] = static_cast<std::uint32_t>(out.blocks.size());
            out.slivers += blocks.slivers;
            out.shrunkCells += blocks.shrunk ? 1 : 0;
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
        w.blockStart[cellPolygons.size()] = static_cast<std::uint32_t>(out.blocks.size());
        for (std::size_t b = 0; b < buildingCount; ++b)
            if (buildings[b].valid && w.cellOfBuilding[b] < 0 && !w.isLandmark[b])
                warnings.push_back({kSource, city.buildings[b].sourceId, "building not in any cell"});
        out.coverage = blockArea_m2 > 0.0 ? footprintInBlocks_m2 / blockArea_m2 : 0.0;
        for (std::uint32_t r : plans[loa].roads) {
            if (roads[r].buffer.area.outer.empty()) continue;
            out.roads.push_back({nextId++, FeatureKind::Road, roads[r].buffer.area, roads[r].weight});
        }
        for (const PreparedWater& area : water)
            out.water.push_back({nextId++, FeatureKind::Water, city.water[area.water].area, 0});
        w.seconds.total_s += secondsSince(start);
    });
    for (const std::vector<Warning>& warnings : loaWarnings)
        result.warnings.insert(result.warnings.end(), warnings.begin(), warnings.end());
    const FeatureId nextId = firstIdOfLoa[loaCount];
    work[0].seconds.buffering_s += roadBuffering_s;  // the shared road buffers serve every LOA; LOA1 made them
    result.nextFeatureId = nextId;

    // generalizes-to: cells by their parent; blocks by locating an interior point in the next LOA.
    parallelFor(loaCount > 0 ? loaCount - 1 : 0, threads, [&](std::size_t loa, unsigned) {
        const Clock::time_point start = Clock::now();
        Loa& out = result.loas[loa];
        const Loa& next = result.loas[loa + 1];
        const LoaWork& nextWork = work[loa + 1];
        for (std::size_t c = 0; c < out.cells.size(); ++c)
            if (parentCell[loa][c] >= 0) out.cells[c].generalizesTo = next.cells[static_cast<std::size_t>(parentCell[loa][c])].id;
        std::vector<Point2> probes;
        probes.reserve(out.blocks.size());
        for (const Block& block : out.blocks)
            probes.push_back(interiorPointOf(block.polygon).value_or(Point2{std::numeric_limits<double>::quiet_NaN()}));
        const std::vector<int> located = nextWork.arrangement->locate(probes);
        // Per next-LOA block its box (a cheap reject before the point-in-polygon test), and per
        // next-LOA cell its largest block (the fallback target).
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
        for (std::size_t i = 0; i < out.blocks.size(); ++i) {
            const int cell = located[i];
            if (cell < 0) continue;
            const std::uint32_t first = nextWork.blockStart[static_cast<std::size_t>(cell)];
            const std::uint32_t last = nextWork.blockStart[static_cast<std::size_t>(cell) + 1];
            const ClipperLib::IntPoint probe = toClipper(probes[i]);
            FeatureId target = kNoFeature;
            for (std::uint32_t j = first; j < last && target == kNoFeature; ++j)
                if (nextBoxes[j].overlaps(Box2{probes[i], probes[i]}) && pointInPaths(probe, toOrientedClipperPaths(next.blocks[j].polygon)) != 0)
                    target = next.blocks[j].id;
            if (target == kNoFeature && largestOfCell[static_cast<std::size_t>(cell)] != kNoFeature)
                target = largestOfCell[static_cast<std::size_t>(cell)];
            out.blocks[i].generalizesTo = target;
        }
        work[loa].seconds.pointInPolygon_s += secondsSince(start);
    });

    for (std::size_t loa = 0; loa < loaCount; ++loa) {
        LoaTimings& t = work[loa].seconds;
        t.total_s += t.arrangement_s + t.pointInPolygon_s + t.buffering_s + t.booleanOps_s;
        result.loas[loa].seconds = t;
    }

    // --- dynamic landmarks (seed §5.1) ------------------------------------------------------------
    const double frameDiagonal_m = frame.empty() ? 0.0 : std::hypot(frame.max.x - frame.min.x, frame.max.y - frame.min.y);
    for (const DynamicPick& pick : pickDynamicLandmarks(result.hierarchy, centres, options.maxDynamicLandmarks)) {
        const Building& building = city.buildings[pick.building];
        DynamicLandmark landmark;
        landmark.building = pick.building;
        landmark.id = pick.building;
        landmark.centre = buildings[pick.building].centre;
        landmark.baseZ_m = building.baseZ_m;
        landmark.height_m = building.height_m;
        for (const Point2& vertex : building.footprint.outer)
            landmark.radius_m = std::max(landmark.radius_m, std::hypot(vertex.x - landmark.centre.x, vertex.y - landmark.centre.y));
        // A landmark without neighbours at any level is the only one: its reference region is the city.
        landmark.dEnd_m = pick.dEnd_m > 0.0 ? pick.dEnd_m : frameDiagonal_m;
        landmark.dStart_m = std::min(options.dStart_m, landmark.dEnd_m / kMinEndToStartRatio);
        landmark.topLevel = pick.topLevel;
        result.dynamicLandmarks.push_back(landmark);
    }
    return result;
}

}  // namespace cw::generalization
