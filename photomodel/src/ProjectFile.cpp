// PROJECT.json: parsing and the checks that make every malformed file one line naming the entry.

#include <cw/photomodel/Project.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include <cw/core/Error.h>

namespace cw::photomodel {
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 3> kBoxLikeParams{"width_m", "depth_m", "height_m"};
constexpr std::array<std::string_view, 2> kRoundParams{"radius_m", "height_m"};

/// Throws "file: where: what".
struct Context {
    std::string file;
    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        throw Error(file, where.empty() ? what : where + ": " + what);
    }
};

void checkKeys(const Context& c, const std::string& where, const json& object, std::initializer_list<std::string_view> allowed) {
    if (!object.is_object()) c.fail(where, "expected an object");
    for (const auto& [key, value] : object.items()) {
        bool known = false;
        for (std::string_view a : allowed) known = known || key == a;
        if (!known) c.fail(where, "unknown key '" + key + "'");
    }
}

const json& required(const Context& c, const std::string& where, const json& object, const char* key) {
    if (!object.contains(key)) c.fail(where, std::string("missing key '") + key + "'");
    return object.at(key);
}

double finiteNumber(const Context& c, const std::string& where, const json& value) {
    if (!value.is_number()) c.fail(where, "expected a number");
    const double number = value.get<double>();
    if (!std::isfinite(number)) c.fail(where, "not a finite number");
    return number;
}

template <std::size_t N>
std::array<double, N> finiteNumbers(const Context& c, const std::string& where, const json& value) {
    if (!value.is_array() || value.size() != N) c.fail(where, "expected " + std::to_string(N) + " numbers");
    std::array<double, N> numbers{};
    for (std::size_t i = 0; i < N; ++i) numbers[i] = finiteNumber(c, where, value[i]);
    return numbers;
}

std::string text(const Context& c, const std::string& where, const json& value) {
    if (!value.is_string() || value.get<std::string>().empty()) c.fail(where, "expected a non-empty string");
    return value.get<std::string>();
}

std::optional<PrimitiveType> primitiveOf(std::string_view name) {
    for (PrimitiveType type : {PrimitiveType::Box, PrimitiveType::Wedge, PrimitiveType::Hip, PrimitiveType::Pyramid,
                               PrimitiveType::Cylinder, PrimitiveType::Cone})
        if (primitiveName(type) == name) return type;
    return std::nullopt;
}

Photo parsePhoto(const Context& c, const std::string& where, const json& entry, std::set<std::string>& ids,
                 const CameraLoader& loadCamera) {
    checkKeys(c, where, entry, {"id", "image", "camera", "guess"});
    Photo photo;
    photo.id = text(c, where + ": id", required(c, where, entry, "id"));
    if (!ids.insert(photo.id).second) c.fail(where, "photo id '" + photo.id + "' is used twice");
    photo.image = text(c, where + ": image", required(c, where, entry, "image"));
    photo.camera = text(c, where + ": camera", required(c, where, entry, "camera"));
    if (entry.contains("guess")) {
        const json& guess = entry["guess"];
        checkKeys(c, where + ": guess", guess, {"position_m", "look_at_m"});
        const auto p = finiteNumbers<3>(c, where + ": guess: position_m", required(c, where + ": guess", guess, "position_m"));
        const auto a = finiteNumbers<3>(c, where + ": guess: look_at_m", required(c, where + ": guess", guess, "look_at_m"));
        photo.guess = PoseGuess{{p[0], p[1], p[2]}, {a[0], a[1], a[2]}};
        const glm::dvec3 forward = photo.guess->look_at_m - photo.guess->position_m;
        if (glm::length(forward) < 1e-6 || glm::length(glm::cross(forward, glm::dvec3(0, 0, 1))) < 1e-6 * glm::length(forward))
            c.fail(where + ": guess", "look_at_m must differ from position_m and not be straight above or below it");
    }
    try {
        photo.intrinsics = loadCamera(photo.camera);
    } catch (const Error& error) {
        c.fail(where + ": camera", error.what());
    }
    return photo;
}

