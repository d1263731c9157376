// `citywall model solve PROJECT.json -o LANDMARK.glb [--report R.json] [--refine-focal]`: a
// landmark from photos, Façade-style (cw/photomodel, issue 15): every block parameter and every
// photo's pose from the edges linked in PROJECT.json, written as an untextured GLB (through the
// generalization's GLB writer, so a landmark and a city share one frame and one encoder).

#include "Commands.h"

#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include <cw/core/AtomicFile.h>
#include <cw/generalization/export.h>
#include <cw/photomodel/Mesh.h>
#include <cw/photomodel/Project.h>
#include <cw/photomodel/Report.h>
#include <cw/photomodel/Solver.h>

namespace cw::app {
namespace {

std::vector<generalization::FeatureMesh> featureMeshesOf(const photomodel::Project& project, const std::vector<double>& params) {
    std::vector<generalization::FeatureMesh> features;
    std::vector<photomodel::ModelMesh> meshes = photomodel::meshModel(project, params);
    for (std::size_t b = 0; b < meshes.size(); ++b) {
        generalization::FeatureMesh feature;
        feature.id = static_cast<generalization::FeatureId>(b);
        feature.kind = generalization::FeatureKind::Landmark;
        feature.isLandmark = true;
        feature.mesh.positions_m = std::move(meshes[b].positions_m);
        feature.mesh.normals = std::move(meshes[b].normals);
        feature.mesh.indices = std::move(meshes[b].indices);
        features.push_back(std::move(feature));
    }
    return features;
}

}  // namespace

CommandRunner addModelCommand(CLI::App& parent) {
    CLI::App* model = parent.add_subcommand("model", "Landmarks from photos: parametric blocks fitted to edges marked in photos");
    model->require_subcommand(1);
    CLI::App* solve = model->add_subcommand(
        "solve", "Recover the blocks' parameters and the photos' poses from the linked edges; write the model as GLB");
    struct Raw {
        std::string project;
        std::string output;
        std::string report;
        bool refineFocal = false;
        bool quiet = false;
    };
    auto raw = std::make_shared<Raw>();
    solve->add_option("project", raw->project, "The project (PROJECT.json: photos, blocks, equal, fixed, edges)")->required();
    solve->add_option("-o,--output", raw->output, "The solved model (GLB, untextured, city frame: x east, y north, z up)")->required();
    solve->add_option("--report", raw->report, "Every parameter with its standard deviation, every pose, every edge's residual (JSON)");
    solve->add_flag("--refine-focal", raw->refineFocal, "Also refine the focal length (one factor per camera file)");
    solve->add_flag("-q,--quiet", raw->quiet, "Print only errors");
    return [raw]() -> int {
        const photomodel::Project project = photomodel::readProjectFile(raw->project);
        const photomodel::ModelSolution solution = photomodel::solveModel(project, {.refineFocal = raw->refineFocal});
        // Each written atomically; the solve, where every expected failure comes from, is done
        // before either, so a bad project leaves no output at all.
        generalization::writeMeshesGlb(raw->output, featureMeshesOf(project, solution.params), "landmark");
        if (!raw->report.empty()) writeFileAtomically(raw->report, photomodel::reportJson(solution));
        if (!raw->quiet) {
            for (const photomodel::ParameterResult& p : solution.parameters)
                std::printf("%-24s %10.4f m  +- %.4f%s\n", p.name.c_str(), p.value_m, p.stddev_m, p.fixed ? "  (fixed)" : "");
            for (const photomodel::PhotoResult& p : solution.photos)
                std::printf("photo %-10s at (%.3f, %.3f, %.3f) m, %d edges, rms %.2f px\n", p.id.c_str(), p.position_m.x,
                            p.position_m.y, p.position_m.z, p.edges, p.rms_px);
            for (const photomodel::EdgeResult& e : solution.edges)
                if (e.distrusted) std::printf("distrusted: photo %s %s (%.1f px)\n", e.photo.c_str(), e.label.c_str(), e.rms_px);
            std::printf("edge rms %.3f px%s; wrote %s\n", solution.edgeRms_px, solution.converged ? "" : " (not converged)",
                        raw->output.c_str());
        }
        return 0;
    };
}

}  // namespace cw::app
