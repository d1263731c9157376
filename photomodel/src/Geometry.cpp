// The non-template half of Geometry.h: parameter layout and the primitives' faces.

#include <cw/photomodel/Geometry.h>

#include <algorithm>

namespace cw::photomodel {
namespace {

// Counter-clockwise seen from outside (glTF's front faces), base first.
const std::vector<Face> kBoxFaces{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
// Wedge and hip share their topology: two slopes from the eaves to the ridge v4-v5, two end faces.
const std::vector<Face> kRoofFaces{{0, 3, 2, 1}, {0, 1, 5, 4}, {2, 3, 4, 5}, {1, 2, 5}, {3, 0, 4}};
const std::vector<Face> kPyramidFaces{{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};

}  // namespace

std::vector<int> parameterOffsets(const Project& project) {
    std::vector<int> offsets{0};
    for (const Block& block : project.blocks) offsets.push_back(offsets.back() + static_cast<int>(block.params.size()));
    return offsets;
}

std::vector<double> initialParameters(const Project& project) {
    std::vector<double> params;
    for (const Block& block : project.blocks) params.insert(params.end(), block.params.begin(), block.params.end());
    return params;
}

std::span<const Face> primitiveFaces(PrimitiveType type) noexcept {
    switch (type) {
    case PrimitiveType::Box: return kBoxFaces;
    case PrimitiveType::Wedge:
    case PrimitiveType::Hip: return kRoofFaces;
    case PrimitiveType::Pyramid: return kPyramidFaces;
    default: return {};
    }
}

std::vector<std::array<int, 2>> primitiveEdges(PrimitiveType type) {
    std::vector<std::array<int, 2>> edges;
    for (const Face& face : primitiveFaces(type))
        for (std::size_t i = 0; i < face.size(); ++i) {
            const int a = face[i], b = face[(i + 1) % face.size()];
            edges.push_back({std::min(a, b), std::max(a, b)});
        }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    return edges;
}

}  // namespace cw::photomodel
