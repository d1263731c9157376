#pragma once
/// \file
/// The renderer's GLSL sources, embedded at build time from shaders/*.glsl, and their #include
/// expansion.
///
/// A stage file is named `<program>.<stage>.glsl` (stage: vert, frag, comp, geom) and starts with
/// `#version`; any file may `#include "other.glsl"` on a line of its own (each file at most once
/// per stage, like `#pragma once`). Expansion numbers the files (the stage file is 0) and writes
/// GLSL `#line <line> <file number>` directives, so a driver's or glslang's log can be mapped back
/// to file:line by annotateShaderLog().
///
///     const ExpandedShader expanded = expandShader("gbuffer.frag.glsl", {"SHADOWS 1"});  // throws cw::Error
///     if (!compile(expanded.source, log)) fail(annotateShaderLog(log, expanded));

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cw::shaders {

struct ShaderFile {
    std::string_view name;    ///< path relative to shaders/, e.g. "gbuffer.frag.glsl"
    std::string_view source;
};

/// Every embedded file, sorted by name.
std::span<const ShaderFile> shaderFiles() noexcept;

/// The embedded file of that name, or nullptr.
const ShaderFile* findShaderFile(std::string_view name) noexcept;

enum class ShaderStage { Vertex, Fragment, Compute, Geometry };

/// The stage a file name says (".vert.glsl", ...); std::nullopt for include files.
std::optional<ShaderStage> stageOf(std::string_view name) noexcept;

/// glslang's name of a stage: "vert", "frag", "comp", "geom".
std::string_view glslangStageName(ShaderStage stage) noexcept;

struct ExpandedShader {
    std::string source;              ///< ready for glShaderSource
    std::vector<std::string> files;  ///< file number (as in #line) -> name
};

/// The stage file `name` with its includes expanded and `defines` ("NAME" or "NAME VALUE") added
/// after #version. Throws cw::Error naming the file and line when a file is missing, an include
/// is malformed or the stage file has no #version first.
ExpandedShader expandShader(std::string_view name, std::span<const std::string> defines);

/// A compiler log with every location it recognises ("0:12(5):" from Mesa, "0(12) :" from NVIDIA,
/// "ERROR: 0:12:" from glslang) rewritten to "file.glsl:12:".
std::string annotateShaderLog(std::string_view log, const ExpandedShader& shader);

}  // namespace cw::shaders
