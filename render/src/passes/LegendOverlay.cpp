#include "passes/LegendOverlay.h"

#include <cairo.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <utility>

#include "CairoText.h"
#include "gl/GlProgram.h"

namespace cw::render::passes {
namespace {

constexpr GLint kPanelOrigin = 0;  // layout(location = 0) in legend.frag.glsl

constexpr double kTextHeightPerViewportHeight = 0.025;
constexpr int kMinTextHeight_px = 10;
constexpr double kMarginPerViewportHeight = 0.02;
constexpr int kMinMargin_px = 4;
constexpr int kMaxPanelWidth_px = 8192;  // well inside GL_MAX_TEXTURE_SIZE; longer text is cut

struct Rgba {
    double r, g, b, a;
};
constexpr Rgba kBackground{0.06, 0.07, 0.09, 0.72};
constexpr Rgba kForeground{0.96, 0.96, 0.96, 1.0};
constexpr Rgba kArrow{1.0, 0.76, 0.22, 1.0};  // amber: "enlarged", distinct from the white tower

void setColour(cairo_t* cr, const Rgba& colour) {
    cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, colour.a);
}

struct Layout {
    int width_px, height_px;
    double pad_px, iconWidth_px, lineHeight_px, textX_px, baselineY_px;
};

Layout layoutPanel(const cairo_text_extents_t& text, const cairo_font_extents_t& font, int fontSize_px, bool icon) {
    const double size = fontSize_px;
    Layout layout{};
    layout.pad_px = std::ceil(0.45 * size);
    layout.iconWidth_px = icon ? std::ceil(1.05 * size) : 0.0;
    layout.lineHeight_px = std::ceil(font.ascent + font.descent);
    const double gap = icon ? std::ceil(0.4 * size) : 0.0;
    layout.textX_px = layout.pad_px + layout.iconWidth_px + gap;
    layout.baselineY_px = layout.pad_px + std::round(font.ascent);
    const double width = layout.textX_px + std::ceil(std::max(text.x_advance, text.x_bearing + text.width)) + layout.pad_px;
    layout.width_px = std::min(static_cast<int>(width), kMaxPanelWidth_px);
    layout.height_px = static_cast<int>(2.0 * layout.pad_px + layout.lineHeight_px);
    return layout;
}

void roundedRectangle(cairo_t* cr, double x, double y, double w, double h, double r) {
    constexpr double kQuarter = std::numbers::pi / 2.0;
    cairo_new_sub_path(cr);
    cairo_arc(cr, x + w - r, y + r, r, -kQuarter, 0.0);
    cairo_arc(cr, x + w - r, y + h - r, r, 0.0, kQuarter);
    cairo_arc(cr, x + r, y + h - r, r, kQuarter, 2.0 * kQuarter);
    cairo_arc(cr, x + r, y + r, r, 2.0 * kQuarter, 3.0 * kQuarter);
    cairo_close_path(cr);
}

// A TV tower (tapering shaft, sphere, antenna) and an up arrow beside it, in the box
// [x, x + w] x [top, top + h] (cairo's y grows downwards).
void drawIcon(cairo_t* cr, double x, double top, double w, double h) {
    const double bottom = top + h;
    const double towerX = x + 0.3 * w;
    setColour(cr, kForeground);
    cairo_move_to(cr, towerX - 0.13 * w, bottom);
    cairo_line_to(cr, towerX + 0.13 * w, bottom);
    cairo_line_to(cr, towerX + 0.05 * w, top + 0.4 * h);
    cairo_line_to(cr, towerX - 0.05 * w, top + 0.4 * h);
    cairo_close_path(cr);
    cairo_fill(cr);
    cairo_arc(cr, towerX, top + 0.36 * h, 0.14 * h, 0.0, 2.0 * std::numbers::pi);
    cairo_fill(cr);
    cairo_set_line_width(cr, std::max(1.0, 0.06 * w));
    cairo_move_to(cr, towerX, top + 0.3 * h);
    cairo_line_to(cr, towerX, top);
    cairo_stroke(cr);

    const double arrowX = x + 0.8 * w;
    setColour(cr, kArrow);
    cairo_set_line_width(cr, std::max(1.5, 0.11 * w));
    cairo_move_to(cr, arrowX, bottom - 0.08 * h);
    cairo_line_to(cr, arrowX, top + 0.3 * h);
    cairo_stroke(cr);
    cairo_move_to(cr, arrowX, top + 0.04 * h);
    cairo_line_to(cr, arrowX + 0.19 * w, top + 0.38 * h);
    cairo_line_to(cr, arrowX - 0.19 * w, top + 0.38 * h);
    cairo_close_path(cr);
    cairo_fill(cr);
}

}  // namespace

LegendOverlay::LegendOverlay(gl::Program program, gl::VertexArray emptyVao, PanelStyle style) noexcept
    : m_program(std::move(program)), m_emptyVao(std::move(emptyVao)), m_style(style) {}

LegendOverlay LegendOverlay::create(PanelStyle style) {
    gl::Program program = gl::buildProgram("fullscreen.vert.glsl", "legend.frag.glsl", {});
    glObjectLabel(GL_PROGRAM, program.id(), -1, "LegendOverlay");
    return LegendOverlay(std::move(program), gl::createVertexArray(), style);
}

