// libFuzzer target for parseProject() (PROJECT.json of `citywall model solve`, issue 15): any bytes
// give either a project whose every reference holds (parents before children, edges naming photos,
// blocks and vertices that exist, ties and fixed values naming existing parameters, every number
// finite) or a cw::Error whose one-line message starts with the file name. The camera files it
// names are answered by one fixed camera, so the fuzzer explores the project format alone.

#include <cw/core/Error.h>
#include <cw/photomodel/Project.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

constexpr std::string_view kSource = "PROJECT.json";

cw::tracking::CameraIntrinsics someCamera(const std::filesystem::path&) {
    cw::tracking::CameraIntrinsics camera;
    camera.width = 3000;
    camera.height = 2000;
    camera.fx = camera.fy = 2200.0;
    camera.cx = 1499.5;
    camera.cy = 999.5;
    return camera;
}

bool validRef(const cw::photomodel::Project& project, cw::photomodel::ParameterRef ref) {
    if (ref.block < 0 || static_cast<std::size_t>(ref.block) >= project.blocks.size()) return false;
    return ref.param >= 0 && static_cast<std::size_t>(ref.param) < project.blocks[static_cast<std::size_t>(ref.block)].params.size();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace cw::photomodel;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    Project project;
    try {
        project = parseProject(text, std::string(kSource), someCamera);
    } catch (const cw::Error& error) {
        requireOneLineError(error.what(), kSource);
        return 0;
    }
    for (std::size_t b = 0; b < project.blocks.size(); ++b) {
        const Block& block = project.blocks[b];
        require(block.parent < static_cast<int>(b) && block.parent >= -1);
        require(block.params.size() == parameterNames(block.type).size());
        for (const double p : block.params) require(std::isfinite(p));
        require(std::isfinite(block.offset_m.x) && std::isfinite(block.offset_m.y) && std::isfinite(block.yaw_deg));
        require(std::isfinite(block.position_m.x) && std::isfinite(block.position_m.y) && std::isfinite(block.position_m.z));
    }
    for (const EdgeObservation& edge : project.edges) {
        require(edge.photo >= 0 && static_cast<std::size_t>(edge.photo) < project.photos.size());
        require(edge.block >= 0 && static_cast<std::size_t>(edge.block) < project.blocks.size());
        const int vertices = vertexCount(project.blocks[static_cast<std::size_t>(edge.block)].type);
        if (edge.kind == EdgeKind::Vertices)
            for (const int v : edge.vertices) require(v >= 0 && v < vertices);
        else
            require(vertices == 0);
        for (const double c : edge.segment_px) require(std::isfinite(c));
        require(!edgeLabel(project, edge).empty());
    }
    for (const auto& [a, b] : project.equal) require(validRef(project, a) && validRef(project, b));
    for (const auto& [ref, value] : project.fixed) require(validRef(project, ref) && std::isfinite(value));
    for (const Photo& photo : project.photos)
        if (photo.guess) require(std::isfinite(photo.guess->position_m.x) && std::isfinite(photo.guess->look_at_m.z));
    return 0;
}
