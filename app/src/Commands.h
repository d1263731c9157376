#pragma once
// The subcommands of the citywall executable. Each registers its options on the parent app and
// returns the function that runs it once the command line has been parsed.

#include <functional>

namespace CLI {
class App;
}

namespace cw::app {

/// Runs a parsed subcommand; returns the process exit code.
using CommandRunner = std::function<int()>;

CommandRunner addPreprocessCommand(CLI::App& parent);
CommandRunner addBenchCommand(CLI::App& parent);
CommandRunner addViewCommand(CLI::App& parent);
CommandRunner addWallCommand(CLI::App& parent);
CommandRunner addTrackCommand(CLI::App& parent);
CommandRunner addCalibrateCommand(CLI::App& parent);
/// `calibrate camera`, `calibrate pattern` and `calibrate wall`, subcommands of `calibrate`.
CommandRunner addCalibrateCameraCommand(CLI::App& calibrate);
CommandRunner addCalibratePatternCommand(CLI::App& calibrate);
CommandRunner addCalibrateWallCommand(CLI::App& calibrate);
/// `bench render`, a subcommand of `bench` (registered by addBenchCommand).
CommandRunner addRenderBenchCommand(CLI::App& bench);
/// `bench tracking`, a subcommand of `bench` (registered by addBenchCommand).
CommandRunner addTrackingBenchCommand(CLI::App& bench);
/// `bench repair`, a subcommand of `bench` (registered by addBenchCommand).
CommandRunner addRepairBenchCommand(CLI::App& bench);
/// `bench cluster`, a subcommand of `bench` (registered by addBenchCommand).
CommandRunner addClusterBenchCommand(CLI::App& bench);
/// `repair`: loose line data to footprints and a repaired street network in a GeoPackage.
CommandRunner addRepairCommand(CLI::App& parent);
/// `texture run`: photos into textures and material library entries through a processing graph.
CommandRunner addTextureCommand(CLI::App& parent);
/// `texture pick`, a subcommand of `texture` (registered by addTextureCommand).
CommandRunner addTexturePickCommand(CLI::App& texture);
/// `model solve`: a landmark from photos, Façade-style (issue 15).
CommandRunner addModelCommand(CLI::App& parent);
/// `model mark`, a subcommand of `model` (registered by addModelCommand): link edges in a photo to
/// the model's in a window. It runs from its own CLI11 callback (see ModelMarkCommand.cpp); the
/// runner returned does the same for a caller that dispatches itself.
CommandRunner addModelMarkCommand(CLI::App& model);
/// `materials list|show|set|preview`: look into, edit and preview a material library.
CommandRunner addMaterialsCommand(CLI::App& parent);

}  // namespace cw::app
