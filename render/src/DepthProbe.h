#pragma once
/// \file
/// A copy of one eye's depth buffer into a GPU buffer at the end of a frame, read back on demand
/// (Renderer::probedDepth()): the copy is queued without waiting, so a frame loop that reads it
/// after its swap finds the GPU done with it instead of stalling inside the frame.

#include <cstddef>

#include <cw/render/DepthImage.h>

#include "gl/GlObjects.h"

namespace cw::render::detail {

class DepthProbe {
public:
    /// Queues a copy of `depthTexture` (D32F, width_px x height_px, drawn for `eye` with its near
    /// plane at near_m) into the probe's buffer, growing it when needed.
    void capture(GLuint depthTexture, int width_px, int height_px, Eye eye, double near_m) noexcept;

    /// The latest capture; waits for the GPU. Empty before the first.
    DepthImage read() const;

private:
    gl::Buffer m_buffer;
    std::size_t m_capacity_bytes = 0;
    int m_width_px = 0;
    int m_height_px = 0;
    Eye m_eye = Eye::Mono;
    double m_near_m = 0.0;
};

}  // namespace cw::render::detail
