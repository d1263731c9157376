#pragma once
/// \file
/// GL programs from the embedded shader files (cw::shaders): compiled per stage with the
/// #include expansion, so a failure names file:line with the driver's log.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "gl/GlObjects.h"

namespace cw::render::gl {

/// Links a program from stage files such as {"gbuffer.vert.glsl", "gbuffer.frag.glsl"}, each
/// with `defines` ("NAME" or "NAME VALUE"). On failure returns std::nullopt and sets error to a
/// first line naming the program and the failing file, then the driver's log annotated with
/// file:line.
std::optional<Program> buildProgram(std::span<const std::string_view> stageFiles, std::span<const std::string> defines,
                                    std::string& error);

/// Convenience for the usual two stages.
std::optional<Program> buildProgram(std::string_view vertexFile, std::string_view fragmentFile,
                                    std::span<const std::string> defines, std::string& error);

}  // namespace cw::render::gl
