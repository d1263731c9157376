#include <cw/render/WallConfig.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include <cw/core/Error.h>

namespace cw::render {
namespace {

using nlohmann::json;

class Reader {
public:
    explicit Reader(std::string_view source) : m_source(source) {}

    /// Throws cw::Error "SOURCE: KEY: what".
    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw Error(m_source, key + ": " + what);
    }

    void onlyKeys(const json& object, const std::string& where, std::initializer_list<std::string_view> allowed) const {
        if (!object.is_object()) fail(where.empty() ? "(top level)" : where, "is not an object");
        for (const auto& [key, value] : object.items()) {
            if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
            std::string list;
            for (std::string_view name : allowed) list += (list.empty() ? "" : ", ") + std::string(name);
            fail(join(where, key), "unknown key (expected one of " + list + ")");
        }
    }

    double number(const json& value, const std::string& key) const {
        if (!value.is_number()) fail(key, "is not a number");
        const double x = value.get<double>();
        if (!std::isfinite(x)) fail(key, "is not finite");
        return x;
    }

    double positive(const json& value, const std::string& key) const {
        const double x = number(value, key);
        if (x < 0.0) fail(key, "is negative");
        return x;
    }

    int integer(const json& value, const std::string& key) const {
        if (!value.is_number_integer()) fail(key, "is not an integer");
        // get<int>() would wrap a wider value silently.
        const bool fits = value.is_number_unsigned() ? value.get<std::uint64_t>() <= std::numeric_limits<int>::max()
                                                     : value.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                                           value.get<std::int64_t>() <= std::numeric_limits<int>::max();
        if (!fits) fail(key, "is out of range");
        return value.get<int>();
    }

    std::string string(const json& value, const std::string& key) const {
        if (!value.is_string()) fail(key, "is not a string");
        return value.get<std::string>();
    }

    bool boolean(const json& value, const std::string& key) const {
        if (!value.is_boolean()) fail(key, "is not true or false");
        return value.get<bool>();
    }

    std::vector<double> numbers(const json& value, const std::string& key, std::size_t count) const {
        if (!value.is_array() || value.size() != count)
            fail(key, "is not an array of " + std::to_string(count) + " numbers");
        std::vector<double> out;
        for (std::size_t i = 0; i < count; ++i) out.push_back(number(value[i], key + "[" + std::to_string(i) + "]"));
        return out;
    }

    glm::dvec3 point(const json& value, const std::string& key) const {
        const std::vector<double> v = numbers(value, key, 3);
        return {v[0], v[1], v[2]};
    }

    glm::dquat quaternion(const json& value, const std::string& key) const {
        const std::vector<double> v = numbers(value, key, 4);
        const glm::dquat q(v[0], v[1], v[2], v[3]);
        // A hand-typed quaternion is off by rounding at most; anything else is a typo.
        if (std::abs(glm::length(q) - 1.0) > 1e-3) fail(key, "is not a unit quaternion [w, x, y, z]");
        return glm::normalize(q);
    }

