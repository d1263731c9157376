// The wall file's one writer: every key of WallConfig, in the order render/README.md documents
// them, so that parseWallConfig(formatWallConfig(w)) == w. Calibration writes its results through
// it instead of patching the user's JSON by hand.
#include <cw/render/WallConfig.h>

#include <nlohmann/json.hpp>

#include <cw/core/AtomicFile.h>

namespace cw::render {
namespace {

using OrderedJson = nlohmann::ordered_json;

OrderedJson pointJson(const glm::dvec3& p) { return OrderedJson::array({p.x, p.y, p.z}); }
OrderedJson quaternionJson(const glm::dquat& q) { return OrderedJson::array({q.w, q.x, q.y, q.z}); }

OrderedJson screenJson(const WallScreen& s) {
    OrderedJson screen;
    screen["name"] = s.screen.name;
    screen["pa"] = pointJson(s.screen.pa_m);
    screen["pb"] = pointJson(s.screen.pb_m);
    screen["pc"] = pointJson(s.screen.pc_m);
    screen["viewport"] = {s.viewport.x_px, s.viewport.y_px, s.viewport.width_px, s.viewport.height_px};
    if (s.measured) screen["measured"] = true;
    if (s.node != 0) screen["node"] = s.node;
    return screen;
}

OrderedJson filteringJson(const WallFiltering& f) {
    OrderedJson filtering;
    filtering["filter"] = f.filter;
    filtering["position_min_cutoff_hz"] = f.positionMinCutoff_hz;
    filtering["position_beta"] = f.positionBeta;
    filtering["orientation_min_cutoff_hz"] = f.orientationMinCutoff_hz;
    filtering["orientation_beta"] = f.orientationBeta;
    filtering["predict_ms"] = f.predict_ms;
    filtering["timeout_s"] = f.timeout_s;
    filtering["hold_s"] = f.hold_s;
    filtering["ease_s"] = f.ease_s;
    filtering["recover_s"] = f.recover_s;
    return filtering;
}

}  // namespace

std::string formatWallConfig(const WallConfig& wall) {
    OrderedJson root;
    root["name"] = wall.name;
    root["window"] = {{"size", {wall.windowWidth_px, wall.windowHeight_px}}, {"fullscreen", wall.fullscreen}};
    root["eye_separation_m"] = wall.eyeSeparation_m;
    root["stereo"] = std::string(toString(wall.stereo));
    root["comfort"] = wall.comfort;
    root["screens"] = OrderedJson::array();
    for (const WallScreen& screen : wall.screens) root["screens"].push_back(screenJson(screen));
    root["default_head"] = {{"position_m", pointJson(wall.defaultHead.position_wall_m)},
                            {"orientation_wxyz", quaternionJson(wall.defaultHead.R_wall_head)}};
    root["trackers"] = OrderedJson::array();
    for (const WallTracker& tracker : wall.trackers)
        root["trackers"].push_back({{"spec", tracker.spec},
                                    {"rotation_wxyz", quaternionJson(tracker.rotation)},
                                    {"translation_m", pointJson(tracker.translation_m)}});
    if (!wall.headTarget.empty()) root["head_target"] = wall.headTarget;
    if (!wall.handTarget.empty()) root["hand_target"] = wall.handTarget;
    root["filtering"] = filteringJson(wall.filtering);
    return root.dump(2) + "\n";
}

void writeWallConfig(const std::filesystem::path& path, const WallConfig& wall) {
    writeFileAtomically(path, formatWallConfig(wall));
}

}  // namespace cw::render
