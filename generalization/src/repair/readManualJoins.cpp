// The manual joins file: {"joins": [{"from": [x, y], "to": [x, y]}, ...]}, coordinates in the
// frame of the streets they join (the inputs' CRS for `citywall repair`).

#include <cw/generalization/import.h>
#include <cw/generalization/repair.h>

#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

namespace cw::generalization {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message) {
    throw InputError(path.string() + ": " + message);
}

Point2 pointOf(const nlohmann::json& value, const std::filesystem::path& path, const std::string& where) {
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
        fail(path, where + ": expected [x, y]");
    }
    return {value[0].get<double>(), value[1].get<double>()};
}

}  // namespace

std::vector<ManualJoin> readManualJoins(const std::filesystem::path& path) {
    std::ifstream file(path, std::ios::binary);
    if (!file) fail(path, "cannot open the manual joins file");
    const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    return parseManualJoins(text, path.string());
}

std::vector<ManualJoin> parseManualJoins(std::string_view text, std::string_view sourceName) {
    const std::filesystem::path path(sourceName);
    nlohmann::json document;
    try {
        document = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& error) {  // parse_error, or out_of_range for a number past a double
        fail(path, std::string("not JSON: ") + error.what());
    }
    if (!document.is_object() || !document.contains("joins") || !document["joins"].is_array()) {
        fail(path, "expected {\"joins\": [...]}");
    }
    std::vector<ManualJoin> joins;
    for (std::size_t i = 0; i < document["joins"].size(); ++i) {
        const nlohmann::json& join = document["joins"][i];
        const std::string where = "join " + std::to_string(i + 1);
        if (!join.is_object() || !join.contains("from") || !join.contains("to")) fail(path, where + ": expected from and to");
        joins.push_back({pointOf(join["from"], path, where + " from"), pointOf(join["to"], path, where + " to")});
    }
    return joins;
}

}  // namespace cw::generalization
