// Clipper (libpolyclipping) against GEOS (C API) on the block workload of generalize(): buffer the
// roads, then per street cell subtract the buffered roads and landmark footprints near it. The
// numbers back the choice of Clipper written in generalization/src/ClipperConvert.h.
// Inputs are identical for both libraries: the same buffered-road polygons (made once by Clipper)
// feed both difference benchmarks, and the same per-cell obstacle lists, built outside the timing.
#include "ClipperConvert.h"
#include "GridCity.h"

#include <benchmark/benchmark.h>
#include <geos_c.h>
#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <vector>

namespace {

using namespace cw::generalization;

constexpr double kHalfWidth_m = 4.0;
constexpr double kArcTolerance_m = 0.1;
constexpr int kGeosQuadrantSegments = 6;  // about the vertex count Clipper makes at 0.1 m arc tolerance

struct Workload {
    std::vector<std::vector<Point2>> roadLines;
    std::vector<ClipperLib::Paths> roadBuffers;   // Clipper's buffers, the shared obstacle input
    std::vector<ClipperLib::Paths> landmarks;
    std::vector<ClipperLib::Path> cells;          // street cells: the squares between road lines
    std::vector<std::vector<const ClipperLib::Paths*>> obstaclesOfCell;
};

Workload makeWorkload(int blocksPerSide) {
    const CityModel city = cw::bench::makeGridCity(blocksPerSide, 4);
    Workload workload;
    for (const Road& road : city.roads) {
        workload.roadLines.push_back(road.line);
        ClipperLib::Path path;
        for (const Point2& point : road.line) path.push_back(toClipper(point));
        ClipperLib::ClipperOffset offset(2.0, kArcTolerance_m * kClipperUnitsPerMetre);
        offset.AddPath(path, ClipperLib::jtRound, ClipperLib::etOpenRound);
        ClipperLib::Paths buffer;
        offset.Execute(buffer, kHalfWidth_m * kClipperUnitsPerMetre);
        workload.roadBuffers.push_back(std::move(buffer));
    }
    for (const Building& building : city.buildings)
        if (building.height_m > 50.0) workload.landmarks.push_back(toClipperPaths(building.footprint));
    const double origin = -0.5 * blocksPerSide * 100.0;
    auto overlaps = [](const ClipperLib::Paths& paths, ClipperLib::cInt x0, ClipperLib::cInt y0, ClipperLib::cInt x1, ClipperLib::cInt y1) {
        for (const ClipperLib::Path& path : paths)
            for (const ClipperLib::IntPoint& point : path)
                if (point.X >= x0 && point.X <= x1 && point.Y >= y0 && point.Y <= y1) return true;
        return false;
    };
    for (int by = 0; by < blocksPerSide; ++by)
        for (int bx = 0; bx < blocksPerSide; ++bx) {
            const Point2 low{origin + bx * 100.0, origin + by * 100.0};
            const ClipperLib::IntPoint a = toClipper(low), c = toClipper(low + Point2{100.0});
            workload.cells.push_back({a, {c.X, a.Y}, c, {a.X, c.Y}});
            std::vector<const ClipperLib::Paths*> near;
            const ClipperLib::cInt margin = 10 * 1000;
            for (const ClipperLib::Paths& buffer : workload.roadBuffers)
                if (overlaps(buffer, a.X - margin, a.Y - margin, c.X + margin, c.Y + margin)) near.push_back(&buffer);
            for (const ClipperLib::Paths& landmark : workload.landmarks)
                if (overlaps(landmark, a.X, a.Y, c.X, c.Y)) near.push_back(&landmark);
            workload.obstaclesOfCell.push_back(std::move(near));
        }
    return workload;
}

const Workload& workloadFor(int blocksPerSide) {
    static std::vector<std::pair<int, Workload>> cache;
    for (const auto& [size, workload] : cache)
        if (size == blocksPerSide) return workload;
    cache.emplace_back(blocksPerSide, makeWorkload(blocksPerSide));
    return cache.back().second;
}

// --- GEOS helpers ---

void geosMessage(const char*, void*) {}

struct GeosContext {
    GEOSContextHandle_t handle = GEOS_init_r();
    GeosContext() {
        GEOSContext_setNoticeMessageHandler_r(handle, geosMessage, nullptr);
        GEOSContext_setErrorMessageHandler_r(handle, geosMessage, nullptr);
    }
    ~GeosContext() { GEOS_finish_r(handle); }
};

GEOSGeometry* geosRing(GEOSContextHandle_t h, const ClipperLib::Path& path) {
    GEOSCoordSequence* sequence = GEOSCoordSeq_create_r(h, static_cast<unsigned>(path.size() + 1), 2);
    for (std::size_t i = 0; i <= path.size(); ++i) {
        const Point2 point = fromClipper(path[i % path.size()]);
        GEOSCoordSeq_setXY_r(h, sequence, static_cast<unsigned>(i), point.x, point.y);
    }
    return GEOSGeom_createLinearRing_r(h, sequence);
}

// Paths with Clipper's orientation semantics (outer positive, holes negative) as a GEOS multipolygon.
GEOSGeometry* geosPolygons(GEOSContextHandle_t h, const ClipperLib::Paths& paths) {
    std::vector<GEOSGeometry*> polygons;
    std::vector<GEOSGeometry*> holes;
    const ClipperLib::Path* outer = nullptr;
    auto flush = [&] {
        if (!outer) return;
        polygons.push_back(GEOSGeom_createPolygon_r(h, geosRing(h, *outer), holes.data(), static_cast<unsigned>(holes.size())));
        holes.clear();
    };
    for (const ClipperLib::Path& path : paths) {
        if (path.size() < 3) continue;
        if (ClipperLib::Orientation(path)) {
            flush();
            outer = &path;
        } else if (outer) {
            holes.push_back(geosRing(h, path));
        }
    }
    flush();
    return GEOSGeom_createCollection_r(h, GEOS_MULTIPOLYGON, polygons.data(), static_cast<unsigned>(polygons.size()));
}

// --- buffering ---

void BM_ClipperBufferRoads(benchmark::State& state) {
    const Workload& workload = workloadFor(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        std::size_t vertices = 0;
        for (const std::vector<Point2>& line : workload.roadLines) {
            ClipperLib::Path path;
            for (const Point2& point : line) path.push_back(toClipper(point));
            ClipperLib::ClipperOffset offset(2.0, kArcTolerance_m * kClipperUnitsPerMetre);
            offset.AddPath(path, ClipperLib::jtRound, ClipperLib::etOpenRound);
            ClipperLib::Paths buffer;
            offset.Execute(buffer, kHalfWidth_m * kClipperUnitsPerMetre);
            for (const ClipperLib::Path& ring : buffer) vertices += ring.size();
        }
        benchmark::DoNotOptimize(vertices);
    }
    state.counters["roads"] = static_cast<double>(workload.roadLines.size());
}

void BM_GeosBufferRoads(benchmark::State& state) {
    const Workload& workload = workloadFor(static_cast<int>(state.range(0)));
    GeosContext geos;
    std::vector<GEOSGeometry*> lines;
    for (const std::vector<Point2>& line : workload.roadLines) {
        GEOSCoordSequence* sequence = GEOSCoordSeq_create_r(geos.handle, static_cast<unsigned>(line.size()), 2);
        for (std::size_t i = 0; i < line.size(); ++i) GEOSCoordSeq_setXY_r(geos.handle, sequence, static_cast<unsigned>(i), line[i].x, line[i].y);
        lines.push_back(GEOSGeom_createLineString_r(geos.handle, sequence));
    }
    for (auto _ : state) {
        int vertices = 0;
        for (GEOSGeometry* line : lines) {
            GEOSGeometry* buffer = GEOSBuffer_r(geos.handle, line, kHalfWidth_m, kGeosQuadrantSegments);
            vertices += GEOSGetNumCoordinates_r(geos.handle, buffer);
            GEOSGeom_destroy_r(geos.handle, buffer);
        }
        benchmark::DoNotOptimize(vertices);
    }
    for (GEOSGeometry* line : lines) GEOSGeom_destroy_r(geos.handle, line);
    state.counters["roads"] = static_cast<double>(workload.roadLines.size());
}

// --- cell minus roads and landmarks ---

void BM_ClipperCellDifference(benchmark::State& state) {
    const Workload& workload = workloadFor(static_cast<int>(state.range(0)));
    double area = 0.0;
    for (auto _ : state) {
        area = 0.0;
        for (std::size_t c = 0; c < workload.cells.size(); ++c) {
            ClipperLib::Clipper clipper;
            clipper.AddPath(workload.cells[c], ClipperLib::ptSubject, true);
            for (const ClipperLib::Paths* obstacle : workload.obstaclesOfCell[c]) clipper.AddPaths(*obstacle, ClipperLib::ptClip, true);
            ClipperLib::Paths block;
            clipper.Execute(ClipperLib::ctDifference, block, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
            for (const ClipperLib::Path& ring : block) area += ClipperLib::Area(ring);
        }
        benchmark::DoNotOptimize(area);
    }
    state.counters["cells"] = static_cast<double>(workload.cells.size());
    state.counters["blockArea_m2"] = area / (kClipperUnitsPerMetre * kClipperUnitsPerMetre);
}

void BM_GeosCellDifference(benchmark::State& state) {
    const Workload& workload = workloadFor(static_cast<int>(state.range(0)));
    GeosContext geos;
    GEOSContextHandle_t h = geos.handle;
    // Convert once, outside the timing: GEOS would keep its own geometries in a real pipeline too.
    std::vector<GEOSGeometry*> cells;
    for (const ClipperLib::Path& cell : workload.cells) cells.push_back(GEOSGeom_createPolygon_r(h, geosRing(h, cell), nullptr, 0));
    std::vector<std::vector<GEOSGeometry*>> obstacles(workload.cells.size());
    for (std::size_t c = 0; c < workload.cells.size(); ++c)
        for (const ClipperLib::Paths* obstacle : workload.obstaclesOfCell[c]) obstacles[c].push_back(geosPolygons(h, *obstacle));
    double area = 0.0;
    for (auto _ : state) {
        area = 0.0;
        for (std::size_t c = 0; c < cells.size(); ++c) {
            std::vector<GEOSGeometry*> parts;
            for (GEOSGeometry* obstacle : obstacles[c]) parts.push_back(GEOSGeom_clone_r(h, obstacle));
            GEOSGeometry* collection = GEOSGeom_createCollection_r(h, GEOS_GEOMETRYCOLLECTION, parts.data(), static_cast<unsigned>(parts.size()));
            GEOSGeometry* merged = GEOSUnaryUnion_r(h, collection);
            GEOSGeometry* block = GEOSDifference_r(h, cells[c], merged);
            double blockArea = 0.0;
            if (block && GEOSArea_r(h, block, &blockArea)) area += blockArea;
            GEOSGeom_destroy_r(h, block);
            GEOSGeom_destroy_r(h, merged);
            GEOSGeom_destroy_r(h, collection);
        }
        benchmark::DoNotOptimize(area);
    }
    for (auto& list : obstacles)
        for (GEOSGeometry* obstacle : list) GEOSGeom_destroy_r(h, obstacle);
    for (GEOSGeometry* cell : cells) GEOSGeom_destroy_r(h, cell);
    state.counters["cells"] = static_cast<double>(workload.cells.size());
    state.counters["blockArea_m2"] = area;
}

BENCHMARK(BM_ClipperBufferRoads)->Arg(20)->Arg(62)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeosBufferRoads)->Arg(20)->Arg(62)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClipperCellDifference)->Arg(20)->Arg(62)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeosCellDifference)->Arg(20)->Arg(62)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
