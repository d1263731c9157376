#pragma once
// What the phases of generalize() share (core/generalize.cpp, core/loaBlocks.cpp): the run, each
// LOA's plan and its work in progress, the buffers and the obstacle index the blocks subtract.

#include <cw/generalization/generalize.h>

#include "core/RoadArrangement.h"
#include "core/Stopwatch.h"
#include "core/blocks.h"
#include "geometry/Box2.h"
#include "geometry/UniformGrid.h"
#include "parallel.h"

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <polyclipping/clipper.hpp>

namespace cw::generalization::core {

/// What every phase reads: the input, the options, the worker count and the progress sink (which
/// the workers share, so it is called under a lock).
class Run {
public:
    Run(const CityModel& city, const GeneralizationOptions& options, const ProgressSink& progress)
        : city(city), options(options), threads(resolveThreadCount(options.threads)), m_progress(progress) {}

    void report(const std::string& stage) {
        if (!m_progress) return;
        const std::lock_guard lock(m_mutex);
        m_progress(stage);
    }

    const CityModel& city;
    const GeneralizationOptions& options;
    const unsigned threads;

private:
    const ProgressSink& m_progress;
    std::mutex m_mutex;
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

/// What the road buffers and water tiles phase leaves for the blocks.
struct Buffers {
    std::vector<ClipperLib::Paths> waterTiles;
    double roads_s = 0.0;  ///< the time of the shared road buffers (LOA1's buffering)
};

struct ObstacleChunk {
    const ClipperLib::Paths* paths = nullptr;
    int weight = 0;  // roads: the road's weight; water: INT_MAX so every LOA subtracts it
    Box2 box;
};

/// What a cell subtracts, indexed: road buffer chunks and water tiles (all LOAs), landmarks (per LOA).
struct Obstacles {
    std::vector<ObstacleChunk> chunks;
    geometry::UniformGrid chunkGrid;
    std::vector<geometry::UniformGrid> landmarkGrids;  ///< per LOA, item ids are building indices
};

}  // namespace cw::generalization::core