void LegendOverlay::setText(std::string_view text) {
    if (text == m_text) return;
    m_text = text;
    m_rasterValid = false;
}

bool LegendOverlay::rasterise(int fontSize_px) noexcept {
    m_rasterValid = true;  // a failure is not retried every frame, only after the next change
    m_rasterFontSize_px = fontSize_px;
    m_panelWidth_px = 0;
    m_panelHeight_px = 0;
    m_panelTexture.reset();
    if (m_text.empty()) return true;

    // Measure first, then draw at the measured size.
    cairo_text_extents_t textExtents{};
    cairo_font_extents_t fontExtents{};
    if (!detail::measureText(m_text.c_str(), fontSize_px, textExtents, fontExtents)) return false;
    const bool icon = m_style == PanelStyle::LandmarkLegend;
    const Layout layout = layoutPanel(textExtents, fontExtents, fontSize_px, icon);

    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, layout.width_px, layout.height_px);
    cairo_t* cr = cairo_create(surface);
    detail::selectFont(cr, fontSize_px);
    setColour(cr, kBackground);
    roundedRectangle(cr, 0.0, 0.0, layout.width_px, layout.height_px,
                     std::min(0.35 * fontSize_px, 0.5 * layout.height_px));
    cairo_fill(cr);
    if (icon) drawIcon(cr, layout.pad_px, layout.pad_px, layout.iconWidth_px, layout.lineHeight_px);
    setColour(cr, kForeground);
    cairo_move_to(cr, layout.textX_px, layout.baselineY_px);
    cairo_show_text(cr, m_text.c_str());
    const bool drawn = cairo_status(cr) == CAIRO_STATUS_SUCCESS;
    cairo_destroy(cr);
    cairo_surface_flush(surface);
    if (!drawn || cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
        cairo_surface_destroy(surface);
        return false;
    }

    // Cairo's ARGB32 is premultiplied, one native-endian 32-bit word per pixel with alpha in the
    // high byte: GL_BGRA + GL_UNSIGNED_INT_8_8_8_8_REV on any endianness. One row per upload,
    // bottom row first, so neither the stride nor the unpack alignment matters.
    m_panelTexture = gl::createTexture2D(GL_RGBA8, layout.width_px, layout.height_px, GL_NEAREST);
    glObjectLabel(GL_TEXTURE, m_panelTexture.id(), -1, "LegendOverlay panel");
    const unsigned char* pixels = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    for (int row = 0; row < layout.height_px; ++row) {
        glTextureSubImage2D(m_panelTexture.id(), 0, 0, layout.height_px - 1 - row, layout.width_px, 1, GL_BGRA,
                            GL_UNSIGNED_INT_8_8_8_8_REV, pixels + static_cast<std::ptrdiff_t>(row) * stride);
    }
    cairo_surface_destroy(surface);
    m_panelWidth_px = layout.width_px;
    m_panelHeight_px = layout.height_px;
    return true;
}

void LegendOverlay::draw(int viewportX_px, int viewportY_px, int viewportWidth_px, int viewportHeight_px) noexcept {
    assert(viewportWidth_px > 0 && viewportHeight_px > 0 &&
           "cw::render::passes::LegendOverlay::draw(): viewport must be non-empty");
    if (viewportWidth_px <= 0 || viewportHeight_px <= 0) return;
    const int fontSize_px = std::max(kMinTextHeight_px, static_cast<int>(std::lround(kTextHeightPerViewportHeight * viewportHeight_px)));
    if (!m_rasterValid || fontSize_px != m_rasterFontSize_px) rasterise(fontSize_px);
    if (!m_panelTexture) return;

    const int margin_px = std::max(kMinMargin_px, static_cast<int>(std::lround(kMarginPerViewportHeight * viewportHeight_px)));
    const int panelX_px = viewportX_px + margin_px;
    const int panelY_px = m_style == PanelStyle::LandmarkLegend
                              ? viewportY_px + margin_px
                              : std::max(viewportY_px, viewportY_px + viewportHeight_px - margin_px - m_panelHeight_px);
    // Only the part inside the viewport: a long text must not spill into the other eye.
    const int right_px = std::min(panelX_px + m_panelWidth_px, viewportX_px + viewportWidth_px);
    const int top_px = std::min(panelY_px + m_panelHeight_px, viewportY_px + viewportHeight_px);
    if (right_px <= panelX_px || top_px <= panelY_px) return;

    glDisable(GL_DEPTH_TEST);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_CULL_FACE);
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glViewport(panelX_px, panelY_px, right_px - panelX_px, top_px - panelY_px);
    glBindVertexArray(m_emptyVao.id());
    glProgramUniform2i(m_program.id(), kPanelOrigin, panelX_px, panelY_px);
    glUseProgram(m_program.id());
    glBindTextureUnit(0, m_panelTexture.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDisable(GL_BLEND);
    glViewport(viewportX_px, viewportY_px, viewportWidth_px, viewportHeight_px);
}

}  // namespace cw::render::passes
