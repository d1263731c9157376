#include "Commands.h"
#include "Pipeline.h"

#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <unistd.h>

namespace cw::app {
namespace {

// Table 1 of Glander & Döllner (seed 000): Berlin, 61,792 buildings, 12,854 line features, one core
// of a 2.4 GHz Core 2, seconds per LOA.
struct PaperRow {
    const char* name;
    std::array<double, 4> seconds;
};
constexpr PaperRow kPaperTable[] = {
    {"Arrangement", {7.44, 1.31, 0.70, 0.55}},
    {"Point-in-polygon", {5.30, 0.38, 0.20, 0.16}},
    {"Buffering", {19.81, 6.83, 3.94, 2.62}},
    {"Boolean operations", {130.32, 50.70, 23.80, 17.39}},
    {"Overall", {404.80, 67.91, 32.92, 22.91}},
};
constexpr double kPipelineTarget_s = 5.0;
// LOA 1-4 (the generalize stage, wall time) on a 62k-building city, whatever its cells' sizes.
constexpr double kLoasTarget_s = 2.0;
constexpr double kPeakRssTarget_mb = 2048.0;

double ourSeconds(const generalization::LoaTimings& timings, std::size_t row) {
    switch (row) {
        case 0: return timings.arrangement_s;
        case 1: return timings.pointInPolygon_s;
        case 2: return timings.buffering_s;
        case 3: return timings.booleanOps_s;
        default: return timings.total_s;
    }
}

/// Prints the table; true when the targets are met.
bool printTable(const PreprocessOptions& options, const PreprocessResult& best) {
    const auto& loas = best.generalized.loas;
    std::printf("citywall bench preprocess: %s, %zu buildings, %zu road features, %u hardware threads\n",
                options.inputs.front().c_str(), best.city.buildings.size(), best.city.roads.size(),
                std::thread::hardware_concurrency());
    std::printf("%-20s", "cells");
    for (const auto& loa : loas) std::printf("   %20zu", loa.cells.size());
    std::printf("\n");
    std::printf("%-20s", "seconds");
    for (std::size_t l = 0; l < loas.size(); ++l) std::printf("   LOA %zu paper     ours", l + 1);
    std::printf("\n");
    for (std::size_t row = 0; row < std::size(kPaperTable); ++row) {
        std::printf("%-20s", kPaperTable[row].name);
        for (std::size_t l = 0; l < loas.size(); ++l) {
            if (l < 4) {
                std::printf("   %11.2f %8.3f", kPaperTable[row].seconds[l], ourSeconds(loas[l].seconds, row));
            } else {
                std::printf("   %11s %8.3f", "-", ourSeconds(loas[l].seconds, row));
            }
        }
        std::printf("\n");
    }
    std::printf("LOA work runs in parallel, so the per-LOA figures add up to more than the wall time below.\n");
    std::printf("stages: import %.3f s, salience (%s) %.3f s, generalize %.3f s, bake %.3f s, write %.3f s\n",
                best.seconds.import, options.salience.c_str(), best.seconds.salience, best.seconds.generalize,
                best.seconds.bake, best.seconds.write);
    std::printf("LOA 1-%zu (generalize): %.3f s (target <= %.1f s)\n", loas.size(), best.seconds.generalize, kLoasTarget_s);
    std::printf("input to baked file: %.3f s (target < %.1f s; paper %.2f s for LOA1-4)\n", best.seconds.total,
                kPipelineTarget_s, 404.80 + 67.91 + 32.92 + 22.91);
    std::printf("peak RSS: %.0f MiB (target < %.0f MiB)\n", peakRss_mb(), kPeakRssTarget_mb);
    const bool met = best.seconds.generalize <= kLoasTarget_s && best.seconds.total < kPipelineTarget_s &&
                     peakRss_mb() < kPeakRssTarget_mb;
    std::printf("targets %s\n", met ? "met" : "NOT met");
    return met;
}

}  // namespace

CommandRunner addBenchCommand(CLI::App& parent) {
    CLI::App* bench = parent.add_subcommand("bench", "Benchmarks that print our figures beside the reference ones");
    bench->require_subcommand(1);

    auto options = std::make_shared<PreprocessOptions>();
    auto runs = std::make_shared<int>(3);
    // Berlin's size with a metropolis's arterials, and the same buildings between a few arterials
    // (LOA 4: a few dozen huge cells), where work per cell used to grow faster than its buildings.
    options->inputs = {"synthetic:berlin", "synthetic:superblocks"};
    CLI::App* preprocess =
        bench->add_subcommand("preprocess", "Input to baked file through LOA1-4, beside the paper's Table 1");
    preprocess->add_option("--input", options->inputs, "Cities to preprocess, each on its own")->capture_default_str();
    preprocess->add_option("--loas", options->generalization.loas, "Levels of abstraction")->capture_default_str();
    preprocess->add_option("--salience", options->salience, "Landmark salience: height, default or a weights FILE.json")
        ->capture_default_str();
    preprocess->add_option("--threads", options->generalization.threads, "Worker threads (0: all cores)")
        ->capture_default_str();
    preprocess->add_option("--runs", *runs, "Runs; the fastest is reported")->check(CLI::Range(1, 100))->capture_default_str();
    preprocess->add_option("-o,--output", options->output, "Keep the baked file here (default: a temporary file)");

    CommandRunner runRender = addRenderBenchCommand(*bench);
    CommandRunner runTracking = addTrackingBenchCommand(*bench);
    CLI::App* tracking = bench->get_subcommand("tracking");
    CommandRunner runRepair = addRepairBenchCommand(*bench);
    CLI::App* repair = bench->get_subcommand("repair");
    CommandRunner runCluster = addClusterBenchCommand(*bench);
    CLI::App* cluster = bench->get_subcommand("cluster");

    return [options, runs, preprocess, runRender, runTracking, tracking, runRepair, repair, runCluster, cluster]() {
        if (tracking->parsed()) return runTracking();
        if (repair->parsed()) return runRepair();
        if (cluster->parsed()) return runCluster();
        if (!preprocess->parsed()) return runRender();
        std::filesystem::path temporary;
        if (options->output.empty()) {
            temporary = std::filesystem::temp_directory_path() / ("citywall-bench-" + std::to_string(::getpid()) + ".cwscene");
            options->output = temporary;
        }
        options->force = true;
        options->quiet = true;
        bool met = true;
        const std::vector<std::string> cities = options->inputs;
        for (const std::string& city : cities) {
            options->inputs = {city};
            PreprocessResult best;
            for (int run = 0; run < *runs; ++run) {
                PreprocessResult result = runPreprocess(*options);
                std::fprintf(stderr, "%s run %d: %.3f s\n", city.c_str(), run + 1, result.seconds.total);
                if (run == 0 || result.seconds.total < best.seconds.total) best = std::move(result);
            }
            met = printTable(*options, best) && met;
        }
        if (!temporary.empty()) std::filesystem::remove(temporary);
        return met ? 0 : 1;
    };
}

}  // namespace cw::app