Block parseBlock(const Context& c, const std::string& where, const json& entry, const std::map<std::string, int>& earlier) {
    checkKeys(c, where, entry, {"id", "type", "params", "parent", "offset_m", "yaw_deg", "position_m"});
    Block block;
    block.id = text(c, where + ": id", required(c, where, entry, "id"));
    if (earlier.contains(block.id)) c.fail(where, "block id '" + block.id + "' is used twice");
    const std::string typeName = text(c, where + ": type", required(c, where, entry, "type"));
    const std::optional<PrimitiveType> type = primitiveOf(typeName);
    if (!type) c.fail(where, "unknown block type '" + typeName + "' (expected box, wedge, hip, pyramid, cylinder or cone)");
    block.type = *type;
    const json& params = required(c, where, entry, "params");
    if (!params.is_object()) c.fail(where + ": params", "expected an object");
    const std::string blockName = "block '" + block.id + "' (" + typeName + ")";
    for (const auto& [key, value] : params.items()) {
        bool known = false;
        for (std::string_view name : parameterNames(block.type)) known = known || key == name;
        if (!known) c.fail(where + ": params", blockName + " has no parameter '" + key + "'");
    }
    for (std::string_view name : parameterNames(block.type)) {
        const std::string key(name);
        if (!params.contains(key)) c.fail(where + ": params", blockName + " needs '" + key + "'");
        const double value = finiteNumber(c, where + ": params: " + key, params[key]);
        if (value <= 0.0) c.fail(where + ": params: " + key, "must be positive");
        block.params.push_back(value);
    }
    if (block.type == PrimitiveType::Hip && block.params[0] < block.params[1])
        c.fail(where + ": params", blockName + ": a hip roof needs width_m >= depth_m (its ridge runs along x)");
    if (entry.contains("yaw_deg")) block.yaw_deg = finiteNumber(c, where + ": yaw_deg", entry["yaw_deg"]);
    if (earlier.empty()) {
        if (entry.contains("parent")) c.fail(where, "the first block has no parent (it stands on the ground)");
        if (entry.contains("offset_m")) c.fail(where, "the first block is placed by position_m, not offset_m");
        if (entry.contains("position_m")) {
            const auto p = finiteNumbers<3>(c, where + ": position_m", entry["position_m"]);
            block.position_m = {p[0], p[1], p[2]};
        }
        return block;
    }
    if (entry.contains("position_m")) c.fail(where, "only the first block has position_m (the others stand on a parent)");
    const std::string parent = text(c, where + ": parent", required(c, where, entry, "parent"));
    const auto found = earlier.find(parent);
    if (found == earlier.end())
        c.fail(where, "parent '" + parent + "' is no earlier block (a parent must come before its children)");
    block.parent = found->second;
    if (entry.contains("offset_m")) {
        const auto o = finiteNumbers<2>(c, where + ": offset_m", entry["offset_m"]);
        block.offset_m = {o[0], o[1]};
    }
    return block;
}

ParameterRef parseParameter(const Context& c, const std::string& where, const json& value, const Project& project,
                            const std::map<std::string, int>& blocks) {
    const std::string name = text(c, where, value);
    const std::size_t dot = name.find('.');
    const auto found = dot == std::string::npos ? blocks.end() : blocks.find(name.substr(0, dot));
    if (found == blocks.end()) c.fail(where, "'" + name + "' names no block (expected block.parameter)");
    const Block& block = project.blocks[static_cast<std::size_t>(found->second)];
    const auto names = parameterNames(block.type);
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name.substr(dot + 1)) return {found->second, static_cast<int>(i)};
    c.fail(where, "block '" + block.id + "' (" + std::string(primitiveName(block.type)) + ") has no parameter '" +
                      name.substr(dot + 1) + "'");
}

