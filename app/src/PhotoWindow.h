#pragma once
// What the commands that open a window on one photo share (`texture pick`, `model mark`): the exit
// code of a session left without writing, the --window-size option's parser and the window.

#include <memory>
#include <string>

#include <glm/vec2.hpp>

#include <cw/render/GlWindow.h>

namespace cw::app {

/// The exit code of a photo window left without writing (Escape, Q, closing the window).
inline constexpr int kCancelled = 2;

/// --window-size's WIDTHxHEIGHT, each at least 64; throws cw::Error naming the option otherwise.
glm::ivec2 parseWindowSize(const std::string& text);

/// A visible window of `size_px` titled `title`, its context current; throws cw::Error as
/// render::GlWindow::create() does (no display, no GL 4.5 core).
std::unique_ptr<render::GlWindow> openPhotoWindow(glm::ivec2 size_px, const std::string& title);

}  // namespace cw::app
