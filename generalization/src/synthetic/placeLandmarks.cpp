// The named global landmarks go in before any block is filled, each spiralling out from its planned
// spot until its footprint clears roads and water.

#include <cw/core/Angles.h>
#include "CityBuilder.h"
#include "GlobalLandmarks.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace cw::generalization::synthetic {

void CityBuilder::placeGlobalLandmarks() {
    Random random(streamSeed(m_spec.seed, 7));
    const int count = std::min(m_layout.landmarks, static_cast<int>(kGlobalLandmarks.size()));
    for (int n = 0; n < count; ++n) {
        const GlobalLandmark& landmark = kGlobalLandmarks[static_cast<std::size_t>(n)];
        const Point2 target = polar(landmark.radiusFraction * m_layout.radius_m, radiansFromDegrees(landmark.angle_deg));
        // Align with the district's streets where there is a grid.
        Point2 axis = polar(1.0, random.uniform(0.0, std::numbers::pi));
        for (const Region& region : m_regions)
            if (region.grid >= 0 && region.locator.contains(target))
                axis = m_grids[static_cast<std::size_t>(region.grid)].u;
        Shape shape;
        switch (landmark.shape) {
        case LandmarkShape::Tower:
            shape = roundShape(landmark.size_m, 0.0);
            break;
        case LandmarkShape::Office:
            shape = rectShape(-landmark.size_m / 2, -landmark.size_m / 2, landmark.size_m / 2, landmark.size_m / 2);
            break;
        case LandmarkShape::Slab:
            shape = rectShape(-landmark.size_m / 2, -8.0, landmark.size_m / 2, 8.0);
            break;
        case LandmarkShape::Church:
            shape = crossShape(landmark.size_m, landmark.size_m * 0.3, landmark.size_m * 0.6, landmark.size_m * 0.2);
            for (Point2& p : shape.outer) p.y -= landmark.size_m / 2;
            for (LocalRect& rect : shape.parts) {
                rect.y0 -= landmark.size_m / 2;
                rect.y1 -= landmark.size_m / 2;
            }
            break;
        }
        // Spiral out from the target until the footprint fits between roads and water.
        const double step_m = 7.0;
        for (int attempt = 0; attempt < 3000; ++attempt) {
            const double radius = step_m * std::sqrt(static_cast<double>(attempt));
            const Point2 centre = target + polar(radius, 2.39996323 * attempt);
            if (tryPlace(shape, {centre, axis, perpLeft(axis)}, newGroup(District::Centre, -1), nullptr, n)) break;
            m_groups.pop_back();
        }
    }
}

}  // namespace cw::generalization::synthetic
