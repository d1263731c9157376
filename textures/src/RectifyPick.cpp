// A texture graph's rectify node as `texture pick` reads and writes it (RectifyPick.h).

#include <cw/textures/RectifyPick.h>

#include <cmath>
#include <sstream>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>

#include "GraphFile.h"
#include "ImageOps.h"

namespace cw::textures {
namespace {

const detail::GraphNode& rectifyNode(const detail::TextureGraph& graph, const std::string& nodeId) {
    for (const detail::GraphNode& node : graph.nodes) {
        if (node.id != nodeId) continue;
        if (node.op != "rectify") throw Error(detail::nodeLabel(graph, node), "is no rectify node: only those take corners_px");
        return node;
    }
    throw Error(graph.file.string(), "no node '" + nodeId + "'");
}

}  // namespace

RectifyPick readRectifyPick(const std::filesystem::path& graphFile, const std::string& nodeId) {
    const detail::TextureGraph graph = detail::readTextureGraph(graphFile, detail::Corners::MayBeMissing);
    const detail::GraphNode& node = rectifyNode(graph, nodeId);
    RectifyPick pick;
    pick.inputId = graph.nodes[node.inputs.front()].id;
    const std::string label = detail::nodeLabel(graph, node);
    try {
        if (node.settings.contains("corners_px")) pick.corners_px = detail::cornersSetting(node.settings);
    } catch (const Error& error) {
        throw Error(label, error.what());
    }
    const nlohmann::json& size = node.settings["size_m"];
    if (!size.is_array() || size.size() != 2 || !size[0].is_number() || !size[1].is_number() || !(size[0].get<double>() > 0.0) ||
        !(size[1].get<double>() > 0.0))
        throw Error(label, "size_m must be two positive numbers");
    pick.size_m = {size[0].get<double>(), size[1].get<double>()};
    // The photos upstream: the command checks that the one it was given is among them.
    std::vector<bool> upstream(graph.nodes.size(), false);
    upstream[node.inputs.front()] = true;
    const std::filesystem::path graphDir = std::filesystem::absolute(graphFile).parent_path();
    for (std::size_t i = graph.nodes.size(); i-- > 0;) {
        if (!upstream[i]) continue;
        const detail::GraphNode& up = graph.nodes[i];
        for (const std::size_t input : up.inputs) upstream[input] = true;
        if (up.op == "load" && up.settings["file"].is_string()) {
            const std::filesystem::path file(up.settings["file"].get<std::string>());
            pick.photos.push_back(file.is_absolute() ? file : graphDir / file);
        }
    }
    return pick;
}

void writeRectifyCorners(const std::filesystem::path& graphFile, const std::string& nodeId, const Quad_px& corners_px) {
    // Checked as `texture run` reads it first, so a graph this writes is one that runs.
    const detail::TextureGraph graph = detail::readTextureGraph(graphFile, detail::Corners::MayBeMissing);
    const std::string label = detail::nodeLabel(graph, rectifyNode(graph, nodeId));
    if (!isClockwiseConvexQuad(corners_px))
        throw Error(label, "corners_px must be a convex quad given upper-left, upper-right, lower-right, lower-left");
    const std::vector<unsigned char> bytes = detail::readBytes(graphFile);
    // ordered_json keeps every other node and key where the user put them.
    nlohmann::ordered_json root = nlohmann::ordered_json::parse(bytes.begin(), bytes.end());
    nlohmann::ordered_json corners = nlohmann::ordered_json::array();
    for (const glm::dvec2& corner : corners_px)
        corners.push_back({std::round(corner.x * 100.0) / 100.0, std::round(corner.y * 100.0) / 100.0});
    for (nlohmann::ordered_json& node : root["nodes"])
        if (node["id"] == nodeId) node["corners_px"] = corners;
    writeFileAtomically(graphFile, root.dump(2) + "\n");
}

}  // namespace cw::textures
