#include <cw/render/PhotoView.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <epoxy/gl.h>
#include <glm/mat3x3.hpp>

#include <cw/core/Error.h>

#include "gl/GlObjects.h"
#include "gl/GlProgram.h"
#include "passes/LegendOverlay.h"

namespace cw::render {
namespace {

// Uniform locations of photo_view.frag.glsl.
enum Uniform : GLint {
    kMode = 0,
    kFramebufferHeight = 1,
    kScale = 2,
    kOffset = 3,
    kCorners = 4,
    kActiveCorner = 8,
    kCrosshair = 9,
    kViewport = 10,
    kImageFromUnit = 11,
    kShowQuad = 14,
};
// overlay_lines.vert.glsl's.
constexpr GLint kLinesFramebuffer = 0;
constexpr GLuint kLinesBinding = 0;

constexpr int kMargin_px = 12;
constexpr int kBorder_px = 2;
constexpr int kTopReserve_px = 44;  // below the status line

// The homography taking the unit square's (0, 0), (1, 0), (1, 1), (0, 1) to the quad's corners
// (Heckbert's square-to-quad): image = H (u, v, 1) with v down, as rectify's output rows run.
glm::mat3 imageFromUnit(const std::array<glm::dvec2, 4>& q) {
    const glm::dvec2 s = q[0] - q[1] + q[2] - q[3];
    double g = 0.0, h = 0.0;
    if (std::abs(s.x) > 1e-12 || std::abs(s.y) > 1e-12) {
        const glm::dvec2 d1 = q[1] - q[2], d2 = q[3] - q[2];
        const double den = d1.x * d2.y - d2.x * d1.y;
        if (std::abs(den) > 1e-12) {
            g = (s.x * d2.y - d2.x * s.y) / den;
            h = (d1.x * s.y - s.x * d1.y) / den;
        }
    }
    // Columns: the u, v and constant terms of (x, y, w).
    const glm::dvec3 u(q[1].x - q[0].x + g * q[1].x, q[1].y - q[0].y + g * q[1].y, g);
    const glm::dvec3 v(q[3].x - q[0].x + h * q[3].x, q[3].y - q[0].y + h * q[3].y, h);
    const glm::dvec3 c(q[0].x, q[0].y, 1.0);
    return glm::mat3(glm::vec3(u), glm::vec3(v), glm::vec3(c));
}

struct Rect {
    int x_px, y_px, width_px, height_px;  // GL: origin lower left
};

// One overlay vertex: screen pixels (upper left, y down) and colour.
struct LineVertex {
    float x_px, y_px;
    float r, g, b;
};

// Each segment a quad of its width, lengthened by half the width at both ends so that the
// segments of a polyline overlap at their joints instead of leaving notches.
void appendLines(std::vector<LineVertex>& out, const OverlayPolyline& line, double scale, glm::dvec2 offset_px) {
    for (std::size_t i = 1; i < line.points_px.size(); ++i) {
        const glm::dvec2 a = line.points_px[i - 1] * scale + offset_px, b = line.points_px[i] * scale + offset_px;
        const glm::dvec2 ab = b - a;
        const double length = std::hypot(ab.x, ab.y);
        if (!(length > 1e-9) || !std::isfinite(length)) continue;
        const glm::dvec2 along = ab / length * (0.5 * line.width_px), across(-along.y, along.x);
        const glm::dvec2 corners[4] = {a - along - across, b + along - across, b + along + across, a - along + across};
        for (int k : {0, 1, 2, 0, 2, 3})
            out.push_back({static_cast<float>(corners[k].x), static_cast<float>(corners[k].y), line.colour.r, line.colour.g, line.colour.b});
    }
}

}  // namespace

struct PhotoView::Impl {
    gl::Program program;
    gl::VertexArray emptyVao;
    gl::Texture photo;
    passes::LegendOverlay status;
    gl::Program linesProgram;
    gl::VertexArray linesVao;
    gl::Buffer linesBuffer;
    std::vector<LineVertex> lineScratch;

