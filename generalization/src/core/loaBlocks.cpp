#include "core/loaBlocks.h"

#include "core/geometry.h"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

namespace cw::generalization::core {

// Each chunk knows its road's weight, so every LOA takes only its own roads from the one grid.
Obstacles indexObstacles(const PreparedInputs& inputs, const Buffers& buffers, const std::vector<LoaWork>& work) {
    const geometry::GridCells gridCells = geometry::GridCells::covering(inputs.frame, kGridCell_m);
    Obstacles obstacles;
    for (const PreparedRoad& road : inputs.roads)
        for (const ClipperLib::Paths& chunk : road.buffer.chunks)
            obstacles.chunks.push_back({&chunk, road.weight, boundsOf(chunk)});
    for (const ClipperLib::Paths& tile : buffers.waterTiles)
        obstacles.chunks.push_back({&tile, std::numeric_limits<int>::max(), boundsOf(tile)});
    std::vector<Box2> chunkBoxes;
    chunkBoxes.reserve(obstacles.chunks.size());
    for (const ObstacleChunk& chunk : obstacles.chunks) chunkBoxes.push_back(chunk.box);
    obstacles.chunkGrid = geometry::UniformGrid(gridCells, chunkBoxes);
    for (const LoaWork& w : work) {
        std::vector<Box2> landmarkBoxes(inputs.buildings.size());  // empty (not filed) but for this LOA's landmarks
        for (std::uint32_t b : w.landmarks) landmarkBoxes[b] = inputs.buildings[b].box;
        obstacles.landmarkGrids.emplace_back(gridCells, landmarkBoxes);
    }
    return obstacles;
}

namespace {

// Per worker, reused from cell to cell.
struct BlockScratch {
    std::vector<std::uint32_t> items;
    std::vector<const ClipperLib::Paths*> obstacles;
    std::vector<CellBuilding> cellBuildings;
};

// What buildCellBlocks() gets for one cell, into `s`: its ordinary buildings in cell order (the
// order assembleLoa() walks them in) and its obstacles.
void gatherCellInputs(const CityModel& city, const PreparedInputs& inputs, const LoaPlan& plan, const Obstacles& obstacles,
                      std::size_t loa, const LoaWork& w, std::uint32_t cell, BlockScratch& s) {
    s.cellBuildings.clear();
    s.obstacles.clear();
    for (std::uint32_t i = w.cellStart[cell]; i < w.cellStart[cell + 1]; ++i) {
        const std::uint32_t b = w.buildingsByCell[i];
        if (w.isLandmark[b]) continue;
        const PreparedBuilding& building = inputs.buildings[b];
        s.cellBuildings.push_back({&building.paths, building.point, building.area_m2, city.buildings[b].height_m});
    }
    if (s.cellBuildings.empty()) return;  // no block: the obstacles do not matter
    const Box2 box = boundsOf(w.arrangement->cells()[cell].outer);
    obstacles.chunkGrid.query(box, s.items);
    for (std::uint32_t i : s.items)
        if (obstacles.chunks[i].weight >= plan.minRoadWeight && obstacles.chunks[i].box.overlaps(box))
            s.obstacles.push_back(obstacles.chunks[i].paths);
    obstacles.landmarkGrids[loa].query(box, s.items);
    for (std::uint32_t b : s.items)
        if (inputs.buildings[b].box.overlaps(box)) s.obstacles.push_back(&inputs.buildings[b].paths);
}

BlockParameters blockParameters(const GeneralizationOptions& options, std::size_t loa) {
    BlockParameters parameters{options.minCoverage, options.builtUpRadius_m, options.sliverWidth_m,
                               options.minBlockArea_m2, options.simplifyTolerance_m};
    parameters.simplifyTolerance_m *= static_cast<double>(loa + 1);  // LOA n is seen from n times higher
    return parameters;
}

// The blocks of one cell (core/blocks.h: Boolean operations, sparse cells, slivers).
CellBlocks blocksOfCell(const CityModel& city, const GeneralizationOptions& options, const PreparedInputs& inputs,
                        const LoaPlan& plan, const Obstacles& obstacles, std::size_t loa, const LoaWork& w,
                        std::uint32_t cell, BlockScratch& s) {
    gatherCellInputs(city, inputs, plan, obstacles, loa, w, cell, s);
    if (s.cellBuildings.empty()) return {};  // a cell without ordinary buildings has no block
    return buildCellBlocks(toOrientedClipperPaths(w.arrangement->cells()[cell]), s.obstacles, s.cellBuildings,
                           blockParameters(options, loa));
}

bool sameInputs(const BlockScratch& a, const BlockScratch& b) {
    if (a.obstacles != b.obstacles || a.cellBuildings.size() != b.cellBuildings.size()) return false;
    for (std::size_t i = 0; i < a.cellBuildings.size(); ++i)
        if (a.cellBuildings[i].footprint != b.cellBuildings[i].footprint) return false;  // the rest follows the building
    return true;
}

// Dropping a road class merges only the cells that road bounded: most cells of LOA n+1 are a cell of
// LOA n unchanged, and where the same buildings and obstacles meet it and the parameters agree, so
// do its blocks. source[loa][cell] is the (LOA, cell) whose blocks it takes, or (loa, cell) itself.
std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> blockSources(
    Run& run, const PreparedInputs& inputs, const std::vector<LoaPlan>& plans, const Obstacles& obstacles,
    const std::vector<std::vector<int>>& parentCell, const std::vector<LoaWork>& work) {
    const std::size_t loaCount = work.size();
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> source(loaCount);
    std::vector<std::vector<int>> onlyChild(loaCount);  // onlyChild[loa][cell]: its one cell of loa - 1, or -1
    for (std::size_t loa = 0; loa < loaCount; ++loa) {
        const std::size_t cells = work[loa].arrangement->cells().size();
        source[loa].resize(cells);
        for (std::uint32_t c = 0; c < cells; ++c) source[loa][c] = {static_cast<std::uint32_t>(loa), c};
        onlyChild[loa].assign(cells, -1);
        if (loa == 0) continue;
        std::vector<int> children(cells, 0);
        for (std::size_t c = 0; c < parentCell[loa - 1].size(); ++c)
            if (const int parent = parentCell[loa - 1][c]; parent >= 0) {
                ++children[static_cast<std::size_t>(parent)];
                onlyChild[loa][static_cast<std::size_t>(parent)] = static_cast<int>(c);
            }
        for (std::size_t p = 0; p < cells; ++p)
            if (children[p] != 1) onlyChild[loa][p] = -1;
    }
    std::vector<BlockScratch> mine(run.threads), theirs(run.threads);
    for (std::size_t loa = 1; loa < loaCount && run.options.reuseUnchangedCells; ++loa) {
        if (blockParameters(run.options, loa).simplifyTolerance_m != blockParameters(run.options, loa - 1).simplifyTolerance_m)
            continue;
        const std::vector<Polygon>& cells = work[loa].arrangement->cells();
        const std::vector<Polygon>& finer = work[loa - 1].arrangement->cells();
        parallelFor(cells.size(), run.threads, [&](std::size_t p, unsigned worker) {
            const int child = onlyChild[loa][p];
            if (child < 0 || !samePolygon(cells[p], finer[static_cast<std::size_t>(child)])) return;
            const auto c = static_cast<std::uint32_t>(child);
            gatherCellInputs(run.city, inputs, plans[loa], obstacles, loa, work[loa], static_cast<std::uint32_t>(p), mine[worker]);
            gatherCellInputs(run.city, inputs, plans[loa - 1], obstacles, loa - 1, work[loa - 1], c, theirs[worker]);
            if (sameInputs(mine[worker], theirs[worker])) source[loa][p] = source[loa - 1][c];
        });
    }
    return source;
}

}  // namespace

// The blocks of every (LOA, cell), largest cells first; a cell its finer LOA has unchanged takes
// that one's blocks.
void buildBlocks(Run& run, const PreparedInputs& inputs, const std::vector<LoaPlan>& plans, const Obstacles& obstacles,
                 const std::vector<std::vector<int>>& parentCell, std::vector<LoaWork>& work) {
    const auto source = blockSources(run, inputs, plans, obstacles, parentCell, work);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> cellTasks;  // (LOA, cell)
    for (std::size_t loa = 0; loa < work.size(); ++loa) {
        run.report("LOA " + std::to_string(loa + 1) + ": blocks");
        work[loa].cellBlocks.resize(work[loa].arrangement->cells().size());
        for (std::uint32_t c = 0; c < work[loa].cellBlocks.size(); ++c)
            if (source[loa][c] == std::pair{static_cast<std::uint32_t>(loa), c}) cellTasks.emplace_back(static_cast<std::uint32_t>(loa), c);
    }
    // A few cells of thousands of buildings dominate, and handed out last they would leave one
    // worker finishing alone.
    const auto cellSize = [&](const std::pair<std::uint32_t, std::uint32_t>& task) {
        const LoaWork& w = work[task.first];
        return w.cellStart[task.second + 1] - w.cellStart[task.second];
    };
    std::stable_sort(cellTasks.begin(), cellTasks.end(), [&](const auto& a, const auto& b) { return cellSize(a) > cellSize(b); });
    std::vector<BlockScratch> scratch(run.threads);
    parallelFor(cellTasks.size(), run.threads, [&](std::size_t task, unsigned worker) {
        const auto [loa, cell] = cellTasks[task];
        work[loa].cellBlocks[cell] =
            blocksOfCell(run.city, run.options, inputs, plans[loa], obstacles, loa, work[loa], cell, scratch[worker]);
    });
    // Copies carry no time of their own: the work was done once, in the finer LOA.
    for (std::size_t loa = 1; loa < work.size(); ++loa)
        for (std::uint32_t c = 0; c < work[loa].cellBlocks.size(); ++c)
            if (const auto [from, cell] = source[loa][c]; from != loa) {
                CellBlocks& blocks = work[loa].cellBlocks[c];
                blocks = work[from].cellBlocks[cell];
                blocks.buffering_s = blocks.booleanOps_s = blocks.pointInPolygon_s = 0.0;
                blocks.reused = true;
            }
}

}  // namespace cw::generalization::core
