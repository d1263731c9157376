// PROJECT.json written back: the entries parseProject() reads, laid out as a person writes them.

#include <cw/photomodel/ProjectWriter.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>

namespace cw::photomodel {
namespace {

// Ordered, so that a file keeps its keys where its author put them.
using Json = nlohmann::ordered_json;

/// Lines up to this long (with their indent) keep a small entry on one line.
constexpr std::size_t kLineWidth = 120;

int depthOf(const Json& value) {
    if (!value.is_structured()) return 0;
    int deepest = 0;
    for (const Json& member : value) deepest = std::max(deepest, depthOf(member));
    return deepest + 1;
}

std::string oneLine(const Json& value) {
    if (!value.is_structured()) return value.dump();  // nlohmann writes doubles to round-trip exactly
    std::string text = value.is_array() ? "[" : "{";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (!first) text += ", ";
        first = false;
        if (value.is_object()) text += Json(it.key()).dump() + ": ";
        text += oneLine(*it);
    }
    return text + (value.is_array() ? "]" : "}");
}

// A list of numbers (or names) stays on one line, as does an entry at most two deep (an edge
// with its segment, a block with its params) when it fits; anything larger opens up, one member
// a line.
void format(std::string& out, const Json& value, std::size_t indent) {
    const std::string flat = oneLine(value);
    if (!value.is_structured() || value.empty() || (value.is_array() && depthOf(value) == 1) ||
        (depthOf(value) <= 2 && indent + flat.size() <= kLineWidth)) {
        out += flat;
        return;
    }
    const std::string inner(indent + 2, ' ');
    out += value.is_array() ? "[\n" : "{\n";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (!first) out += ",\n";
        first = false;
        out += inner;
        if (value.is_object()) out += Json(it.key()).dump() + ": ";
        format(out, *it, indent + 2);
    }
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "\n" + std::string.
    out += '\n';
    out.append(indent, ' ');
    out += value.is_array() ? ']' : '}';
}

std::string formatted(const Json& root) {
    std::string out;
    format(out, root, 0);
    return out + "\n";
}

Json edgeKindJson(const EdgeObservation& edge) {
    switch (edge.kind) {
    case EdgeKind::Vertices: return Json::array({edge.vertices[0], edge.vertices[1]});
    case EdgeKind::SilhouetteLeft: return "silhouette-left";
    case EdgeKind::SilhouetteRight: return "silhouette-right";
    case EdgeKind::RimTop: return "rim-top";
    case EdgeKind::RimBottom: return "rim-bottom";
    }
    return nullptr;
}

Json edgesJson(const Project& project) {
    Json edges = Json::array();
    for (const EdgeObservation& edge : project.edges) {
        Json entry;
        entry["photo"] = project.photos[static_cast<std::size_t>(edge.photo)].id;
        entry["block"] = project.blocks[static_cast<std::size_t>(edge.block)].id;
        entry["edge"] = edgeKindJson(edge);
        entry["segment_px"] = edge.segment_px;
        edges.push_back(std::move(entry));
    }
    return edges;
}

Json photoJson(const Photo& photo) {
    Json entry;
    entry["id"] = photo.id;
    entry["image"] = photo.image.string();
    entry["camera"] = photo.camera.string();
    if (photo.guess) {
        const PoseGuess& g = *photo.guess;
        entry["guess"] = {{"position_m", {g.position_m.x, g.position_m.y, g.position_m.z}},
                          {"look_at_m", {g.look_at_m.x, g.look_at_m.y, g.look_at_m.z}}};
    }
    return entry;
}

Json blockJson(const Project& project, const Block& block) {
    Json entry;
    entry["id"] = block.id;
    entry["type"] = std::string(primitiveName(block.type));
    if (block.parent >= 0) {
        entry["parent"] = project.blocks[static_cast<std::size_t>(block.parent)].id;
        if (block.offset_m != glm::dvec2(0.0)) entry["offset_m"] = {block.offset_m.x, block.offset_m.y};
    } else if (block.position_m != glm::dvec3(0.0)) {
        entry["position_m"] = {block.position_m.x, block.position_m.y, block.position_m.z};
    }
    if (block.yaw_deg != 0.0) entry["yaw_deg"] = block.yaw_deg;
    Json params = Json::object();
    const auto names = parameterNames(block.type);
    for (std::size_t i = 0; i < names.size() && i < block.params.size(); ++i) params[std::string(names[i])] = block.params[i];
    entry["params"] = std::move(params);
    return entry;
}

}  // namespace

std::string projectJson(const Project& project) {
    Json root;
    root["photos"] = Json::array();
    for (const Photo& photo : project.photos) root["photos"].push_back(photoJson(photo));
    root["blocks"] = Json::array();
    for (const Block& block : project.blocks) root["blocks"].push_back(blockJson(project, block));
    if (!project.equal.empty()) {
        root["equal"] = Json::array();
        for (const auto& [a, b] : project.equal)
            root["equal"].push_back(Json::array({parameterLabel(project, a), parameterLabel(project, b)}));
    }
    if (!project.fixed.empty()) {
        root["fixed"] = Json::object();
        for (const auto& [ref, value] : project.fixed) root["fixed"][parameterLabel(project, ref)] = value;
    }
    root["edges"] = edgesJson(project);
    return formatted(root);
}

std::string editedProjectJson(std::string_view original, const Project& project) {
    Json root;
    try {
        root = Json::parse(original);
    } catch (const Json::exception& error) {
        throw Error(project.source.string(), std::string("not JSON: ") + error.what());
    }
    if (!root.is_object()) throw Error(project.source.string(), "expected an object");
    root["edges"] = edgesJson(project);  // an existing key keeps its place
    return formatted(root);
}

void writeProjectFile(const std::filesystem::path& path, const Project& project) {
    writeFileAtomically(path, projectJson(project));
}

}  // namespace cw::photomodel
