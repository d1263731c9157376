// `citywall texture run GRAPH.json [--out DIR] [--cache DIR]`: photos of facades into textures
// and material library entries through a processing graph (cw/textures/TextureGraph.h); and
// `texture pick` (TexturePickCommand.cpp), where a rectify node's corners come from.

#include "Commands.h"

#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include <cw/textures/TextureGraph.h>

namespace cw::app {

CommandRunner addTextureCommand(CLI::App& parent) {
    CLI::App* texture = parent.add_subcommand("texture", "Photos of facades into textures and materials");
    texture->require_subcommand(1);
    CLI::App* run = texture->add_subcommand(
        "run", "Run a processing graph (load, undistort, rectify, colour, crop, save, material); only what changed is recomputed");
    struct Raw {
        std::string graph;
        std::string out;
        std::string cache;
        bool quiet = false;
    };
    auto raw = std::make_shared<Raw>();
    run->add_option("graph", raw->graph, "The graph (JSON: {\"nodes\": [{\"id\", \"op\", ...}]})")->required();
    run->add_option("--out", raw->out, "Folder for save and material outputs (default: the graph's folder)");
    run->add_option("--cache", raw->cache, "Folder for cached node results (default: OUT/.citywall-texture-cache)");
    run->add_flag("-q,--quiet", raw->quiet, "Print only errors");
    CommandRunner pick = addTexturePickCommand(*texture);
    return [raw, run, pick]() -> int {
        if (!run->parsed()) return pick();
        textures::TextureGraphOptions options;
        options.outDir = raw->out;
        options.cacheDir = raw->cache;
        const textures::TextureGraphRun result = textures::runTextureGraph(raw->graph, options);
        if (!raw->quiet) {
            for (const textures::TextureNodeRun& node : result.nodes) {
                std::printf("%-16s %-10s %6dx%-6d %s %.2f s\n", node.id.c_str(), node.op.c_str(), node.width_px, node.height_px,
                            node.cached ? "cached  " : "computed", node.seconds);
                // How well the views of a merge fit: a low correlation is a wrong corner or another facade.
                for (std::size_t i = 0; i < node.registrationCorrelation.size(); ++i)
                    std::printf("  view %zu onto view 0: correlation %.3f, exposure gain %.3f\n", i + 1,
                                node.registrationCorrelation[i], node.exposureGain[i + 1]);
            }
            for (const auto& file : result.written) std::printf("wrote %s\n", file.string().c_str());
            if (result.written.empty()) std::printf("every output is up to date\n");
        }
        return 0;
    };
}

}  // namespace cw::app