    // The overlays under the view (scale, offset_px), clipped to `clip` (GL rectangle).
    void drawLines(const std::vector<OverlayPolyline>& lines, double scale, glm::dvec2 offset_px, const Rect& clip,
                   glm::ivec2 framebuffer_px) noexcept {
        lineScratch.clear();
        for (const OverlayPolyline& line : lines) appendLines(lineScratch, line, scale, offset_px);
        if (lineScratch.empty()) return;
        glNamedBufferData(linesBuffer.id(), static_cast<GLsizeiptr>(lineScratch.size() * sizeof(LineVertex)), lineScratch.data(),
                          GL_STREAM_DRAW);
        glViewport(0, 0, framebuffer_px.x, framebuffer_px.y);
        glScissor(clip.x_px, clip.y_px, clip.width_px, clip.height_px);
        glUseProgram(linesProgram.id());
        glProgramUniform2f(linesProgram.id(), kLinesFramebuffer, static_cast<float>(framebuffer_px.x), static_cast<float>(framebuffer_px.y));
        glBindVertexArray(linesVao.id());
        glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(lineScratch.size()));
        glBindVertexArray(emptyVao.id());
        glUseProgram(program.id());
    }

    void drawPass(const Rect& where, int framebufferHeight_px) const noexcept {
        glViewport(where.x_px, where.y_px, where.width_px, where.height_px);
        glScissor(where.x_px, where.y_px, where.width_px, where.height_px);
        glProgramUniform1f(program.id(), kFramebufferHeight, static_cast<float>(framebufferHeight_px));
        glProgramUniform4f(program.id(), kViewport, float(where.x_px), float(where.y_px), float(where.width_px), float(where.height_px));
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }

    // A light frame around an inset, so that it reads as separate from the photo under it.
    static void frame(const Rect& inset) noexcept {
        glScissor(inset.x_px - kBorder_px, inset.y_px - kBorder_px, inset.width_px + 2 * kBorder_px, inset.height_px + 2 * kBorder_px);
        const float white[4] = {0.9f, 0.9f, 0.9f, 1.0f};
        glClearNamedFramebufferfv(0, GL_COLOR, 0, white);
    }

    void setView(double scale, glm::dvec2 offset_px, const std::array<glm::dvec2, 4>& corners_px) const noexcept {
        glProgramUniform1f(program.id(), kScale, static_cast<float>(scale));
        glProgramUniform2f(program.id(), kOffset, static_cast<float>(offset_px.x), static_cast<float>(offset_px.y));
        for (int i = 0; i < 4; ++i)
            glProgramUniform2f(program.id(), kCorners + i, static_cast<float>(corners_px[static_cast<std::size_t>(i)].x),
                               static_cast<float>(corners_px[static_cast<std::size_t>(i)].y));
    }
};

PhotoView PhotoView::create(const Image& photo) {
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    if (photo.width <= 0 || photo.height <= 0 || photo.width > maxSize || photo.height > maxSize)
        throw Error("render::PhotoView: a " + std::to_string(photo.width) + "x" + std::to_string(photo.height) +
                    " photo does not fit a GL texture (at most " + std::to_string(maxSize) + " px a side)");
    if (photo.channels != 3 && photo.channels != 4) throw Error("render::PhotoView: the photo must be RGB or RGBA");
    auto impl = std::make_unique<Impl>(Impl{gl::buildProgram("fullscreen.vert.glsl", "photo_view.frag.glsl", {}),
                                            gl::createVertexArray(), gl::createTexture(GL_TEXTURE_2D),
                                            passes::LegendOverlay::create(passes::LegendOverlay::PanelStyle::StatusLine),
                                            gl::buildProgram("overlay_lines.vert.glsl", "overlay_lines.frag.glsl", {}),
                                            gl::createVertexArray(), gl::createBuffer(), {}});
    const GLuint vao = impl->linesVao.id();
    glVertexArrayVertexBuffer(vao, kLinesBinding, impl->linesBuffer.id(), 0, sizeof(LineVertex));
    glVertexArrayAttribFormat(vao, 0, 2, GL_FLOAT, GL_FALSE, offsetof(LineVertex, x_px));
    glVertexArrayAttribFormat(vao, 1, 3, GL_FLOAT, GL_FALSE, offsetof(LineVertex, r));
    for (GLuint attribute : {0u, 1u}) {
        glVertexArrayAttribBinding(vao, attribute, kLinesBinding);
        glEnableVertexArrayAttrib(vao, attribute);
    }
    // Mipmapped: a 12-megapixel photo fitted into a window is minified several times over.
    const int levels = 1 + static_cast<int>(std::floor(std::log2(std::max(photo.width, photo.height))));
    const GLuint texture = impl->photo.id();
    glTextureStorage2D(texture, levels, GL_RGBA8, photo.width, photo.height);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    glTextureSubImage2D(texture, 0, 0, 0, photo.width, photo.height, photo.channels == 4 ? GL_RGBA : GL_RGB, GL_UNSIGNED_BYTE,
                        photo.pixels.data());
    glGenerateTextureMipmap(texture);
    glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return PhotoView(std::move(impl));
}

