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
//                  "texture": "castle.png", // optional, relative to the manifest: for materials without
//                                           // a texture of their own (an OBJ without its .mtl)
//                  "name": "Castle"}]}
//
// The renderer draws the model itself, textured (cadMeshes.h); generalization sees the footprint.

#include "CadManifest.h"
#include "CadScene.h"
#include "ClipperConvert.h"
#include "SourceData.h"
#include "unionFromAbove.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

namespace cw::generalization::detail {

namespace {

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

struct ModelShape {
    ClipperLib::Paths triangles;  // seen from above, counter-clockwise, metres relative to the position
    double zMin_m = std::numeric_limits<double>::infinity();
    double zMax_m = -std::numeric_limits<double>::infinity();
};

ModelShape loadShape(const CadManifestEntry& entry, const glm::dmat3& rotation, const std::string& manifestPath) {
    const std::string file = entry.file.string();
    if (!std::filesystem::is_regular_file(entry.file)) throwInputError(file, "CAD model not found (listed in " + manifestPath + ")");
    Assimp::Importer importer;
    const aiScene* scene = &readCadScene(importer, file, CadDetail::Shape);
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
    std::string text;
    {
        std::ifstream stream(path, std::ios::binary);
        if (!stream) throwInputError(path, "cannot open");
        text.assign(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
    }
    const std::filesystem::path manifestPath(path);
    const std::filesystem::path directory = std::filesystem::absolute(manifestPath).parent_path();
    const CadManifest manifest = parseCadManifest(text, path, directory);
    const std::string& crs = manifest.crs;
    std::string lower = crs;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    data.crs = lower == "local" ? kCityFrameCrs : crs;

    const std::string manifestName = manifestPath.filename().string();
    for (std::size_t i = 0; i < manifest.models.size(); ++i) {
        const CadManifestEntry& entry = manifest.models[i];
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
        if (entry.texture) model.texture = std::filesystem::absolute(*entry.texture).lexically_normal().string();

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