EdgeObservation parseEdge(const Context& c, const std::string& where, const json& entry, const Project& project,
                          const std::map<std::string, int>& photos, const std::map<std::string, int>& blocks) {
    checkKeys(c, where, entry, {"photo", "block", "edge", "segment_px"});
    EdgeObservation edge;
    const std::string photo = text(c, where + ": photo", required(c, where, entry, "photo"));
    if (!photos.contains(photo)) c.fail(where, "photo '" + photo + "' is no photo of the project");
    edge.photo = photos.at(photo);
    const std::string blockId = text(c, where + ": block", required(c, where, entry, "block"));
    if (!blocks.contains(blockId)) c.fail(where, "block '" + blockId + "' is no block of the project");
    edge.block = blocks.at(blockId);
    const Block& block = project.blocks[static_cast<std::size_t>(edge.block)];
    const std::string blockName = "block '" + block.id + "' (" + std::string(primitiveName(block.type)) + ")";
    const json& which = required(c, where, entry, "edge");
    const bool round = vertexCount(block.type) == 0;
    if (which.is_string()) {
        const std::string name = which.get<std::string>();
        const std::map<std::string, EdgeKind> kinds{{"silhouette-left", EdgeKind::SilhouetteLeft},
                                                     {"silhouette-right", EdgeKind::SilhouetteRight},
                                                     {"rim-top", EdgeKind::RimTop},
                                                     {"rim-bottom", EdgeKind::RimBottom}};
        if (!kinds.contains(name)) c.fail(where, "unknown edge '" + name + "' (expected [i, j], silhouette-left, silhouette-right, rim-top or rim-bottom)");
        if (!round) c.fail(where, blockName + " has no edge '" + name + "' (it has numbered vertices)");
        edge.kind = kinds.at(name);
        if (edge.kind == EdgeKind::RimTop && block.type == PrimitiveType::Cone)
            c.fail(where, blockName + " has no rim-top (its top is the apex)");
    } else {
        if (!which.is_array() || which.size() != 2 || !which[0].is_number_integer() || !which[1].is_number_integer())
            c.fail(where, "edge must be [i, j] (two vertex numbers) or a silhouette or rim name");
        if (round) c.fail(where, blockName + " has no numbered vertices (use silhouette-left/-right or rim-top/-bottom)");
        for (int k = 0; k < 2; ++k) {
            const long long v = which[k].get<long long>();
            if (v < 0 || v >= vertexCount(block.type)) c.fail(where, blockName + " has no vertex " + std::to_string(v));
            edge.vertices[static_cast<std::size_t>(k)] = static_cast<int>(v);
        }
        if (edge.vertices[0] == edge.vertices[1]) c.fail(where, "edge [i, j] needs two different vertices");
    }
    edge.segment_px = finiteNumbers<4>(c, where + ": segment_px", required(c, where, entry, "segment_px"));
    if (std::hypot(edge.segment_px[2] - edge.segment_px[0], edge.segment_px[3] - edge.segment_px[1]) < 1.0)
        c.fail(where + ": segment_px", "the segment is shorter than 1 px");
    return edge;
}

const json& requiredArray(const Context& c, const json& root, const char* key) {
    const json& value = required(c, "", root, key);
    if (!value.is_array()) c.fail(key, "expected an array");
    return value;
}

}  // namespace

std::string_view primitiveName(PrimitiveType type) noexcept {
    switch (type) {
    case PrimitiveType::Box: return "box";
    case PrimitiveType::Wedge: return "wedge";
    case PrimitiveType::Hip: return "hip";
    case PrimitiveType::Pyramid: return "pyramid";
    case PrimitiveType::Cylinder: return "cylinder";
    case PrimitiveType::Cone: return "cone";
    }
    return "block";
}

std::span<const std::string_view> parameterNames(PrimitiveType type) noexcept {
    if (type == PrimitiveType::Cylinder || type == PrimitiveType::Cone) return kRoundParams;
    return kBoxLikeParams;
}

int vertexCount(PrimitiveType type) noexcept {
    switch (type) {
    case PrimitiveType::Box: return 8;
    case PrimitiveType::Wedge:
    case PrimitiveType::Hip: return 6;
    case PrimitiveType::Pyramid: return 5;
    default: return 0;
    }
}

