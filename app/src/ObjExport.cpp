#include "ObjExport.h"

#include <charconv>
#include <limits>
#include <string>
#include <vector>

#include <cw/core/AtomicFile.h>

namespace cw::app {
namespace {

void appendNumber(std::string& out, float value) {
    char buffer[32];
    const auto written = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, written.ptr);
}

void appendNumber(std::string& out, std::size_t value) {
    char buffer[32];
    const auto written = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.append(buffer, written.ptr);
}

}  // namespace

ObjExportStats writeLoaObj(const scene::SceneFile& scene, std::uint32_t level, const std::filesystem::path& path) {
    const std::uint32_t bit = scene::loaBit(level);
    const auto vertices = scene.vertices();
    const auto indices = scene.indices();
    constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> objIndex(vertices.size(), kUnused);
    std::vector<std::uint32_t> used;
    std::vector<std::uint32_t> faces;
    for (const scene::SceneMesh& mesh : scene.meshes()) {
        if ((mesh.loaMask & bit) == 0) continue;
        for (std::uint32_t i = mesh.firstIndex; i < mesh.firstIndex + mesh.indexCount; ++i) {
            const std::uint32_t vertex = indices[i];
            if (objIndex[vertex] == kUnused) {
                objIndex[vertex] = static_cast<std::uint32_t>(used.size());
                used.push_back(vertex);
            }
            faces.push_back(objIndex[vertex]);
        }
    }
    std::string text;
    text.reserve(used.size() * 64 + faces.size() * 12);
    text.append("# citywall LOA ").append(std::to_string(level)).append(", city frame (x east, y north, z up), metres\n");
    for (const std::uint32_t vertex : used) {
        const scene::SceneVertex& v = vertices[vertex];
        text.append("v ");
        appendNumber(text, v.position_m[0]);
        text.push_back(' ');
        appendNumber(text, v.position_m[1]);
        text.push_back(' ');
        appendNumber(text, v.position_m[2]);
        const auto normal = scene::unpackNormal(v.normalAndFlags);
        text.append("\nvn ");
        appendNumber(text, normal[0]);
        text.push_back(' ');
        appendNumber(text, normal[1]);
        text.push_back(' ');
        appendNumber(text, normal[2]);
        text.push_back('\n');
    }
    for (std::size_t i = 0; i + 2 < faces.size(); i += 3) {
        text.append("f");
        for (std::size_t corner = 0; corner < 3; ++corner) {
            const std::size_t objVertex = faces[i + corner] + 1;  // OBJ counts from 1
            text.push_back(' ');
            appendNumber(text, objVertex);
            text.append("//");
            appendNumber(text, objVertex);
        }
        text.push_back('\n');
    }
    writeFileAtomically(path, text);
    return {used.size(), faces.size() / 3};
}

}  // namespace cw::app
