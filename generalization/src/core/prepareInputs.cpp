#include "core/PreparedInputs.h"

#include "ClipperConvert.h"
#include "cutIntoTiles.h"
#include "core/RoadArrangement.h"
#include "parallel.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace cw::generalization::core {
namespace {

constexpr const char* kSource = "generalization";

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

std::vector<PreparedRoad> prepareRoads(const CityModel& city, std::vector<Warning>& warnings) {
    std::vector<PreparedRoad> roads;
    for (std::size_t r = 0; r < city.roads.size(); ++r) {
        const Road& road = city.roads[r];
        bool finite = true;
        std::vector<Point2> line = cleanLine(road.line, finite);
        if (!finite) {
            warnings.push_back({kSource, road.sourceId, "road has non-finite coordinates"});
            continue;
        }
        if (line.size() < 2) {
            warnings.push_back({kSource, road.sourceId, "road has fewer than two distinct points"});
            continue;
        }
        roads.push_back({static_cast<std::uint32_t>(r), road.weight, std::move(line), {}});
    }
    return roads;
}

std::vector<PreparedWater> prepareWater(const CityModel& city, std::vector<Warning>& warnings) {
    std::vector<PreparedWater> water;
    for (std::size_t w = 0; w < city.water.size(); ++w) {
        const WaterArea& area = city.water[w];
        ClipperLib::Paths paths = isFinite(area.area) ? toOrientedClipperPaths(area.area) : ClipperLib::Paths{};
        if (paths.empty() || !(pathsArea_m2(paths) > 0.0)) {
            warnings.push_back({kSource, area.sourceId, "water area is degenerate"});
            continue;
        }
        water.push_back({static_cast<std::uint32_t>(w), std::move(paths)});
    }
    return water;
}

Box2 frameAround(const PreparedInputs& inputs) {
    Box2 data;
    for (const PreparedBuilding& building : inputs.buildings)
        if (building.valid) data.add(building.box);
    for (const PreparedRoad& road : inputs.roads)
        for (const Point2& point : road.line) data.add(point);
    for (const PreparedWater& area : inputs.water) data.add(boundsOf(area.paths));
    return data.expanded(kFrameMargin_m);
}

}  // namespace

PreparedInputs prepareInputs(const CityModel& city, unsigned threads, std::vector<Warning>& warnings) {
    PreparedInputs inputs;
    inputs.buildings = prepareBuildings(city, threads, warnings);
    inputs.roads = prepareRoads(city, warnings);
    inputs.water = prepareWater(city, warnings);
    inputs.frame = frameAround(inputs);
    return inputs;
}

double halfWidthFor(const GeneralizationOptions& options, int weight) {
    if (options.roadHalfWidth_m.empty()) return 0.0;
    const int index = std::clamp(weight, 0, static_cast<int>(options.roadHalfWidth_m.size()) - 1);
    return options.roadHalfWidth_m[static_cast<std::size_t>(index)];
}

void tileWater(const PreparedWater& water, const Box2& frame, std::vector<ClipperLib::Paths>& tiles) {
    const Box2 box = boundsOf(water.paths);
    const bool small = box.max.x - box.min.x <= kGridCell_m && box.max.y - box.min.y <= kGridCell_m;
    if (small) {
        tiles.push_back(water.paths);
        return;
    }
    for (ClipperLib::Paths& piece : cutIntoTiles(water.paths, frame.min, kGridCell_m)) tiles.push_back(std::move(piece));
}

}  // namespace cw::generalization::core
