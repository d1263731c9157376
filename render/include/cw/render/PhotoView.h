#pragma once
/// \file
/// The window contents of `citywall texture pick`: a photo under a 2D view transform with the
/// facade quad's edges and corner handles drawn over it, a magnifier around the active corner
/// (kMagnifierZoom screen pixels per photo pixel, with a crosshair), the quad rectified live
/// through its homography on the GPU, and a status line.
///
///     PhotoView view = PhotoView::create(photo);   // needs the window's GL context current
///     while (...) { view.draw(frame, window->framebufferSize()); window->swapBuffers(); }
///
/// Screen coordinates are framebuffer pixels from the upper-left corner, y down; photo
/// coordinates have pixel centres at integers (cw/textures/TextureGraph.h's corners_px).

#include <array>
#include <memory>
#include <string>

#include <glm/vec2.hpp>

#include <cw/render/ImageFile.h>

namespace cw::render {

struct PhotoViewFrame {
    /// T_screen_image: screen = image_px * scale + offset_px.
    double scale = 1.0;
    glm::dvec2 offset_px{0.0};
    std::array<glm::dvec2, 4> corners_px{};  ///< upper-left, upper-right, lower-right, lower-left
    int activeCorner = -1;                   ///< highlighted, and magnified when `magnify`; -1: none
    bool magnify = false;
    double previewAspect = 1.0;              ///< width / height of the rectified preview
    std::string status;                      ///< one line in the upper-left corner; empty: none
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
