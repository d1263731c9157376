#pragma once
/// \file
/// The on-screen note that landmarks are drawn exaggerated (seed 000 §7: users must be told, or
/// they misjudge distances).

#include <epoxy/gl.h>

#include <string>
#include <string_view>

#include "gl/GlObjects.h"

namespace cw::render::passes {

/// A small panel in the lower-left corner of a viewport: a TV-tower glyph with an up arrow and
/// one line of text (or, as a status line, the text alone in the upper-left corner), rasterised with cairo (DejaVu Sans, grey antialiasing, no hinting:
/// deterministic for a given font file) into a premultiplied RGBA8 texture and drawn 1:1 with
/// alpha blending. The text height is 2.5 % of the viewport height (at least 10 px), the
/// margin to the viewport's corner 2 % (at least 4 px). Colours are sRGB-encoded: draw it last,
/// into the 8-bit output (no GL_FRAMEBUFFER_SRGB). Move-only; owns its GL objects, so it needs
/// the context that created it to be current from create() until it is destroyed.
///
///     auto legend = passes::LegendOverlay::create();
///     legend.setText("Landmarks enlarged with distance (up to 1.6\u00d7)");
///     for (const Viewport& eye : eyes)  // after FXAA, into the same framebuffer
///         legend.draw(eye.x_px, eye.y_px, eye.width_px, eye.height_px);
class LegendOverlay {
public:
    enum class PanelStyle {
        LandmarkLegend,  ///< the icon and the text, in the lower-left corner
        StatusLine,      ///< text only, in the upper-left corner (tracking faults)
    };

    /// Compiles its program; throws cw::Error with the log (file:line) when it does not build
    /// (gl::buildProgram()).
    static LegendOverlay create(PanelStyle style = PanelStyle::LandmarkLegend);

    /// The line to show (UTF-8); empty shows nothing. The panel is rasterised again at the next
    /// draw() only when the text (or the viewport height, hence the text size) has changed, so
    /// calling this every frame with the same text costs a string compare.
    void setText(std::string_view text);

    /// Blends the panel into the currently bound draw framebuffer, in the lower-left corner of
    /// the given viewport (framebuffer pixels), clipped to that viewport. Both eyes of a wall
    /// share one viewport height, so they share one raster.
    ///
    /// GL state it changes and leaves changed: the current program, the vertex-array binding
    /// (its own empty VAO), the texture bound to unit 0, the blend function (ONE,
    /// ONE_MINUS_SRC_ALPHA for colour and alpha) and equation (ADD); GL_BLEND is enabled while
    /// drawing and left disabled, as are GL_DEPTH_TEST, GL_STENCIL_TEST and GL_CULL_FACE. The
    /// viewport is left at the given viewport; framebuffer and scissor are the caller's.
    /// Rasterising uploads row by row (any unpack alignment or row length) and needs no
    /// pixel-unpack buffer bound.
    void draw(int viewportX_px, int viewportY_px, int viewportWidth_px, int viewportHeight_px) noexcept;

    /// The panel's size in pixels as last rasterised by draw(); 0 x 0 before or for empty text.
    int panelWidth_px() const noexcept { return m_panelWidth_px; }
    int panelHeight_px() const noexcept { return m_panelHeight_px; }

private:
    LegendOverlay(gl::Program program, gl::VertexArray emptyVao, PanelStyle style) noexcept;

    /// Rasterises m_text at the font size and uploads it; false (and no panel) when cairo fails.
    bool rasterise(int fontSize_px) noexcept;

    gl::Program m_program;
    gl::VertexArray m_emptyVao;
    PanelStyle m_style;
    gl::Texture m_panelTexture;
    std::string m_text;
    bool m_rasterValid = false;  ///< the texture shows m_text at m_rasterFontSize_px
    int m_rasterFontSize_px = 0;
    int m_panelWidth_px = 0;
    int m_panelHeight_px = 0;
};

}  // namespace cw::render::passes
