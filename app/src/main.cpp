// citywall: explore generalized 3D cities on head-tracked stereo walls.
// This file only parses the command line and reports failures; the subcommands do the work.

#include "ClusterLink.h"
#include "Commands.h"

#include <cstdio>
#include <exception>
#include <vector>

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
    CLI::App app{"citywall: generalized 3D city models for immersive stereo walls"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "citywall 0.1.0");

    struct Registered {
        CLI::App* command;
        cw::app::CommandRunner run;
    };
    std::vector<Registered> commands;
    const auto add = [&](const char* name, cw::app::CommandRunner (*registerCommand)(CLI::App&)) {
        cw::app::CommandRunner run = registerCommand(app);
        commands.push_back({app.get_subcommand(name), std::move(run)});
    };
    add("preprocess", cw::app::addPreprocessCommand);
    add("view", cw::app::addViewCommand);
    add("bench", cw::app::addBenchCommand);
    add("wall", cw::app::addWallCommand);
    add("track", cw::app::addTrackCommand);
    add("calibrate", cw::app::addCalibrateCommand);
    add("repair", cw::app::addRepairCommand);
    add("texture", cw::app::addTextureCommand);
    add("materials", cw::app::addMaterialsCommand);
    add("model", cw::app::addModelCommand);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
        return app.exit(error);
    }
    try {
        for (const Registered& registered : commands) {
            if (registered.command->parsed()) return registered.run();
        }
    } catch (const cw::app::ClusterError& error) {  // a cluster's rank says its fault the moment it knows it
        if (!error.reported()) std::fprintf(stderr, "citywall: %s\n", error.what());
        return 1;
    } catch (const std::exception& error) {  // InputError and every other failure: one line, no output left

        std::fprintf(stderr, "citywall: %s\n", error.what());
        return 1;
    }
    return 0;
}
