#include "gl/GlProgram.h"

#include <array>
#include <vector>

#include <cw/core/Error.h>
#include <cw/shaders/ShaderLibrary.h>

namespace cw::render::gl {
namespace {

GLenum glStage(shaders::ShaderStage stage) {
    switch (stage) {
        case shaders::ShaderStage::Vertex: return GL_VERTEX_SHADER;
        case shaders::ShaderStage::Fragment: return GL_FRAGMENT_SHADER;
        case shaders::ShaderStage::Compute: return GL_COMPUTE_SHADER;
        case shaders::ShaderStage::Geometry: return GL_GEOMETRY_SHADER;
    }
    return GL_VERTEX_SHADER;
}

std::string infoLog(GLuint object, bool isProgram) {
    GLint length = 0;
    if (isProgram) glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
    else glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
    if (isProgram) glGetProgramInfoLog(object, length, nullptr, log.data());
    else glGetShaderInfoLog(object, length, nullptr, log.data());
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    return log;
}

std::string programName(std::span<const std::string_view> stageFiles) {
    std::string name;
    for (const std::string_view file : stageFiles) name.append(name.empty() ? "" : " + ").append(file);
    return name;
}

// A driver's log is several lines; a cw::Error message is one, so its lines are joined by "; ".
std::string joinedLines(std::string_view log) {
    std::string joined;
    while (!log.empty()) {
        const std::size_t end = log.find('\n');
        std::string_view line = log.substr(0, end);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (!line.empty()) joined.append(joined.empty() ? "" : "; ").append(line);
        if (end == std::string_view::npos) break;
        log.remove_prefix(end + 1);
    }
    return joined;
}

}  // namespace

Program buildProgram(std::span<const std::string_view> stageFiles, std::span<const std::string> defines) {
    Program program(glCreateProgram());
    std::vector<Shader> stages;
    for (const std::string_view file : stageFiles) {
        const shaders::ExpandedShader expanded =
            withContext("shader program " + programName(stageFiles), [&] { return shaders::expandShader(file, defines); });
        Shader& shader = stages.emplace_back(glCreateShader(glStage(*shaders::stageOf(file))));
        const char* source = expanded.source.c_str();
        glShaderSource(shader.id(), 1, &source, nullptr);
        glCompileShader(shader.id());
        GLint compiled = GL_FALSE;
        glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &compiled);
        if (compiled != GL_TRUE) {
            throw Error(file, "shader compile failed: " +
                                  joinedLines(shaders::annotateShaderLog(infoLog(shader.id(), false), expanded)));
        }
        glAttachShader(program.id(), shader.id());
    }
    glLinkProgram(program.id());
    for (const Shader& shader : stages) glDetachShader(program.id(), shader.id());
    GLint linked = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &linked);
    if (linked != GL_TRUE) {
        throw Error("shader program " + programName(stageFiles),
                    "link failed: " + joinedLines(infoLog(program.id(), true)));
    }
    return program;
}

Program buildProgram(std::string_view vertexFile, std::string_view fragmentFile, std::span<const std::string> defines) {
    const std::array<std::string_view, 2> files{vertexFile, fragmentFile};
    return buildProgram(files, defines);
}

}  // namespace cw::render::gl
