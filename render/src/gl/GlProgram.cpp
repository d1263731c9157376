#include "gl/GlProgram.h"

#include <array>
#include <vector>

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

}  // namespace

std::optional<Program> buildProgram(std::span<const std::string_view> stageFiles, std::span<const std::string> defines,
                                    std::string& error) {
    Program program(glCreateProgram());
    std::vector<Shader> stages;
    for (const std::string_view file : stageFiles) {
        std::string expandError;
        const auto expanded = shaders::expandShader(file, defines, expandError);
        if (!expanded) {
            error = "shader program " + programName(stageFiles) + ": " + expandError;
            return std::nullopt;
        }
        Shader& shader = stages.emplace_back(glCreateShader(glStage(*shaders::stageOf(file))));
        const char* source = expanded->source.c_str();
        glShaderSource(shader.id(), 1, &source, nullptr);
        glCompileShader(shader.id());
        GLint compiled = GL_FALSE;
        glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &compiled);
        if (compiled != GL_TRUE) {
            error = std::string(file) + ": shader compile failed\n" +
                    shaders::annotateShaderLog(infoLog(shader.id(), false), *expanded);
            return std::nullopt;
        }
        glAttachShader(program.id(), shader.id());
    }
    glLinkProgram(program.id());
    for (const Shader& shader : stages) glDetachShader(program.id(), shader.id());
    GLint linked = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &linked);
    if (linked != GL_TRUE) {
        error = "shader program " + programName(stageFiles) + ": link failed\n" + infoLog(program.id(), true);
        return std::nullopt;
    }
    return program;
}

std::optional<Program> buildProgram(std::string_view vertexFile, std::string_view fragmentFile,
                                    std::span<const std::string> defines, std::string& error) {
    const std::array<std::string_view, 2> files{vertexFile, fragmentFile};
    return buildProgram(files, defines, error);
}

}  // namespace cw::render::gl
