#include "GraphFile.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include <cw/core/Error.h>

namespace cw::textures::detail {
namespace {

struct OpSpec {
    std::string_view name;
    int inputs;  // 0: none, 1: "input", 2: "inputs" (two or more)
    std::vector<std::string_view> required;
    std::vector<std::string_view> optional;
    /// Optional settings that name a further input node (a material's normal and ORM maps).
    std::vector<std::string_view> namedInputs = {};
};

const std::vector<OpSpec>& opSpecs() {
    static const std::vector<OpSpec> specs{
        {"load", 0, {"file"}, {}},
        {"undistort", 1, {"camera"}, {}},
        {"rectify", 1, {"size_m", "px_per_m"}, {"corners_px"}},
        {"merge", 2, {}, {"masks"}},
        {"colour", 1, {}, {"brightness", "contrast", "gamma", "grey_patch_px"}},
        {"crop", 1, {}, {"rect_m", "rect_px"}},
        {"tile", 1, {}, {"overlap_m", "overlap_px"}},
        {"derive", 1, {"map"}, {"relief_m", "feature_m", "roughness", "px_per_m"}},
        {"save", 1, {"file"}, {}},
        {"material", 1, {"library", "name", "category"}, {"size_m", "tint"}, {"normal", "orm"}},
    };
    return specs;
}

std::string knownOps() {
    std::string names;
    for (const OpSpec& spec : opSpecs()) names += (names.empty() ? "" : ", ") + std::string(spec.name);
    return names;
}

}  // namespace

Quad_px cornersSetting(const nlohmann::json& settings) {
    const nlohmann::json& value = settings.contains("corners_px") ? settings["corners_px"] : nlohmann::json();
    Quad_px out;
    const bool shaped = value.is_array() && value.size() == 4;
    for (std::size_t i = 0; shaped && i < 4; ++i) {
        const nlohmann::json& pair = value[i];
        if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number() || !pair[1].is_number())
            throw Error("corners_px must be four [x, y] pairs");
        out[i] = {pair[0].get<double>(), pair[1].get<double>()};
    }
    if (!shaped) throw Error("corners_px must be four [x, y] pairs");
    if (!isClockwiseConvexQuad(out))
        throw Error("corners_px must be a convex quad given upper-left, upper-right, lower-right, lower-left");
    return out;
}

std::string nodeLabel(const TextureGraph& graph, const GraphNode& node) {
    return graph.file.string() + ": node '" + node.id + "' (" + node.op + ")";
}

