// `citywall model solve PROJECT.json -o LANDMARK.glb [--report R.json] [--refine-focal] [--refine-distortion]
// [--untextured] [--texel-size M] [--atlas-size PX]`: a landmark from photos, Façade-style
// (cw/photomodel, issue 15): every block parameter and every photo's pose from the edges linked in
// PROJECT.json, textured from the same photos into one atlas, written as a GLB through the
// generalization's GLB writer (so a landmark and a city share one frame and one encoder, and a CAD
// manifest places it in a city).

#include "Commands.h"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <cw/core/AtomicFile.h>
#include <cw/generalization/export.h>
#include <cw/photomodel/Mesh.h>
#include <cw/photomodel/Project.h>
#include <cw/photomodel/Report.h>
#include <cw/photomodel/Solver.h>
#include <cw/photomodel/Texturing.h>
#include <cw/textures/PhotoPixels.h>

namespace cw::app {
namespace {

std::vector<generalization::FeatureMesh> featureMeshesOf(std::vector<photomodel::ModelMesh> meshes) {
    std::vector<generalization::FeatureMesh> features;
    for (std::size_t b = 0; b < meshes.size(); ++b) {
        generalization::FeatureMesh feature;
        feature.id = static_cast<generalization::FeatureId>(b);
        feature.kind = generalization::FeatureKind::Landmark;
        feature.isLandmark = true;
        feature.mesh.positions_m = std::move(meshes[b].positions_m);
        feature.mesh.normals = std::move(meshes[b].normals);
        feature.mesh.indices = std::move(meshes[b].indices);
        feature.mesh.uvs_m = std::move(meshes[b].uvs);
        features.push_back(std::move(feature));
    }
    return features;
}

struct ModelSolveOptions {
    std::string project;
    std::string output;
    std::string report;
    bool refineFocal = false;
    bool refineDistortion = false;
    bool untextured = false;
    double texelSize_m = 0.0;
    int atlasSize_px = 4096;
    bool quiet = false;
};

void printSolution(const photomodel::ModelSolution& solution) {
    for (const photomodel::ParameterResult& p : solution.parameters)
        std::printf("%-24s %10.4f m  +- %.4f%s\n", p.name.c_str(), p.value_m, p.stddev_m, p.fixed ? "  (fixed)" : "");
    for (const photomodel::PhotoResult& p : solution.photos)
        std::printf("photo %-10s at (%.3f, %.3f, %.3f) m, %d edges, rms %.2f px\n", p.id.c_str(), p.position_m.x, p.position_m.y,
                    p.position_m.z, p.edges, p.rms_px);
    for (const photomodel::EdgeResult& e : solution.edges)
        if (e.distrusted) std::printf("distrusted: photo %s %s (%.1f px)\n", e.photo.c_str(), e.label.c_str(), e.rms_px);
}

void printTexturing(const photomodel::Project& project, const photomodel::TexturedModel& textured) {
    std::printf("texture atlas %dx%d px at %.1f mm a texel\n", textured.atlasWidth_px, textured.atlasHeight_px,
                textured.texelSize_m * 1000.0);
    for (const photomodel::PhotoTexturing& p : textured.photos)
        std::printf("photo %-10s gave %4.1f %% of the texture, exposure gain %.3f %.3f %.3f\n", p.id.c_str(), 100.0 * p.share, p.gain.r,
                    p.gain.g, p.gain.b);
    for (std::size_t b = 0; b < textured.blockSeen.size(); ++b)
        if (textured.blockSeen[b] < 0.999)
            std::printf("block %-10s %4.1f %% seen by the photos (the rest filled from around it)\n", project.blocks[b].id.c_str(),
                        100.0 * textured.blockSeen[b]);
}

int runSolve(const ModelSolveOptions& options) {
    const photomodel::Project project = photomodel::readProjectFile(options.project);
    const photomodel::ModelSolution solution = photomodel::solveModel(project, {.refineFocal = options.refineFocal, .refineDistortion = options.refineDistortion});
    std::optional<photomodel::TexturedModel> textured;
    if (!options.untextured) {
        std::vector<textures::PhotoPixels> photos;
        for (const photomodel::Photo& photo : project.photos)
            photos.push_back(textures::loadPhoto(project.source.parent_path() / photo.image));
        textured = photomodel::textureModel(project, solution, photos,
                                            {.texelSize_m = options.texelSize_m, .maxAtlas_px = options.atlasSize_px});
    }
    // Each written atomically; the solve and the texturing, where every expected failure comes
    // from, are done before either, so a bad project leaves no output at all.
    if (textured) {
        const materials::Image atlas{static_cast<std::uint32_t>(textured->atlasWidth_px), static_cast<std::uint32_t>(textured->atlasHeight_px),
                                     textured->atlasRgba};
        generalization::writeTexturedMeshesGlb(options.output, featureMeshesOf(textured->meshes), atlas, "landmark");
    } else {
        generalization::writeMeshesGlb(options.output, featureMeshesOf(photomodel::meshModel(project, solution.params)), "landmark");
    }
    if (!options.report.empty())
        writeFileAtomically(options.report, textured ? photomodel::reportJson(project, solution, *textured) : photomodel::reportJson(solution));
    if (!options.quiet) {
        printSolution(solution);
        if (textured) printTexturing(project, *textured);
        std::printf("edge rms %.3f px%s; wrote %s\n", solution.edgeRms_px, solution.converged ? "" : " (not converged)",
                    options.output.c_str());
    }
    return 0;
}

}  // namespace

CommandRunner addModelCommand(CLI::App& parent) {
    CLI::App* model = parent.add_subcommand("model", "Landmarks from photos: parametric blocks fitted to edges marked in photos");
    model->require_subcommand(1);
    CLI::App* solve = model->add_subcommand(
        "solve", "Recover the blocks' parameters and the photos' poses from the linked edges; write the model as GLB");
    auto options = std::make_shared<ModelSolveOptions>();
    solve->add_option("project", options->project, "The project (PROJECT.json: photos, blocks, equal, fixed, edges)")->required();
    solve->add_option("-o,--output", options->output, "The solved model (GLB, city frame: x east, y north, z up; textured from the photos)")
        ->required();
    solve->add_option("--report", options->report, "Every parameter with its standard deviation, every pose, every edge's residual (JSON)");
    solve->add_flag("--refine-focal", options->refineFocal, "Also refine the focal length (one factor per camera file)");
    solve->add_flag("--refine-distortion", options->refineDistortion, "Also refine radial distortion k1, k2 (per camera file)");
    solve->add_flag("--untextured", options->untextured, "Write the model without textures (the photos are not read)");
    solve->add_option("--texel-size", options->texelSize_m, "The texture's texel on the model, metres (default: what the photos resolve)")
        ->check(CLI::PositiveNumber);
    solve->add_option("--atlas-size", options->atlasSize_px, "The largest side of the texture atlas, pixels (default 4096)")
        ->check(CLI::Range(64, 16384));
    solve->add_flag("-q,--quiet", options->quiet, "Print only errors");
    const CommandRunner mark = addModelMarkCommand(*model);
    return [options, mark, solve]() { return solve->parsed() ? runSolve(*options) : mark(); };
}

}  // namespace cw::app