std::string parameterLabel(const Project& project, ParameterRef ref) {
    const Block& block = project.blocks[static_cast<std::size_t>(ref.block)];
    return block.id + "." + std::string(parameterNames(block.type)[static_cast<std::size_t>(ref.param)]);
}

std::string edgeLabel(const Project& project, const EdgeObservation& edge) {
    const Block& block = project.blocks[static_cast<std::size_t>(edge.block)];
    std::string label = "block '" + block.id + "' (" + std::string(primitiveName(block.type)) + ") ";
    switch (edge.kind) {
    case EdgeKind::Vertices:
        return label + "edge [" + std::to_string(edge.vertices[0]) + ", " + std::to_string(edge.vertices[1]) + "]";
    case EdgeKind::SilhouetteLeft: return label + "silhouette-left";
    case EdgeKind::SilhouetteRight: return label + "silhouette-right";
    case EdgeKind::RimTop: return label + "rim-top";
    case EdgeKind::RimBottom: return label + "rim-bottom";
    }
    return label;
}

Project parseProject(std::string_view text, const std::filesystem::path& source, const CameraLoader& loadCamera) {
    const Context c{source.string()};
    json root;
    try {
        root = json::parse(text);
    } catch (const json::exception& error) {
        c.fail("", std::string("not JSON: ") + error.what());
    }
    checkKeys(c, "", root, {"photos", "blocks", "equal", "fixed", "edges"});
    Project project;
    project.source = source;
    std::set<std::string> photoIds;
    std::map<std::string, int> photos, blocks;
    const json& photoEntries = requiredArray(c, root, "photos");
    for (std::size_t i = 0; i < photoEntries.size(); ++i) {
        project.photos.push_back(parsePhoto(c, "photos[" + std::to_string(i) + "]", photoEntries[i], photoIds, loadCamera));
        photos[project.photos.back().id] = static_cast<int>(i);
    }
    const json& blockEntries = requiredArray(c, root, "blocks");
    if (blockEntries.empty()) c.fail("blocks", "the model has no blocks");
    for (std::size_t i = 0; i < blockEntries.size(); ++i) {
        project.blocks.push_back(parseBlock(c, "blocks[" + std::to_string(i) + "]", blockEntries[i], blocks));
        blocks[project.blocks.back().id] = static_cast<int>(i);
    }
    if (root.contains("equal")) {
        if (!root["equal"].is_array()) c.fail("equal", "expected an array of [a, b] pairs");
        for (std::size_t i = 0; i < root["equal"].size(); ++i) {
            const std::string where = "equal[" + std::to_string(i) + "]";
            const json& pair = root["equal"][i];
            if (!pair.is_array() || pair.size() != 2) c.fail(where, "expected [\"block.parameter\", \"block.parameter\"]");
            project.equal.push_back({parseParameter(c, where, pair[0], project, blocks),
                                     parseParameter(c, where, pair[1], project, blocks)});
        }
    }
    if (root.contains("fixed")) {
        if (!root["fixed"].is_object()) c.fail("fixed", "expected an object {\"block.parameter\": value}");
        for (const auto& [key, value] : root["fixed"].items()) {
            const std::string where = "fixed: " + key;
            const double number = finiteNumber(c, where, value);
            if (number <= 0.0) c.fail(where, "must be positive");
            project.fixed.emplace_back(parseParameter(c, where, json(key), project, blocks), number);
        }
    }
    const json& edgeEntries = requiredArray(c, root, "edges");
    for (std::size_t i = 0; i < edgeEntries.size(); ++i)
        project.edges.push_back(parseEdge(c, "edges[" + std::to_string(i) + "]", edgeEntries[i], project, photos, blocks));
    return project;
}

Project readProjectFile(const std::filesystem::path& path) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) throw Error(path.string(), "cannot open the project file");
    std::stringstream content;
    content << stream.rdbuf();
    const std::filesystem::path folder = path.parent_path();
    return parseProject(content.str(), path, [&](const std::filesystem::path& camera) {
        return tracking::readCameraJson(camera.is_absolute() ? camera : folder / camera);
    });
}

}  // namespace cw::photomodel
