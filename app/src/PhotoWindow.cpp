#include "PhotoWindow.h"

#include <cstdio>

#include <cw/core/Error.h>

namespace cw::app {

glm::ivec2 parseWindowSize(const std::string& text) {
    int width = 0, height = 0;
    char by = 0;
    if (std::sscanf(text.c_str(), "%d%c%d", &width, &by, &height) != 3 || by != 'x' || width < 64 || height < 64)
        throw Error("--window-size " + text + ": expected WIDTHxHEIGHT, each at least 64");
    return {width, height};
}

std::unique_ptr<render::GlWindow> openPhotoWindow(glm::ivec2 size_px, const std::string& title) {
    render::WindowOptions options;
    options.width_px = size_px.x;
    options.height_px = size_px.y;
    options.title = title;
    return render::GlWindow::create(options);
}

}  // namespace cw::app
