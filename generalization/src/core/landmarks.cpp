#include "core/landmarks.h"

#include <cw/core/Error.h>
#include <cw/generalization/polygon.h>

#include "core/hierarchy.h"
#include "geometry/convexHull.h"
#include "geometry/predicates.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace cw::generalization::core {

// The salience criterion's score per building: the caller's, or the paper's height.
std::vector<double> salienceScores(const CityModel& city, const GeneralizationOptions& options) {
    if (!options.salience.empty()) {
        if (options.salience.size() != city.buildings.size())
            throw Error("generalize: " + std::to_string(options.salience.size()) + " salience scores for " +
                        std::to_string(city.buildings.size()) + " buildings");
        return options.salience;
    }
    std::vector<double> heights(city.buildings.size());
    for (std::size_t b = 0; b < heights.size(); ++b) heights[b] = city.buildings[b].height_m;
    return heights;
}

// Local landmarks of LOA1 (eq. 1): more salient than the cell's mean by k standard deviations of
// the cell's scores and by the margin (with height as the score and no margin, the paper's test).
// CAD models are the detailed landmarks and always count.
std::vector<std::uint32_t> localLandmarks(const CityModel& city, const GeneralizationOptions& options,
                                          const PreparedInputs& inputs, const CellMembers& loa1, std::span<const double> score) {
    const std::size_t cellCount = loa1.cellStart.empty() ? 0 : loa1.cellStart.size() - 1;
    std::vector<double> threshold(cellCount, 0.0);
    for (std::size_t c = 0; c < cellCount; ++c) {
        const std::uint32_t begin = loa1.cellStart[c], end = loa1.cellStart[c + 1];
        if (begin == end) continue;
        double sum = 0.0;
        for (std::uint32_t i = begin; i < end; ++i) sum += score[loa1.buildingsByCell[i]];
        const double mean = sum / (end - begin);
        double squares = 0.0;
        for (std::uint32_t i = begin; i < end; ++i) {
            const double d = score[loa1.buildingsByCell[i]] - mean;
            squares += d * d;
        }
        const double kSigma = options.k * std::sqrt(squares / (end - begin));
        threshold[c] = mean + (options.localMargin > 0.0 ? std::max(kSigma, options.localMargin) : kSigma);
    }
    std::vector<std::uint32_t> level0;
    for (std::size_t b = 0; b < inputs.buildings.size(); ++b) {
        if (!inputs.buildings[b].valid) continue;
        bool landmark = city.buildings[b].cadModel >= 0;
        const int cell = loa1.cellOfBuilding[b];
        if (!landmark && cell >= 0) landmark = score[b] > threshold[static_cast<std::size_t>(cell)];
        if (landmark) level0.push_back(static_cast<std::uint32_t>(b));
    }
    return level0;
}

std::vector<Point2> buildingCentres(const PreparedInputs& inputs) {
    std::vector<Point2> centres(inputs.buildings.size(), Point2{0.0});
    for (std::size_t b = 0; b < inputs.buildings.size(); ++b) centres[b] = inputs.buildings[b].centre;
    return centres;
}

// The city's area for the hierarchy's spread: the convex hull of the valid buildings' centres.
double cityArea_m2(const PreparedInputs& inputs) {
    std::vector<Point2> points;
    for (const auto& building : inputs.buildings)
        if (building.valid) points.push_back(building.centre);
    const std::vector<Point2> hull = geometry::convexHull(
        std::move(points), [](Point2 a, Point2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; },
        [](Point2 o, Point2 a, Point2 b) { return geometry::orientation(o, a, b); });
    return hull.size() < 3 ? 0.0 : std::abs(signedArea_m2(hull));
}

std::vector<DynamicLandmark> dynamicLandmarks(const CityModel& city, const GeneralizationOptions& options,
                                              const PreparedInputs& inputs, const std::vector<Point2>& centres,
                                              const LandmarkHierarchy& hierarchy) {
    const Box2& frame = inputs.frame;
    const double frameDiagonal_m = frame.empty() ? 0.0 : std::hypot(frame.max.x - frame.min.x, frame.max.y - frame.min.y);
    std::vector<DynamicLandmark> landmarks;
    for (const DynamicPick& pick : pickDynamicLandmarks(hierarchy, centres, options.maxDynamicLandmarks)) {
        const Building& building = city.buildings[pick.building];
        DynamicLandmark landmark;
        landmark.building = pick.building;
        landmark.id = pick.building;
        landmark.centre = inputs.buildings[pick.building].centre;
        landmark.baseZ_m = building.baseZ_m;
        landmark.height_m = building.height_m;
        for (const Point2& vertex : building.footprint.outer)
            landmark.radius_m = std::max(landmark.radius_m, std::hypot(vertex.x - landmark.centre.x, vertex.y - landmark.centre.y));
        // A landmark without neighbours at any level is the only one: its reference region is the city.
        landmark.dEnd_m = pick.dEnd_m > 0.0 ? pick.dEnd_m : frameDiagonal_m;
        landmark.dStart_m = std::min(options.dStart_m, landmark.dEnd_m / kMinEndToStartRatio);
        landmark.topLevel = pick.topLevel;
        landmarks.push_back(landmark);
    }
    return landmarks;
}

}  // namespace cw::generalization::core