TextureGraph readTextureGraph(const std::filesystem::path& file, Corners corners) {
    TextureGraph graph;
    graph.file = file;
    const auto fail = [&](const std::string& what) -> void { throw Error(file.string() + ": " + what); };
    std::ifstream in(file, std::ios::binary);
    if (!in) fail("cannot open the graph");
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json root;
    try {
        root = nlohmann::json::parse(text.str());
    } catch (const nlohmann::json::exception& e) {
        fail(std::string("not JSON: ") + e.what());
    }
    if (!root.is_object() || !root.contains("nodes") || !root["nodes"].is_array()) fail("no \"nodes\" array");
    for (const auto& [key, value] : root.items())
        if (key != "nodes") fail("unknown key '" + key + "'");
    if (root["nodes"].empty()) fail("no nodes");

    // Parse every node, then resolve inputs by id.
    std::vector<GraphNode> parsed;
    std::vector<std::vector<std::string>> inputIds;
    std::map<std::string, std::size_t> byId;
    for (std::size_t i = 0; i < root["nodes"].size(); ++i) {
        const nlohmann::json& object = root["nodes"][i];
        const std::string where = "nodes[" + std::to_string(i) + "]";
        if (!object.is_object()) fail(where + " is not an object");
        if (!object.contains("id") || !object["id"].is_string() || object["id"].get<std::string>().empty())
            fail(where + ": no \"id\" string");
        GraphNode node;
        node.id = object["id"].get<std::string>();
        if (!object.contains("op") || !object["op"].is_string()) fail("node '" + node.id + "': no \"op\" string");
        node.op = object["op"].get<std::string>();
        const auto spec = std::find_if(opSpecs().begin(), opSpecs().end(), [&](const OpSpec& s) { return s.name == node.op; });
        if (spec == opSpecs().end()) fail("node '" + node.id + "': unknown op '" + node.op + "' (expected " + knownOps() + ")");
        const std::string label = "node '" + node.id + "' (" + node.op + ")";
        if (!byId.emplace(node.id, i).second) fail(label + ": duplicate id (also nodes[" + std::to_string(byId[node.id]) + "])");
        std::vector<std::string> ids;
        node.settings = nlohmann::json::object();
        for (const auto& [key, value] : object.items()) {
            if (key == "id" || key == "op" || key == "comment") continue;
            if (key == "input") {
                if (spec->inputs != 1) fail(label + (spec->inputs == 2 ? ": takes \"inputs\", a list" : ": takes no input"));
                if (!value.is_string()) fail(label + ": \"input\" must be a node id");
                ids.insert(ids.begin(), value.get<std::string>());
                node.inputRoles.insert(node.inputRoles.begin(), "input");
                continue;
            }
            if (key == "inputs") {
                if (spec->inputs != 2) fail(label + ": takes no \"inputs\" list");
                if (!value.is_array() || value.size() < 2) fail(label + ": \"inputs\" must list two or more node ids");
                for (const nlohmann::json& id : value) {
                    if (!id.is_string()) fail(label + ": \"inputs\" must list two or more node ids");
                    ids.push_back(id.get<std::string>());
                    node.inputRoles.push_back("inputs");
                }
                continue;
            }
            if (std::find(spec->namedInputs.begin(), spec->namedInputs.end(), key) != spec->namedInputs.end()) {
                if (!value.is_string()) fail(label + ": \"" + key + "\" must be a node id");
                ids.push_back(value.get<std::string>());
                node.inputRoles.push_back(key);
                continue;
            }
            const bool known = std::find(spec->required.begin(), spec->required.end(), key) != spec->required.end() ||
                               std::find(spec->optional.begin(), spec->optional.end(), key) != spec->optional.end();
            if (!known) fail(label + ": unknown setting '" + key + "'");
            node.settings[key] = value;
        }
        const bool hasInput = std::find(node.inputRoles.begin(), node.inputRoles.end(), "input") != node.inputRoles.end();
        if (spec->inputs == 1 && !hasInput) fail(label + ": no \"input\"");
        if (spec->inputs == 2 && ids.empty()) fail(label + ": no \"inputs\"");
        for (std::string_view key : spec->required)
            if (!node.settings.contains(std::string(key))) fail(label + ": missing \"" + std::string(key) + "\"");
        if (node.op == "rectify" && corners == Corners::Required && !node.settings.contains("corners_px"))
            fail(label + ": missing \"corners_px\" (pick them with citywall texture pick)");
        parsed.push_back(std::move(node));
        inputIds.push_back(std::move(ids));
    }

    // Kahn's algorithm, taking the lowest index first so the order follows the file where it may.
    const std::size_t count = parsed.size();
    std::vector<std::vector<std::size_t>> users(count);
    std::vector<std::size_t> pending(count, 0);
    std::vector<std::vector<std::size_t>> inputs(count);
    for (std::size_t i = 0; i < count; ++i) {
        for (const std::string& id : inputIds[i]) {
            const auto found = byId.find(id);
            if (found == byId.end())
                fail("node '" + parsed[i].id + "' (" + parsed[i].op + "): input '" + id + "' is no node of the graph");
            if (parsed[found->second].op == "save" || parsed[found->second].op == "material")
                fail("node '" + parsed[i].id + "' (" + parsed[i].op + "): input '" + id + "' is an output (" +
                     parsed[found->second].op + "), not an image");
            inputs[i].push_back(found->second);
            users[found->second].push_back(i);
            ++pending[i];
        }
    }
    std::set<std::size_t> ready;
    for (std::size_t i = 0; i < count; ++i)
        if (pending[i] == 0) ready.insert(i);
    std::vector<std::size_t> order;
    std::vector<std::size_t> position(count);
    while (!ready.empty()) {
        const std::size_t next = *ready.begin();
        ready.erase(ready.begin());
        position[next] = order.size();
        order.push_back(next);
        for (const std::size_t user : users[next])
            if (--pending[user] == 0) ready.insert(user);
    }
    if (order.size() != count) {
        for (std::size_t i = 0; i < count; ++i)
            if (pending[i] > 0) fail("node '" + parsed[i].id + "' (" + parsed[i].op + "): its inputs form a cycle (or come from one)");
    }
    for (const std::size_t index : order) {
        GraphNode node = parsed[index];
        node.inputs.clear();
        for (const std::size_t input : inputs[index]) node.inputs.push_back(position[input]);
        graph.nodes.push_back(std::move(node));
    }
    return graph;
}

}  // namespace cw::textures::detail
