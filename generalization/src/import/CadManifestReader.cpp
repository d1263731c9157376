// CAD landmark manifests: a JSON list of detailed models (glTF/GLB, OBJ, 3DS, DAE, X3D, anything
// assimp reads) placed in the city. Each model becomes a CadModel for the renderer and a Building
// (its footprint seen from above, its height the z extent) for generalization.
//
//     {"crs": "local",                      // or any PROJ CRS, e.g. "EPSG:4326" (position = lon, lat, z)
//      "models": [{"file": "castle.obj",    // relative to the manifest
//                  "position": [x, y, z],   // metres in the city frame for "local"
//                  "rotation_deg": [rx, ry, rz],  // or one number: about z; intrinsic x, y, z
//                  "scale": 1.0,            // model units to metres
//                  "up": "y",               // the model's up axis: "y" (glTF, OBJ convention) or "z"
//                  "name": "Castle"}]}

#include "ClipperConvert.h"
#include "SourceData.h"
#include "unionFromAbove.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <nlohmann/json.hpp>

namespace cw::generalization::detail {

namespace {

using nlohmann::json;

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

glm::dmat3 rotationAbout(int axis, double angle_deg) {
    glm::dvec3 axisVector(0.0);
    axisVector[axis] = 1.0;
    return glm::dmat3(glm::rotate(glm::dmat4(1.0), angle_deg / kDegreesPerRadian, axisVector));
}

// Intrinsic rotations about x, then y, then z (CadModel::rotation_deg): R = Rx * Ry * Rz.
glm::dmat3 rotationFromEuler(const glm::dvec3& rotation_deg) {
    return rotationAbout(0, rotation_deg.x) * rotationAbout(1, rotation_deg.y) * rotationAbout(2, rotation_deg.z);
}

// The inverse of rotationFromEuler(). glm matrices are column-major: m[column][row].
glm::dvec3 eulerFromRotation(const glm::dmat3& m) {
    const double sinY = std::clamp(m[2][0], -1.0, 1.0);
    double x = 0.0, y = std::asin(sinY), z = 0.0;
    if (std::abs(sinY) < 1.0 - 1e-9) {
        x = std::atan2(-m[2][1], m[2][2]);
        z = std::atan2(-m[1][0], m[0][0]);
    } else {
        // Gimbal lock: only x + z (or x - z) is defined; put it all in x.
        x = std::atan2(m[1][2], m[1][1]);
    }
    return glm::dvec3(x, y, z) * kDegreesPerRadian;
}

double numberAt(const json& value, const std::string& path, const std::string& what) {
    if (!value.is_number()) throwInputError(path, what + " must be a number");
    return value.get<double>();
}

glm::dvec3 vectorAt(const json& value, const std::string& path, const std::string& what) {
    if (!value.is_array() || value.size() != 3) throwInputError(path, what + " must be an array of three numbers");
    return {numberAt(value[0], path, what), numberAt(value[1], path, what), numberAt(value[2], path, what)};
}

struct ModelEntry {
    std::filesystem::path file;
    glm::dvec3 position{0.0};
    glm::dvec3 rotation_deg{0.0};
    double scale = 1.0;
    bool yUp = true;
    std::string name;
};

ModelEntry parseModel(const json& model, std::size_t index, const std::string& path, const std::filesystem::path& directory) {
    const std::string where = "model " + std::to_string(index);
    if (!model.is_object()) throwInputError(path, where + " is not an object");
    ModelEntry entry;
    bool haveFile = false;
    for (const auto& [key, value] : model.items()) {
        if (key == "file") {
            if (!value.is_string()) throwInputError(path, where + ": \"file\" must be a string");
            entry.file = value.get<std::string>();
            if (entry.file.is_relative()) entry.file = directory / entry.file;
            entry.file = entry.file.lexically_normal();
            haveFile = true;
        } else if (key == "position") {
            entry.position = vectorAt(value, path, where + ": \"position\"");
        } else if (key == "rotation_deg") {
            entry.rotation_deg = value.is_number() ? glm::dvec3(0.0, 0.0, value.get<double>())
                                                   : vectorAt(value, path, where + ": \"rotation_deg\"");
        } else if (key == "scale") {
            entry.scale = numberAt(value, path, where + ": \"scale\"");
            if (!(entry.scale > 0.0) || !std::isfinite(entry.scale)) throwInputError(path, where + ": \"scale\" must be positive");
        } else if (key == "up") {
            const std::string up = value.is_string() ? value.get<std::string>() : std::string();
            if (up != "y" && up != "z") throwInputError(path, where + ": \"up\" must be \"y\" or \"z\"");
            entry.yUp = up == "y";
        } else if (key == "name") {
            if (!value.is_string()) throwInputError(path, where + ": \"name\" must be a string");
            entry.name = value.get<std::string>();
        } else {
            throwInputError(path, where + ": unknown key \"" + key + "\"");
        }
    }
    if (!haveFile) throwInputError(path, where + ": missing \"file\"");
    return entry;
}

struct ModelShape {
    ClipperLib::Paths triangles;  // seen from above, counter-clockwise, metres relative to the position
    double zMin_m = std::numeric_limits<double>::infinity();
    double zMax_m = -std::numeric_limits<double>::infinity();
};

ModelShape loadShape(const ModelEntry& entry, const glm::dmat3& rotation, const std::string& manifestPath) {
    const std::string file = entry.file.string();
    if (!std::filesystem::is_regular_file(entry.file)) throwInputError(file, "CAD model not found (listed in " + manifestPath + ")");
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(
        file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
    if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || scene->mNumMeshes == 0) {
        throwInputError(file, std::string("cannot read CAD model: ") +
                                  (scene ? "no meshes" : importer.GetErrorString()));
    }
    ModelShape shape;
    std::vector<glm::dvec3> vertices;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& mesh = *scene->mMeshes[m];
        vertices.resize(mesh.mNumVertices);
        for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
            const aiVector3D& p = mesh.mVertices[v];
            vertices[v] = rotation * (entry.scale * glm::dvec3(p.x, p.y, p.z));
            shape.zMin_m = std::min(shape.zMin_m, vertices[v].z);
            shape.zMax_m = std::max(shape.zMax_m, vertices[v].z);
        }
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const aiFace& face = mesh.mFaces[f];
            if (face.mNumIndices != 3) continue;  // points and lines after triangulation
            ClipperLib::Path triangle;
            for (unsigned k = 0; k < 3; ++k) {
                const glm::dvec3& p = vertices[face.mIndices[k]];
                triangle.push_back(toClipper(Point2(p.x, p.y)));
            }
            // Walls are edge-on from above; only triangles with area shape the footprint. Each is
            // turned counter-clockwise so that a downward face cannot cancel an upward one.
            if (std::abs(ClipperLib::Area(triangle)) < 1.0) continue;
            if (!ClipperLib::Orientation(triangle)) ClipperLib::ReversePath(triangle);
            shape.triangles.push_back(std::move(triangle));
        }
    }
    return shape;
}

}  // namespace

