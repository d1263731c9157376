// writeClosedMesh(): PLY, OBJ and STL, the formats simulation tools read.

#include <cw/core/AtomicFile.h>
#include <cw/generalization/terrain.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace cw::generalization {
namespace {

template <class T>
void append(std::string& bytes, T value) {  // little-endian hosts only (x86-64, arm64)
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    bytes.append(raw, sizeof(T));
}

// Doubles: city coordinates of a few kilometres lose centimetres in float.
std::string ply(const ClosedMesh& mesh) {
    std::string bytes = "ply\nformat binary_little_endian 1.0\ncomment citywall watertight city, metres, city frame\n";
    bytes += "element vertex " + std::to_string(mesh.vertices.size()) +
             "\nproperty double x\nproperty double y\nproperty double z\n";
    bytes += "element face " + std::to_string(mesh.triangles.size()) + "\nproperty list uchar uint vertex_indices\nend_header\n";
    for (const glm::dvec3& v : mesh.vertices) append(bytes, v.x), append(bytes, v.y), append(bytes, v.z);
    for (const auto& t : mesh.triangles) {
        append(bytes, std::uint8_t{3});
        for (std::uint32_t i : t) append(bytes, i);
    }
    return bytes;
}

std::string obj(const ClosedMesh& mesh) {
    std::string text = "# citywall watertight city, metres, city frame (x east, y north, z up)\n";
    char line[128];
    for (const glm::dvec3& v : mesh.vertices) {
        std::snprintf(line, sizeof line, "v %.4f %.4f %.4f\n", v.x, v.y, v.z);
        text += line;
    }
    for (const auto& t : mesh.triangles) {
        std::snprintf(line, sizeof line, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
        text += line;
    }
    return text;
}

std::string stl(const ClosedMesh& mesh) {
    std::string bytes(80, '\0');
    const char header[] = "citywall watertight city, metres, city frame";
    std::memcpy(bytes.data(), header, sizeof header - 1);
    append(bytes, static_cast<std::uint32_t>(mesh.triangles.size()));
    for (const auto& t : mesh.triangles) {
        const glm::dvec3 a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
        glm::dvec3 normal = glm::cross(b - a, c - a);
        const double length = glm::length(normal);
        if (length > 0.0) normal /= length;
        for (const glm::dvec3& v : {normal, a, b, c}) {
            append(bytes, static_cast<float>(v.x)), append(bytes, static_cast<float>(v.y)), append(bytes, static_cast<float>(v.z));
        }
        append(bytes, std::uint16_t{0});
    }
    return bytes;
}

}  // namespace

void writeClosedMesh(const std::filesystem::path& path, const ClosedMesh& mesh) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    std::string bytes;
    if (extension == ".ply") {
        bytes = ply(mesh);
    } else if (extension == ".obj") {
        bytes = obj(mesh);
    } else if (extension == ".stl") {
        bytes = stl(mesh);
    } else {
        throw std::runtime_error("cannot write " + path.string() + ": unknown mesh format (use .ply, .obj or .stl)");
    }
    writeFileAtomically(path, std::string_view(bytes));
}

}  // namespace cw::generalization
