#pragma once
/// \file
/// The window contents of `citywall texture pick` and `citywall model mark`: a photo under a 2D
/// view transform with the facade quad's edges and corner handles drawn over it (pick), coloured
/// overlay lines (mark), a magnifier around the active corner or a given point (kMagnifierZoom
/// screen pixels per photo pixel, with a crosshair), the quad rectified live through its
/// homography on the GPU (pick), and a status line.
///
///     PhotoView view = PhotoView::create(photo);   // needs the window's GL context current
///     while (...) { view.draw(frame, window->framebufferSize()); window->swapBuffers(); }
///
/// Screen coordinates are framebuffer pixels from the upper-left corner, y down; photo
/// coordinates have pixel centres at integers (cw/textures/TextureGraph.h's corners_px).

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cw/render/ImageFile.h>

namespace cw::render {

/// A line drawn over the photo (and in the magnifier): a polyline in photo pixels.
struct OverlayPolyline {
    std::vector<glm::dvec2> points_px;  ///< photo pixels, pixel centres at integers
    glm::vec3 colour{1.0f};             ///< 0..1, written as it is (like the photo's bytes)
    float width_px = 1.5f;              ///< screen pixels, at every zoom
};

struct PhotoViewFrame {
    /// T_screen_image: screen = image_px * scale + offset_px.
    double scale = 1.0;
    glm::dvec2 offset_px{0.0};
    std::array<glm::dvec2, 4> corners_px{};  ///< upper-left, upper-right, lower-right, lower-left
    int activeCorner = -1;                   ///< highlighted, and magnified when `magnify`; -1: none
    bool magnify = false;
    double previewAspect = 1.0;              ///< width / height of the rectified preview
    std::string status;                      ///< one line in the upper-left corner; empty: none
    /// Texture pick's quad, its handles and the rectified preview; false: the photo and the overlays only.
    bool showQuad = true;
    std::vector<OverlayPolyline> overlays;   ///< over the photo, in order (the last on top)
    /// Where the magnifier looks (photo pixels) when `magnify` and no corner is active.
    std::optional<glm::dvec2> magnifyAt_px;
};

class PhotoView {
public:
    static constexpr double kMagnifierZoom = 8.0;

    /// Uploads `photo` (RGBA or RGB, 8 bits, rows top first) with mipmaps and builds the program.
    /// \throws cw::Error when the photo exceeds the GL's texture size or the program does not build.
    static PhotoView create(const Image& photo);
    ~PhotoView();
    PhotoView(PhotoView&&) noexcept;
    PhotoView& operator=(PhotoView&&) noexcept;

    /// Clears the default framebuffer and draws `frame` into it.
    void draw(const PhotoViewFrame& frame, glm::ivec2 framebuffer_px) noexcept;

private:
    struct Impl;
    explicit PhotoView(std::unique_ptr<Impl> impl) noexcept;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace cw::render