SourceData readCadManifest(const std::string& path, const ImportOptions& /*options*/) {
    SourceData data;
    data.source = path;
    json manifest;
    {
        std::ifstream stream(path);
        if (!stream) throwInputError(path, "cannot open");
        try {
            manifest = json::parse(stream);
        } catch (const json::exception& error) {
            throwInputError(path, std::string("malformed JSON: ") + error.what());
        }
    }
    if (!manifest.is_object()) throwInputError(path, "a CAD manifest must be a JSON object");
    std::string crs = "local";
    const json* models = nullptr;
    for (const auto& [key, value] : manifest.items()) {
        if (key == "crs") {
            if (!value.is_string()) throwInputError(path, "\"crs\" must be a string");
            crs = value.get<std::string>();
        } else if (key == "models") {
            if (!value.is_array()) throwInputError(path, "\"models\" must be an array");
            models = &value;
        } else {
            throwInputError(path, "unknown key \"" + key + "\"");
        }
    }
    if (!models) throwInputError(path, "missing \"models\"");
    std::string lower = crs;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    data.crs = lower == "local" ? kCityFrameCrs : crs;

    const std::filesystem::path manifestPath(path);
    const std::filesystem::path directory = std::filesystem::absolute(manifestPath).parent_path();
    const std::string manifestName = manifestPath.filename().string();
    for (std::size_t i = 0; i < models->size(); ++i) {
        const ModelEntry entry = parseModel((*models)[i], i, path, directory);
        // A y-up model is first turned z-up (+90 degrees about x), then by the manifest's rotation;
        // CadModel::rotation_deg holds the product, so the renderer needs no up-axis flag.
        const glm::dmat3 upToZ = entry.yUp ? rotationAbout(0, 90.0) : glm::dmat3(1.0);
        const glm::dmat3 rotation = rotationFromEuler(entry.rotation_deg) * upToZ;
        ModelShape shape = loadShape(entry, rotation, path);

        CadModel model;
        model.path = std::filesystem::absolute(entry.file).lexically_normal().string();
        model.position_m = entry.position;
        model.rotation_deg = eulerFromRotation(rotation);
        model.scale = entry.scale;

        const std::string id = manifestName + "#" + std::to_string(i);
        std::size_t otherParts = 0;
        std::vector<Polygon> parts = unionFromAbove(shape.triangles);
        otherParts = parts.empty() ? 0 : parts.size() - 1;
        if (parts.empty()) {
            data.warn(id, "degenerate footprint");
        } else {
            // One model, one building: the largest connected part stands for it (separate little
            // parts, such as a flag beside a tower, would only make slivers in generalization).
            if (otherParts > 0) data.warn(id, "multi-part footprint: kept the largest part");
            Building building;
            building.sourceId = id;
            building.name = entry.name;
            building.footprint = std::move(parts.front());
            building.height_m = shape.zMax_m - shape.zMin_m;
            building.baseZ_m = entry.position.z + shape.zMin_m;
            building.heightSource = HeightSource::CadModel;
            building.cadModel = static_cast<std::int32_t>(data.cadModels.size());
            model.building = static_cast<std::int32_t>(data.buildings.size());
            data.buildings.push_back(std::move(building));
        }
        data.cadModels.push_back(std::move(model));
    }
    return data;
}

}  // namespace cw::generalization::detail
