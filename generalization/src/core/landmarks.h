#pragma once
// The landmark phases of generalize() (seed 000 §4.2, §4.3, §5.1): the salience score per
// building, the local landmarks of LOA1's cells, and the dynamic landmarks at the hierarchy's top.
//
//     const std::vector<double> score = salienceScores(city, options);
//     const auto level0 = localLandmarks(city, options, inputs, {cellStart, buildingsByCell, cellOfBuilding}, score);

#include <cw/generalization/generalize.h>

#include "core/PreparedInputs.h"

#include <cstdint>
#include <span>
#include <vector>

namespace cw::generalization::core {

/// LOA1's buildings by cell (compressed rows) and each building's cell (-1: none).
struct CellMembers {
    std::span<const std::uint32_t> cellStart;        ///< buildings of cell c: buildingsByCell[cellStart[c] .. cellStart[c + 1])
    std::span<const std::uint32_t> buildingsByCell;
    std::span<const int> cellOfBuilding;
};

/// GeneralizationOptions::salience, or the heights where it is empty (the paper's criterion).
/// \throws cw::Error when it has not one score per building.
std::vector<double> salienceScores(const CityModel& city, const GeneralizationOptions& options);

/// Eq. 1 on the scores, with the margin; CAD models always count.
std::vector<std::uint32_t> localLandmarks(const CityModel& city, const GeneralizationOptions& options,
                                          const PreparedInputs& inputs, const CellMembers& loa1, std::span<const double> score);

/// The prepared buildings' centres (the hierarchy's vertices), indexed by building.
std::vector<Point2> buildingCentres(const PreparedInputs& inputs);

/// The city's area for the hierarchy's spread: the convex hull of the valid buildings' centres.
double cityArea_m2(const PreparedInputs& inputs);

/// §5.1: the landmarks that stay visible over a distance range of their own.
std::vector<DynamicLandmark> dynamicLandmarks(const CityModel& city, const GeneralizationOptions& options,
                                              const PreparedInputs& inputs, const std::vector<Point2>& centres,
                                              const LandmarkHierarchy& hierarchy);

}  // namespace cw::generalization::core
