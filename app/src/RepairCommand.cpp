// `citywall repair INPUT... -o REPAIRED.gpkg [--report R.json]`: loose building edges become
// footprints and streets are extended and cut (seed 001 §2), written as a GeoPackage for
// inspection in QGIS. Every repair and every ambiguity goes to the report.

#include "Commands.h"
#include "Pipeline.h"

#include <cw/core/AtomicFile.h>
#include <cw/generalization/repair.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace cw::app {
namespace {

using nlohmann::json;

struct RepairCommandOptions {
    std::vector<std::string> inputs;
    std::string output;
    std::optional<std::string> reportFile;
    std::optional<std::string> joinsFile;
    generalization::RepairOptions repair;
    generalization::LineLayers layers;
    bool quiet = false;
};

json pointJson(generalization::Point2 p) { return json::array({p.x, p.y}); }

json reportJson(const generalization::RepairReport& report) {
    std::map<std::string, std::size_t> repairCounts;
    std::map<std::string, std::size_t> ambiguityCounts;
    json repairs = json::array();
    for (const generalization::Repair& repair : report.repairs) {
        ++repairCounts[generalization::nameOf(repair.kind)];
        json entry = {{"kind", generalization::nameOf(repair.kind)}, {"where", pointJson(repair.where)}};
        if (!repair.what.empty()) entry["what"] = repair.what;
        repairs.push_back(std::move(entry));
    }
    json ambiguities = json::array();
    for (const generalization::Ambiguity& ambiguity : report.ambiguities) {
        ++ambiguityCounts[generalization::nameOf(ambiguity.kind)];
        json geometry = json::array();
        for (const generalization::Point2& p : ambiguity.geometry) geometry.push_back(pointJson(p));
        ambiguities.push_back({{"kind", generalization::nameOf(ambiguity.kind)},
                               {"why", ambiguity.why},
                               {"closed", ambiguity.closed},
                               {"geometry", std::move(geometry)}});
    }
    return {{"inputEdges", report.inputEdges},
            {"snappedEndpoints", report.snappedEndpoints},
            {"repairCounts", repairCounts},
            {"ambiguityCounts", ambiguityCounts},
            {"repairs", std::move(repairs)},
            {"ambiguities", std::move(ambiguities)}};
}

const char* nestedRuleName(generalization::NestedLoopRule rule) {
    switch (rule) {
        case generalization::NestedLoopRule::Holes: return "holes";
        case generalization::NestedLoopRule::Separate: return "separate";
        case generalization::NestedLoopRule::Report: break;
    }
    return "report";
}

int runRepair(const RepairCommandOptions& options) {
    const generalization::LineInput input = generalization::readLineInputs(options.inputs, options.layers);
    std::vector<generalization::ManualJoin> joins;
    if (options.joinsFile) joins = generalization::readManualJoins(*options.joinsFile);
    const generalization::FootprintRepair buildings = generalization::repairFootprints(input.buildingEdges, options.repair);
    const generalization::StreetRepair streets = generalization::repairStreets(input.streets, joins, options.repair);
    generalization::writeRepairedGeoPackage(options.output, input.crs, buildings, streets);

    if (options.reportFile) {
        json warnings = json::array();
        for (const auto& warning : input.warnings) {
            warnings.push_back({{"source", warning.source}, {"feature", warning.feature}, {"reason", warning.reason}});
        }
        const json report = {
            {"inputs", options.inputs},
            {"crs", input.crs},
            {"options",
             {{"snapTolerance_m", options.repair.snapTolerance_m},
              {"streetExtension_m", options.repair.streetExtension_m},
              {"minFootprintArea_m2", options.repair.minFootprintArea_m2},
              {"nestedLoops", nestedRuleName(options.repair.nestedLoops)},
              {"manualJoins", joins.size()}}},
            {"footprints", buildings.footprints.size()},
            {"streets", streets.streets.size()},
            {"buildingRepair", reportJson(buildings.report)},
            {"streetRepair", reportJson(streets.report)},
            {"warnings", std::move(warnings)},
        };
        writeFileAtomically(*options.reportFile, report.dump(1) + "\n");
    }
    if (!options.quiet) {
        using generalization::AmbiguityKind;
        std::printf("%s: %zu footprints from %zu loose edges (%zu dangling, %zu nested, %zu slivers reported)\n",
                    options.output.c_str(), buildings.footprints.size(), buildings.report.inputEdges,
                    buildings.report.count(AmbiguityKind::DanglingEdge), buildings.report.count(AmbiguityKind::NestedLoop),
                    buildings.report.count(AmbiguityKind::SliverLoop));
        std::printf("%zu street lines from %zu input lines: %zu extended, %zu crossings cut, %zu joins, "
                    "%zu dead ends near a street reported\n",
                    streets.streets.size(), input.streets.size(),
                    streets.report.count(generalization::RepairKind::ExtendedStreet),
                    streets.report.count(generalization::RepairKind::SplitAtCrossing), joins.size(),
                    streets.report.count(AmbiguityKind::DeadEndNearStreet));
    }
    return 0;
}

}  // namespace

CommandRunner addRepairCommand(CLI::App& parent) {
    auto options = std::make_shared<RepairCommandOptions>();
    CLI::App* command = parent.add_subcommand(
        "repair", "Repair loose building edges into footprints and fix streets; write a GeoPackage to inspect");
    command->add_option("inputs", options->inputs, "Line data: DXF, shapefile, GeoPackage or any OGR vector source")
        ->required();
    command->add_option("-o,--output", options->output,
                        "The GeoPackage to write: layers buildings, streets, dangling, ambiguous")
        ->required();
    command->add_option("--report", options->reportFile, "Write every repair and ambiguity as JSON");
    command->add_option("--joins", options->joinsFile,
                        "Manual joins {\"joins\": [{\"from\": [x, y], \"to\": [x, y]}]}, in the inputs' CRS");
    auto& r = options->repair;
    command->add_option("--snap", r.snapTolerance_m, "Endpoints closer than this are one vertex, metres")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    command->add_option("--extend", r.streetExtension_m, "Extend dead-end streets at most this far, metres")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    command->add_option("--min-area", r.minFootprintArea_m2, "Smaller loops are reported as slivers, square metres")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    auto nested = std::make_shared<std::string>("report");
    command->add_option("--nested", *nested, "Loops inside loops: report, holes (courtyards) or separate buildings")
        ->check(CLI::IsMember({"report", "holes", "separate"}))
        ->capture_default_str();
    command->add_option("--building-layers", options->layers.buildingLayers,
                        "Layer names (substrings) holding building outlines")
        ->delimiter(',')
        ->capture_default_str();
    command->add_option("--street-layers", options->layers.streetLayers, "Layer names (substrings) holding streets")
        ->delimiter(',')
        ->capture_default_str();
    command->add_flag("-q,--quiet", options->quiet, "No summary output");
    return [options, nested]() {
        options->repair.nestedLoops = *nested == "holes"      ? generalization::NestedLoopRule::Holes
                                      : *nested == "separate" ? generalization::NestedLoopRule::Separate
                                                              : generalization::NestedLoopRule::Report;
        return runRepair(*options);
    };
}

}  // namespace cw::app
