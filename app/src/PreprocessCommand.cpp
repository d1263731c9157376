#include "Commands.h"
#include "Pipeline.h"
#include "Report.h"

#include <cw/core/AtomicFile.h>

#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>
#include <unistd.h>

namespace cw::app {

CommandRunner addPreprocessCommand(CLI::App& parent) {
    auto options = std::make_shared<PreprocessOptions>();
    CLI::App* command = parent.add_subcommand(
        "preprocess", "Generalize map data into a baked scene with levels of abstraction LOA1..n");
    command->add_option("inputs", options->inputs,
                        "Map data: .osm.pbf/.osm, .shp/.gpkg, CityGML .gml, CAD manifest .json, or "
                        "synthetic:tiny|small|berlin; several inputs merge")
        ->required();
    command->add_option("-o,--output", options->output, "The baked scene file to write (.cwscene)")->required();

    auto& g = options->generalization;
    command->add_option("--k", g.k, "Local landmark: salience > mean + k sigma of its cell")->capture_default_str();
    command->add_option("--salience", options->salience,
                        "Landmark salience: height (the paper's), default (height, tags, street network; see "
                        "generalization/README.md) or a weights FILE.json")
        ->capture_default_str();
    command->add_option("--loas", g.loas, "Number of levels of abstraction")
        ->check(CLI::Range(1, 16))
        ->capture_default_str();
    command->add_option("--d-start", g.dStart_m, "Dynamic landmark scaling start distance, metres")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command->add_option("--max-dynamic", g.maxDynamicLandmarks, "At most this many dynamic landmarks")
        ->check(CLI::Range(0, 64))
        ->capture_default_str();
    command->add_option("--min-coverage", g.minCoverage, "Shrink blocks sparser than this to their built-up part")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    command->add_option("--built-up-radius", g.builtUpRadius_m,
                        "Closing radius that joins footprints into the built-up part of a sparse cell, metres")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--sliver-width", g.sliverWidth_m, "Remove block parts thinner than this, metres")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--simplify", g.simplifyTolerance_m, "Simplify block outlines to this many metres (0: keep every vertex; pays on a GPU, not on llvmpipe)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 50.0));
    command->add_option("--threads", g.threads, "Worker threads (0: all cores)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();

    auto& i = options->import;
    command->add_option("--height-field", i.heightField, "GIS attribute holding building heights (metres)")
        ->capture_default_str();
    command->add_option("--weight-field", i.weightField, "GIS attribute holding road weight classes")
        ->capture_default_str();
    command->add_flag("--include-footways", i.includeMinorWays, "Also use footways, paths and tracks as roads");
    // The height rules (generalization/include/cw/generalization/heights.h); measured heights always win.
    auto& h = i.heightRules;
    command->add_option("--floor-height", h.metresPerFloor, "Height rules: metres per floor")
        ->check(CLI::Range(1.5, 10.0))->capture_default_str();
    command->add_option("--neighbour-gap", h.neighbourGap_m,
                        "Height rules: footprints closer than this (metres) pull each other's floors together")
        ->check(CLI::Range(0.0, 100.0))->capture_default_str();
    command->add_option("--neighbour-passes", h.neighbourPasses, "Height rules: smoothing passes towards the neighbours (0: off)")
        ->check(CLI::Range(0, 20))->capture_default_str();
    command->add_option("--max-floors", h.maxFloors, "Height rules: most floors a derived height gets")
        ->check(CLI::Range(1, 200))->capture_default_str();
    // Through a string: CLI11 would print the uint8_t enum as a character in --help.
    command->add_option_function<std::string>(
               "--roofs",
               [options](const std::string& style) {
                   options->roofs.style = style == "none" ? generalization::RoofStyle::None : generalization::RoofStyle::Simple;
               },
               "Roofs of landmark buildings: none (flat), simple (gabled/hipped on rectangles, flat elsewhere)")
        ->check(CLI::IsMember({"none", "simple"}))
        ->default_str("simple");
    command->add_option("--roof-pitch", options->roofs.pitch_deg, "Pitch of gabled and hipped roofs, degrees")
        ->check(CLI::Range(5.0, 60.0))
        ->capture_default_str();

    auto repairFlag = std::make_shared<bool>(false);
    auto inlineRepair = std::make_shared<InlineRepair>();
    command->add_flag("--repair", *repairFlag,
                      "Repair line inputs (.dxf/.shp/.gpkg/.geojson) as `citywall repair` does before importing");
    command->add_option("--repair-snap", inlineRepair->options.snapTolerance_m, "With --repair: snap tolerance, metres")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command->add_option("--repair-extend", inlineRepair->options.streetExtension_m,
                        "With --repair: extend dead-end streets at most this far, metres")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--repair-joins", inlineRepair->joinsFile, "With --repair: manual joins JSON (inputs' CRS)");
    command->add_option("--geojson", options->geojsonDirectory, "Write DIR/loaN.geojson (WGS84) per LOA");
    command->add_option("--glb", options->glbFile, "Write all LOAs as one glTF 2.0 binary");
    command->add_option("--preview", options->previewDirectory, "Write DIR/loaN.png plan views");
    command->add_option("--preview-size", options->previewSize_px, "Preview size (longer side), pixels")
        ->check(CLI::Range(64, 16384))
        ->capture_default_str();
    command->add_option("--report", options->reportFile, "Write a JSON report of counts, warnings and timings");
    command->add_option("--terrain", options->terrainFile,
                        "DEM (GeoTIFF, SRTM .hgt, ASCII grid; any GDAL raster): terrain under the city, buildings stand on it")
        ->check(CLI::ExistingFile);
    command->add_option("--terrain-tolerance", options->terrain.tolerance_m,
                        "With --terrain: add DEM points where the terrain is off by more, metres")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command->add_option("--watertight", options->watertightFile,
                        "With --terrain: write one closed mesh of terrain and buildings (.ply, .obj or .stl)");
    command->add_option("--materials", options->materialsDirectory,
                        "Material library: DIR/library.json with its maps (default: the built-in, generated library)");
    command->add_option("--material-overrides", options->materialOverridesFile,
                        "JSON assigning a style or materials by building id or name (prominent buildings)")
        ->check(CLI::ExistingFile);
    command->add_option("--texture-size", options->textureSize_px, "Texture layer size, pixels (a power of two)")
        ->check(CLI::IsMember({16u, 32u, 64u, 128u, 256u, 512u, 1024u, 2048u}))
        ->capture_default_str();
    command->add_flag("--force", options->force, "Rebuild even when the output is up to date");
    command->add_flag("-q,--quiet", options->quiet, "No progress or summary output");

    return [options, repairFlag, inlineRepair]() {
        if (*repairFlag) {
            // Loops inside loops are courtyards here: preprocessing cannot stop to ask.
            inlineRepair->options.nestedLoops = generalization::NestedLoopRule::Holes;
            options->repair = *inlineRepair;
        }
        if (options->watertightFile && !options->terrainFile) {
            throw generalization::InputError("--watertight needs --terrain DEM");
        }
        const PreprocessResult result = runPreprocess(*options);
        if (options->reportFile && !result.reused) {  // a reused run keeps the report of the run that made it
            writeFileAtomically(*options->reportFile, makeReport(*options, result).dump(2) + "\n");
        }
        if (!options->quiet && !result.reused && ::isatty(STDOUT_FILENO)) std::fputs(summaryTable(result).c_str(), stdout);
        return 0;
    };
}

}  // namespace cw::app
