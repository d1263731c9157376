#include <cw/shaders/ShaderLibrary.h>

#include <cw/core/Error.h>

#include <algorithm>
#include <regex>
#include <sstream>

namespace cw::shaders {
namespace {

bool endsWith(std::string_view text, std::string_view suffix) {
    return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

std::string_view trimmed(std::string_view text) {
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
    return text;
}

class Expander {
public:
    explicit Expander(ExpandedShader& out) : m_out(out) {}

    /// Appends `file` (number `fileNumber`) with its includes; the caller wrote the #line before it.
    void append(const ShaderFile& file, int fileNumber, std::span<const std::string> defines) {
        std::string_view rest = file.source;
        int lineNumber = 0;
        while (!rest.empty()) {
            const std::size_t end = rest.find('\n');
            const std::string_view line = rest.substr(0, end);
            rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
            ++lineNumber;
            const std::string_view directive = trimmed(line);
            if (fileNumber == 0 && lineNumber == 1) {
                if (!directive.starts_with("#version")) fail(file.name, lineNumber, "the stage file must start with #version");
                m_out.source.append(line).push_back('\n');
                for (const std::string& define : defines) m_out.source.append("#define ").append(define).push_back('\n');
                m_out.source.append("#line 2 0\n");
                continue;
            }
            if (!directive.starts_with("#include")) {
                m_out.source.append(line).push_back('\n');
                continue;
            }
            const std::string_view argument = trimmed(directive.substr(8));
            if (argument.size() < 3 || argument.front() != '"' || argument.back() != '"')
                fail(file.name, lineNumber, "#include wants a quoted file name");
            const std::string_view includedName = argument.substr(1, argument.size() - 2);
            const ShaderFile* included = findShaderFile(includedName);
            if (!included) fail(file.name, lineNumber, "no shader file \"" + std::string(includedName) + "\"");
            if (std::find(m_out.files.begin(), m_out.files.end(), includedName) == m_out.files.end()) {
                const int includedNumber = static_cast<int>(m_out.files.size());
                m_out.files.emplace_back(includedName);
                m_out.source.append("#line 1 ").append(std::to_string(includedNumber)).push_back('\n');
                append(*included, includedNumber, {});
            }
            m_out.source.append("#line ").append(std::to_string(lineNumber + 1)).push_back(' ');
            m_out.source.append(std::to_string(fileNumber)).push_back('\n');
        }
    }

private:
    [[noreturn]] static void fail(std::string_view file, int line, const std::string& what) {
        throw Error(std::string(file) + ":" + std::to_string(line), what);
    }

    ExpandedShader& m_out;
};

}  // namespace

const ShaderFile* findShaderFile(std::string_view name) noexcept {
    for (const ShaderFile& file : shaderFiles()) {
        if (file.name == name) return &file;
    }
    return nullptr;
}

std::optional<ShaderStage> stageOf(std::string_view name) noexcept {
    if (endsWith(name, ".vert.glsl")) return ShaderStage::Vertex;
    if (endsWith(name, ".frag.glsl")) return ShaderStage::Fragment;
    if (endsWith(name, ".comp.glsl")) return ShaderStage::Compute;
    if (endsWith(name, ".geom.glsl")) return ShaderStage::Geometry;
    return std::nullopt;
}

std::string_view glslangStageName(ShaderStage stage) noexcept {
    switch (stage) {
        case ShaderStage::Vertex: return "vert";
        case ShaderStage::Fragment: return "frag";
        case ShaderStage::Compute: return "comp";
        case ShaderStage::Geometry: return "geom";
    }
    return "vert";
}

ExpandedShader expandShader(std::string_view name, std::span<const std::string> defines) {
    const ShaderFile* file = findShaderFile(name);
    if (!file) throw Error("no shader file \"" + std::string(name) + "\" is embedded");
    if (!stageOf(name)) throw Error(name, "not a stage file (<program>.<vert|frag|comp|geom>.glsl)");
    ExpandedShader out;
    out.files.emplace_back(name);
    Expander(out).append(*file, 0, defines);
    return out;
}

std::string annotateShaderLog(std::string_view log, const ExpandedShader& shader) {
    // Mesa "0:12(5): error", NVIDIA "0(12) : error", glslang "ERROR: 0:12: '...'".
    static const std::regex kLocation(R"((\d+):(\d+)\(\d+\):|(\d+)\((\d+)\) ?:|(\d+):(\d+):)");
    std::ostringstream out;
    std::istringstream lines{std::string(log)};
    for (std::string line; std::getline(lines, line);) {
        std::smatch match;
        if (std::regex_search(line, match, kLocation)) {
            const int group = match[1].matched ? 1 : (match[3].matched ? 3 : 5);
            const std::size_t number = std::stoul(match[group].str());
            if (number < shader.files.size()) {
                out << line.substr(0, static_cast<std::size_t>(match.position(0))) << shader.files[number] << ':'
                    << match[group + 1].str() << ':' << line.substr(static_cast<std::size_t>(match.position(0) + match.length(0)))
                    << '\n';
                continue;
            }
        }
        out << line << '\n';
    }
    return out.str();
}

}  // namespace cw::shaders