    static std::string join(const std::string& where, std::string_view key) {
        return where.empty() ? std::string(key) : where + "." + std::string(key);
    }

private:
    std::string m_source;
};

HeadPose readHead(const Reader& r, const json& object, const std::string& where) {
    r.onlyKeys(object, where, {"position_m", "orientation_wxyz"});
    HeadPose head;
    if (!object.contains("position_m")) r.fail(where + ".position_m", "is missing");
    head.position_wall_m = r.point(object["position_m"], where + ".position_m");
    if (object.contains("orientation_wxyz"))
        head.R_wall_head = r.quaternion(object["orientation_wxyz"], where + ".orientation_wxyz");
    return head;
}

WallScreen readScreen(const Reader& r, const json& object, const std::string& where) {
    r.onlyKeys(object, where, {"name", "pa", "pb", "pc", "viewport", "measured", "node"});
    WallScreen screen;
    for (const char* key : {"name", "pa", "pb", "pc"})
        if (!object.contains(key)) r.fail(where + "." + key, "is missing");
    screen.screen.name = r.string(object["name"], where + ".name");
    if (screen.screen.name.empty()) r.fail(where + ".name", "is empty");
    screen.screen.pa_m = r.point(object["pa"], where + ".pa");
    screen.screen.pb_m = r.point(object["pb"], where + ".pb");
    screen.screen.pc_m = r.point(object["pc"], where + ".pc");
    if (const auto problem = validateScreen(screen.screen)) r.fail(where, *problem);
    if (object.contains("measured")) screen.measured = r.boolean(object["measured"], where + ".measured");
    if (object.contains("node")) {
        screen.node = r.integer(object["node"], where + ".node");
        if (screen.node < 0 || screen.node > 4095) r.fail(where + ".node", "is not an MPI rank from 0 to 4095");
    }
    if (object.contains("viewport")) {
        const std::string key = where + ".viewport";
        const json& v = object["viewport"];
        if (!v.is_array() || v.size() != 4) r.fail(key, "is not [x, y, width, height] in window pixels");
        screen.viewport = {r.integer(v[0], key + "[0]"), r.integer(v[1], key + "[1]"), r.integer(v[2], key + "[2]"),
                           r.integer(v[3], key + "[3]")};
        if (screen.viewport.width_px <= 0 || screen.viewport.height_px <= 0) r.fail(key, "has no area");
    }
    return screen;
}

WallTracker readTracker(const Reader& r, const json& object, const std::string& where) {
    r.onlyKeys(object, where, {"spec", "rotation_wxyz", "translation_m"});
    WallTracker tracker;
    if (!object.contains("spec")) r.fail(where + ".spec", "is missing");
    tracker.spec = r.string(object["spec"], where + ".spec");
    if (object.contains("rotation_wxyz")) tracker.rotation = r.quaternion(object["rotation_wxyz"], where + ".rotation_wxyz");
    if (object.contains("translation_m")) tracker.translation_m = r.point(object["translation_m"], where + ".translation_m");
    return tracker;
}

WallFiltering readFiltering(const Reader& r, const json& object) {
    const std::string where = "filtering";
    r.onlyKeys(object, where,
               {"filter", "position_min_cutoff_hz", "position_beta", "orientation_min_cutoff_hz", "orientation_beta",
                "predict_ms", "timeout_s", "hold_s", "ease_s", "recover_s"});
    WallFiltering f;
    auto read = [&](const char* key, double& value) {
        if (object.contains(key)) value = r.positive(object[key], where + "." + key);
    };
    if (object.contains("filter")) f.filter = r.boolean(object["filter"], where + ".filter");
    read("position_min_cutoff_hz", f.positionMinCutoff_hz);
    read("position_beta", f.positionBeta);
    read("orientation_min_cutoff_hz", f.orientationMinCutoff_hz);
    read("orientation_beta", f.orientationBeta);
    read("predict_ms", f.predict_ms);
    read("timeout_s", f.timeout_s);
    read("hold_s", f.hold_s);
    read("ease_s", f.ease_s);
    read("recover_s", f.recover_s);
    if (f.filter && (f.positionMinCutoff_hz <= 0.0 || f.orientationMinCutoff_hz <= 0.0))
        r.fail(where, "min cutoffs must be above 0 Hz while filtering");
    if (f.predict_ms > 200.0) r.fail(where + ".predict_ms", "is above 200 ms (predicting that far overshoots every turn)");
    return f;
}

bool overlaps(const WindowRect& a, const WindowRect& b) {
    return a.x_px < b.x_px + b.width_px && b.x_px < a.x_px + a.width_px && a.y_px < b.y_px + b.height_px &&
           b.y_px < a.y_px + a.height_px;
}

WallConfig readWall(const Reader& r, const json& root, std::string_view source) {
    r.onlyKeys(root, "",
               {"name", "window", "eye_separation_m", "stereo", "comfort", "default_head", "screens", "trackers",
                "head_target", "hand_target", "filtering"});
    WallConfig wall;
    wall.name = root.contains("name") ? r.string(root["name"], "name")
                                      : std::filesystem::path(std::string(source)).stem().string();
    if (root.contains("window")) {
        const json& window = root["window"];
        r.onlyKeys(window, "window", {"size", "fullscreen"});
        if (window.contains("size")) {
            const json& size = window["size"];
            if (!size.is_array() || size.size() != 2) r.fail("window.size", "is not [width, height] in pixels");
            wall.windowWidth_px = r.integer(size[0], "window.size[0]");
            wall.windowHeight_px = r.integer(size[1], "window.size[1]");
            if (wall.windowWidth_px <= 0 || wall.windowHeight_px <= 0 || wall.windowWidth_px > 32768 ||
                wall.windowHeight_px > 32768)
                r.fail("window.size", "is not 1 to 32768 pixels each way");
        }
        if (window.contains("fullscreen")) wall.fullscreen = r.boolean(window["fullscreen"], "window.fullscreen");
    }
    if (root.contains("eye_separation_m")) {
        wall.eyeSeparation_m = r.positive(root["eye_separation_m"], "eye_separation_m");
        if (wall.eyeSeparation_m > 0.2) r.fail("eye_separation_m", "is above 0.2 m (metres, not millimetres?)");
    }
    if (root.contains("stereo")) {
        const std::string mode = r.string(root["stereo"], "stereo");
        try {
            wall.stereo = parseStereoMode(mode);
        } catch (const Error& unknown) {
            r.fail("stereo", unknown.what());  // the same message, named with the file and key
        }
    }
    if (root.contains("comfort")) wall.comfort = r.boolean(root["comfort"], "comfort");
    if (!root.contains("screens") || !root["screens"].is_array() || root["screens"].empty())
        r.fail("screens", "is missing or not a non-empty array");
    const json& screens = root["screens"];
    for (std::size_t i = 0; i < screens.size(); ++i)
        wall.screens.push_back(readScreen(r, screens[i], "screens[" + std::to_string(i) + "]"));

    // Viewports: a screen alone in its node's window may omit its viewport (it fills the window);
    // screens sharing one must give theirs. Each node has a window of its own (cluster walls), so
    // only viewports of one node may not overlap.
    const WindowRect whole{0, 0, wall.windowWidth_px, wall.windowHeight_px};
    for (std::size_t i = 0; i < wall.screens.size(); ++i) {
        const std::string key = "screens[" + std::to_string(i) + "]";
        WindowRect& v = wall.screens[i].viewport;
        if (!screens[i].contains("viewport")) {
            const auto sharing = std::count_if(wall.screens.begin(), wall.screens.end(),
                                               [&](const WallScreen& other) { return other.node == wall.screens[i].node; });
            if (sharing > 1) r.fail(key + ".viewport", "is missing (needed when a window shows several screens)");
            v = whole;
        }
        // Compared as differences: x + width may overflow an int.
        if (v.x_px < 0 || v.y_px < 0 || v.width_px > whole.width_px - v.x_px || v.height_px > whole.height_px - v.y_px)
            r.fail(key + ".viewport", "reaches outside the " + std::to_string(whole.width_px) + "x" +
                                          std::to_string(whole.height_px) + " window");
        for (std::size_t j = 0; j < i; ++j) {
            if (wall.screens[j].screen.name == wall.screens[i].screen.name)
                r.fail(key + ".name", "'" + wall.screens[i].screen.name + "' is used by screens[" + std::to_string(j) + "] too");
            if (wall.screens[j].node == wall.screens[i].node && overlaps(wall.screens[j].viewport, v))
                r.fail(key + ".viewport", "overlaps the viewport of screen '" + wall.screens[j].screen.name + "'");
        }
    }

    if (root.contains("default_head")) wall.defaultHead = readHead(r, root["default_head"], "default_head");
    else {
        // In front of the first screen's centre at arm's length: where a user of a monitor sits.
        const ScreenBasis basis = screenBasis(wall.screens.front().screen);
        const Screen& first = wall.screens.front().screen;
        wall.defaultHead.position_wall_m =
            first.pa_m + 0.5 * (first.pb_m - first.pa_m) + 0.5 * (first.pc_m - first.pa_m) + kDesktopViewDistance_m * basis.normal;
    }
    for (const WallScreen& screen : wall.screens) {
        const ScreenBasis basis = screenBasis(screen.screen);
        if (glm::dot(wall.defaultHead.position_wall_m - screen.screen.pa_m, basis.normal) <= 0.0)
            r.fail("default_head", "is on or behind the plane of screen '" + screen.screen.name +
                                       "' (its corners may be in the wrong order: pa lower left, pb lower right, pc upper left as seen by the user)");
    }

    if (root.contains("trackers")) {
        const json& trackers = root["trackers"];
        if (!trackers.is_array()) r.fail("trackers", "is not an array");
        for (std::size_t i = 0; i < trackers.size(); ++i)
            wall.trackers.push_back(readTracker(r, trackers[i], "trackers[" + std::to_string(i) + "]"));
    }
    if (root.contains("head_target")) wall.headTarget = r.string(root["head_target"], "head_target");
    if (root.contains("hand_target")) wall.handTarget = r.string(root["hand_target"], "hand_target");
    if (root.contains("filtering")) wall.filtering = readFiltering(r, root["filtering"]);
    return wall;
}

}  // namespace

WallConfig parseWallConfig(std::string_view text, std::string_view source) {
    json root;
    try {
        root = json::parse(text);
    } catch (const json::parse_error& e) {
        throw Error(source, "not valid JSON (byte " + std::to_string(e.byte) + ")");
    } catch (const json::exception& e) {  // a number too large for a double: out_of_range
        throw Error(source, std::string("not valid JSON (") + e.what() + ")");
    }
    const Reader reader(source);
    try {
        return readWall(reader, root, source);
    } catch (const json::exception& e) {
        throw Error(source, e.what());
    }
}

WallConfig loadWallConfig(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string(), "cannot open the wall file");
    std::ostringstream text;
    text << in.rdbuf();
    return parseWallConfig(text.str(), path.string());
}

WallConfig desktopWall(int windowWidth_px, int windowHeight_px) {
    WallConfig wall;
    wall.name = "desktop";
    wall.windowWidth_px = windowWidth_px;
    wall.windowHeight_px = windowHeight_px;
    wall.screens.push_back({desktopScreen(windowWidth_px, windowHeight_px), {0, 0, windowWidth_px, windowHeight_px}});
    wall.defaultHead = desktopHead();
    return wall;
}

}  // namespace cw::render
