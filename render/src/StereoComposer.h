#pragma once
/// \file
/// Where the eyes' finished images go and how they reach the window: the composed RGBA8 target
/// (sRGB-encoded colour) at the output size, the eyes' own full-size images where a mode needs
/// them (both for the anaglyph, the right eye for quad-buffer stereo), the Dubois anaglyph pass,
/// the blit to the default framebuffer and the read-back.

#include <string>
#include <vector>

#include <cw/render/ImageFile.h>
#include <cw/render/StereoViews.h>

#include "gl/GlObjects.h"

namespace cw::render::detail {

/// A framebuffer and the viewport in it that one eye's final pass writes to.
struct EyeDestination {
    GLuint framebuffer = 0;
    Viewport viewport;
};

class StereoComposer {
public:
    /// Allocates the targets and, for Anaglyph, builds the compose program (throws cw::Error when it
    /// does not build, gl::buildProgram()).
    static StereoComposer create(StereoMode mode, int width_px, int height_px);

    /// Reallocates the targets for a new output size (> 0).
    void resize(int width_px, int height_px);

    int width_px() const noexcept { return m_width_px; }
    int height_px() const noexcept { return m_height_px; }
    StereoMode mode() const noexcept { return m_mode; }

    /// Where `eye` is finished: its eyeViewport() of the composed image, or (anaglyph, the right
    /// eye of quad-buffer) the whole of its own image.
    EyeDestination destination(Eye eye) const noexcept;
    /// The composed framebuffer (for overlays drawn after compose()).
    GLuint composedFramebuffer() const noexcept { return m_composedFramebuffer.id(); }
    /// The anaglyph: both eye images into the composed one. Nothing to do for the other modes.
    void compose() const noexcept;
    /// Blits to the default framebuffer; see Renderer::present().
    void present(const Viewport& destination, bool quadBuffer) const noexcept;
    /// The composed image, RGB, top row first.
    Image read() const;

private:
    StereoComposer() = default;
    void allocate();

    StereoMode m_mode = StereoMode::Mono;
    int m_width_px = 0;
    int m_height_px = 0;
    gl::Program m_anaglyphProgram;
    gl::VertexArray m_emptyVertexArray;
    gl::Texture m_composed;
    gl::Framebuffer m_composedFramebuffer;
    // Anaglyph: left, right; quad buffer: right.
    std::vector<gl::Texture> m_eyeImages;
    std::vector<gl::Framebuffer> m_eyeFramebuffers;
};

}  // namespace cw::render::detail
