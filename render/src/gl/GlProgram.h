#pragma once
/// \file
/// GL programs from the embedded shader files (cw::shaders): compiled per stage with the
/// #include expansion, so a failure names file:line with the driver's log.

#include <span>
#include <string>
#include <string_view>

#include "gl/GlObjects.h"

namespace cw::render::gl {

/// Links a program from stage files such as {"gbuffer.vert.glsl", "gbuffer.frag.glsl"}, each
/// with `defines` ("NAME" or "NAME VALUE"). Throws cw::Error naming the program or the failing
/// file ("gbuffer.frag.glsl: shader compile failed: ..."), followed by the driver's log annotated
/// with file:line, its lines joined by "; " so that the message stays one line.
Program buildProgram(std::span<const std::string_view> stageFiles, std::span<const std::string> defines);

/// Convenience for the usual two stages.
Program buildProgram(std::string_view vertexFile, std::string_view fragmentFile, std::span<const std::string> defines);

}  // namespace cw::render::gl
