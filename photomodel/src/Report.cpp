#include <cw/photomodel/Report.h>

#include <nlohmann/json.hpp>

namespace cw::photomodel {

namespace {

nlohmann::json solutionJson(const ModelSolution& solution) {
    nlohmann::json report;
    report["edge_rms_px"] = solution.edgeRms_px;
    report["converged"] = solution.converged;
    report["iterations"] = solution.iterations;
    report["parameters"] = nlohmann::json::array();
    for (const ParameterResult& p : solution.parameters)
        report["parameters"].push_back({{"name", p.name}, {"value_m", p.value_m}, {"stddev_m", p.stddev_m}, {"fixed", p.fixed}});
    report["photos"] = nlohmann::json::array();
    for (const PhotoResult& p : solution.photos) {
        const glm::dquat& q = p.rotation_wxyz;
        report["photos"].push_back({{"id", p.id},
                                    {"position_m", {p.position_m.x, p.position_m.y, p.position_m.z}},
                                    {"rotation_wxyz", {q.w, q.x, q.y, q.z}},
                                    {"fx_px", p.fx_px},
                                    {"fy_px", p.fy_px},
                                    {"k1", p.k1},
                                    {"k2", p.k2},
                                    {"rms_px", p.rms_px},
                                    {"edges", p.edges}});
    }
    report["edges"] = nlohmann::json::array();
    report["distrusted_edges"] = nlohmann::json::array();
    for (std::size_t i = 0; i < solution.edges.size(); ++i) {
        const EdgeResult& e = solution.edges[i];
        report["edges"].push_back({{"index", i}, {"photo", e.photo}, {"edge", e.label}, {"rms_px", e.rms_px}, {"distrusted", e.distrusted}});
        if (e.distrusted) report["distrusted_edges"].push_back(i);
    }
    return report;
}

}  // namespace

std::string reportJson(const ModelSolution& solution) { return solutionJson(solution).dump(2) + "\n"; }

std::string reportJson(const Project& project, const ModelSolution& solution, const TexturedModel& texturing) {
    nlohmann::json report = solutionJson(solution);
    nlohmann::json& t = report["texturing"];
    t["texel_m"] = texturing.texelSize_m;
    t["atlas_px"] = {texturing.atlasWidth_px, texturing.atlasHeight_px};
    t["photos"] = nlohmann::json::array();
    for (const PhotoTexturing& p : texturing.photos)
        t["photos"].push_back({{"id", p.id}, {"gain", {p.gain.r, p.gain.g, p.gain.b}}, {"share", p.share}});
    t["blocks"] = nlohmann::json::array();
    for (std::size_t b = 0; b < texturing.blockSeen.size() && b < project.blocks.size(); ++b)
        t["blocks"].push_back({{"id", project.blocks[b].id}, {"seen", texturing.blockSeen[b]}});
    return report.dump(2) + "\n";
}

}  // namespace cw::photomodel
