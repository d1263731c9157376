#pragma once
// The JSON of a CAD landmark manifest (format in CadManifestReader.cpp), parsed without reading
// any model: its own translation unit so that the parser can be fuzzed without assimp.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace cw::generalization::detail {

/// One entry of "models", as written in the manifest.
struct CadManifestEntry {
    std::filesystem::path file;    ///< made absolute against the manifest's folder, lexically normal
    glm::dvec3 position{0.0};      ///< in the manifest's CRS (metres for "local")
    glm::dvec3 rotation_deg{0.0};  ///< intrinsic x, y, z
    double scale = 1.0;            ///< model units to metres, positive and finite
    bool yUp = true;               ///< the model's up axis is y (else z)
    std::optional<std::filesystem::path> texture;  ///< like `file`; for materials without a texture of their own
    std::string name;
};

struct CadManifest {
    std::string crs = "local";  ///< as written ("local" in any case, or a PROJ CRS)
    std::vector<CadManifestEntry> models;
};

/// Parses the manifest `text` read from `path`; relative model files are taken against `directory`.
/// \throws InputError "path: what" (naming the model index and key) on malformed input.
CadManifest parseCadManifest(std::string_view text, const std::string& path, const std::filesystem::path& directory);

}  // namespace cw::generalization::detail
