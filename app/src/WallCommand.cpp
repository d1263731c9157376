// `citywall wall --config WALL.json --head x,y,z[,qw,qx,qy,qz] --print-projection`: the per-eye,
// per-screen matrices of an installation from one head pose, as JSON, so that a wall can be
// checked by hand and by scripts before anyone puts on the glasses.

#include "Commands.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include <cw/core/Error.h>
#include <cw/render/StereoViews.h>
#include <cw/render/WallConfig.h>

namespace cw::app {
namespace {

/// The near and far planes of the printed projections, wall metres (what the viewer's near plane
/// is; the renderer itself draws with an infinite reversed-Z far plane).
constexpr double kPrintedNear_m = 0.05;
constexpr double kPrintedFar_m = 1000.0;

render::HeadPose parseHead(const std::string& text) {
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        try {
            std::size_t used = 0;
            values.push_back(std::stod(item, &used));
            if (used != item.size() || !std::isfinite(values.back())) throw std::invalid_argument(item);
        } catch (const std::exception&) {
            throw Error("--head '" + text + "': '" + item + "' is not a number");
        }
    }
    if (values.size() != 3 && values.size() != 7)
        throw Error("--head '" + text + "': expected x,y,z or x,y,z,qw,qx,qy,qz (wall metres)");
    render::HeadPose head;
    head.position_wall_m = {values[0], values[1], values[2]};
    if (values.size() == 7) {
        const glm::dquat q(values[3], values[4], values[5], values[6]);
        if (!(glm::length(q) > 1e-9)) throw Error("--head '" + text + "': the quaternion is zero");
        head.R_wall_head = glm::normalize(q);
    }
    return head;
}

nlohmann::json matrixJson(const glm::dmat4& m) {
    nlohmann::json out = nlohmann::json::array();
    const double* values = glm::value_ptr(m);  // column-major, as glUniformMatrix4fv takes it
    for (int i = 0; i < 16; ++i) out.push_back(values[i]);
    return out;
}

nlohmann::json wallProjectionJson(const render::WallConfig& wall, const render::HeadPose& head) {
    nlohmann::json screens = nlohmann::json::array();
    for (const render::WallScreen& screen : wall.screens) {
        nlohmann::json eyes = nlohmann::json::array();
        for (const render::Eye eye : {render::Eye::Left, render::Eye::Right}) {
            const glm::dvec3 position = render::eyePosition(head, eye, wall.eyeSeparation_m);
            const render::EyeView view = render::offAxisView(screen.screen, position, kPrintedNear_m, kPrintedFar_m, eye);
            eyes.push_back({{"eye", eye == render::Eye::Left ? "left" : "right"},
                            {"position", {position.x, position.y, position.z}},
                            {"projection", matrixJson(view.projection)},
                            {"view", matrixJson(view.T_eye_wall)}});
        }
        screens.push_back({{"name", screen.screen.name}, {"eyes", std::move(eyes)}});
    }
    return {{"screens", std::move(screens)}, {"near_m", kPrintedNear_m}, {"far_m", kPrintedFar_m}};
}

}  // namespace

CommandRunner addWallCommand(CLI::App& parent) {
    CLI::App* command = parent.add_subcommand("wall", "Check a wall configuration: print per-screen, per-eye matrices");
    struct Raw {
        std::string config;
        std::string head;
        bool printProjection = false;
    };
    auto raw = std::make_shared<Raw>();
    command->add_option("--config", raw->config, "Wall file (JSON; see render/README.md)")->required();
    command->add_option("--head", raw->head, "Head pose x,y,z[,qw,qx,qy,qz] in wall metres (default: the wall's default head)");
    command->add_flag("--print-projection", raw->printProjection,
                      "Print {\"screens\": [{\"name\", \"eyes\": [{\"eye\", \"position\", \"projection\", \"view\"}]}]} "
                      "(column-major 4x4, OpenGL clip conventions, near 0.05 m, far 1000 m)");
    return [raw] {
        const render::WallConfig wall = render::loadWallConfig(raw->config);
        const render::HeadPose head = raw->head.empty() ? wall.defaultHead : parseHead(raw->head);
        if (!raw->printProjection) {
            std::printf("%s: %zu screen(s), eye separation %.3f m, stereo %s, %zu tracker(s); valid\n", raw->config.c_str(),
                        wall.screens.size(), wall.eyeSeparation_m, std::string(render::toString(wall.stereo)).c_str(),
                        wall.trackers.size());
            return 0;
        }
        std::printf("%s\n", wallProjectionJson(wall, head).dump(2).c_str());
        return 0;
    };
}

}  // namespace cw::app
