#pragma once
/// \file
/// One eye's depth buffer as the renderer drew it (Renderer::probedDepth()): what comfort stereo
/// measures its focus from, and what tests reproject into the other eye to measure disparity.
///
/// CPU only: plain values, any thread.

#include <cstddef>
#include <limits>
#include <vector>

#include <cw/render/StereoViews.h>

namespace cw::render {

struct DepthImage {
    Eye eye = Eye::Mono;  ///< the eye it was drawn for
    int width_px = 0;     ///< the eye's viewport size
    int height_px = 0;
    double near_m = 0.0;  ///< the projection's near plane (Frustum::near_m), wall metres
    /// Reversed-Z depth as reversedZProjection() gives it: 1 at the near plane, falling toward 0 at
    /// infinity, exactly 0 where nothing was drawn (the sky). Rows bottom first, as GL reads them.
    std::vector<float> depth;

    bool empty() const noexcept { return depth.empty(); }
    float at(int x_px, int y_px) const noexcept {
        return depth[static_cast<std::size_t>(y_px) * static_cast<std::size_t>(width_px) + static_cast<std::size_t>(x_px)];
    }
    /// Distance from the eye along its view axis (-z of the eye frame), wall metres; infinity for the sky.
    double distanceAt_m(int x_px, int y_px) const noexcept {
        const float d = at(x_px, y_px);
        return d > 0.0f ? near_m / static_cast<double>(d) : std::numeric_limits<double>::infinity();
    }
};

}  // namespace cw::render