PhotoView::PhotoView(std::unique_ptr<Impl> impl) noexcept : m_impl(std::move(impl)) {}
PhotoView::~PhotoView() = default;
PhotoView::PhotoView(PhotoView&&) noexcept = default;
PhotoView& PhotoView::operator=(PhotoView&&) noexcept = default;

void PhotoView::draw(const PhotoViewFrame& frame, glm::ivec2 framebuffer_px) noexcept {
    Impl& impl = *m_impl;
    const int width = framebuffer_px.x, height = framebuffer_px.y;
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_SCISSOR_TEST);
    glUseProgram(impl.program.id());
    glBindVertexArray(impl.emptyVao.id());
    glBindTextureUnit(0, impl.photo.id());

    glProgramUniform1i(impl.program.id(), kMode, 0);
    glProgramUniform1i(impl.program.id(), kActiveCorner, frame.showQuad ? frame.activeCorner : -1);
    glProgramUniform1i(impl.program.id(), kShowQuad, frame.showQuad ? 1 : 0);
    glProgramUniform1i(impl.program.id(), kCrosshair, 0);
    impl.setView(frame.scale, frame.offset_px, frame.corners_px);
    impl.drawPass({0, 0, width, height}, height);
    impl.drawLines(frame.overlays, frame.scale, frame.offset_px, {0, 0, width, height}, framebuffer_px);

    // What the magnifier looks at: the active corner, else the point it is given.
    std::optional<glm::dvec2> focus_px;
    if (frame.showQuad && frame.activeCorner >= 0) focus_px = frame.corners_px[static_cast<std::size_t>(frame.activeCorner)];
    else if (frame.magnifyAt_px) focus_px = frame.magnifyAt_px;
    // The insets keep to the side away from it, so they never hide it.
    const bool focusOnRight = focus_px && focus_px->x * frame.scale + frame.offset_px.x > 0.5 * width;
    const auto columnX = [&](int insetWidth_px) { return focusOnRight ? kMargin_px : width - kMargin_px - insetWidth_px; };
    int top_px = height - kTopReserve_px;  // GL y of the next inset's upper edge

    if (frame.magnify && focus_px) {
        const int side = std::max(32, std::min(240, std::min(width, height) / 3));
        const Rect inset{columnX(side), top_px - side, side, side};
        Impl::frame(inset);
        glUseProgram(impl.program.id());
        // The focus at the inset's centre, each photo pixel kMagnifierZoom screen pixels wide.
        const glm::dvec2 centre_px(inset.x_px + 0.5 * side, height - inset.y_px - 0.5 * side);
        const glm::dvec2 offset_px = centre_px - kMagnifierZoom * *focus_px;
        impl.setView(kMagnifierZoom, offset_px, frame.corners_px);
        glProgramUniform1i(impl.program.id(), kCrosshair, 1);
        impl.drawPass(inset, height);
        glProgramUniform1i(impl.program.id(), kCrosshair, 0);
        impl.drawLines(frame.overlays, kMagnifierZoom, offset_px, inset, framebuffer_px);
        top_px = inset.y_px - kMargin_px - kBorder_px;
    }

    const double aspect = std::clamp(frame.previewAspect, 0.05, 20.0);
    const double boxWidth = 0.3 * width, boxHeight = std::max(0.0, std::min(0.45 * height, top_px - kMargin_px - 0.0));
    const int previewWidth = static_cast<int>(std::min(boxWidth, boxHeight * aspect));
    const int previewHeight = static_cast<int>(previewWidth / aspect);
    if (frame.showQuad && previewWidth >= 8 && previewHeight >= 8) {
        const Rect inset{columnX(previewWidth), top_px - previewHeight, previewWidth, previewHeight};
        Impl::frame(inset);
        glUseProgram(impl.program.id());
        glProgramUniform1i(impl.program.id(), kMode, 1);
        const glm::mat3 homography = imageFromUnit(frame.corners_px);
        glProgramUniformMatrix3fv(impl.program.id(), kImageFromUnit, 1, GL_FALSE, &homography[0][0]);
        impl.drawPass(inset, height);
    }
    glDisable(GL_SCISSOR_TEST);

    m_impl->status.setText(frame.status);
    m_impl->status.draw(0, 0, width, height);
}

}  // namespace cw::render
