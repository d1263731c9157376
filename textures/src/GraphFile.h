#pragma once
// The texture graph file (TextureGraph.h): parsed, every node's op and settings checked, inputs
// resolved and ordered so that each node comes after its inputs.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <cw/textures/FacadeQuad.h>

namespace cw::textures::detail {

struct GraphNode {
    std::string id;
    std::string op;
    std::vector<std::size_t> inputs;  ///< indices into TextureGraph::nodes, each before this node
    /// Per input, the key that named it: "input" (always first), "inputs", or a named input
    /// ("normal", "orm" of a material).
    std::vector<std::string> inputRoles;
    nlohmann::json settings;          ///< the node's object without "id", "op" and the input keys
};

struct TextureGraph {
    std::filesystem::path file;
    std::vector<GraphNode> nodes;  ///< inputs first (a topological order, stable for independent nodes)
};

/// Whether a rectify node may lack corners_px: `texture run` needs them, `texture pick` is how
/// they get there.
enum class Corners { Required, MayBeMissing };

/// Reads and checks `file`. \throws cw::Error "FILE: node 'ID' (OP): what" or "FILE: what".
TextureGraph readTextureGraph(const std::filesystem::path& file, Corners corners = Corners::Required);

/// A rectify node's corners_px. \throws cw::Error (without a prefix) unless they are four [x, y]
/// pairs forming a clockwise convex quad.
Quad_px cornersSetting(const nlohmann::json& settings);

/// "FILE: node 'ID' (OP)", the start of every message about a node.
std::string nodeLabel(const TextureGraph& graph, const GraphNode& node);

}  // namespace cw::textures::detail
