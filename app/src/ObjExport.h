#pragma once
// One LOA of a baked scene as a Wavefront OBJ file: the geometry `citywall bench render` hands to
// OpenSceneGraph's osgviewer, which reads no glTF, so both draw exactly the same triangles.

#include <cstdint>
#include <filesystem>

#include <cw/scene/SceneFile.h>

namespace cw::app {

struct ObjExportStats {
    std::size_t vertices = 0;
    std::size_t triangles = 0;
};

/// Writes every mesh that LOA `level` shows, with per-vertex normals, in the city frame (z up),
/// atomically. \throws cw::Error naming the file on failure.
ObjExportStats writeLoaObj(const scene::SceneFile& scene, std::uint32_t level, const std::filesystem::path& path);

}  // namespace cw::app
