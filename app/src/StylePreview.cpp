#include "StylePreview.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <system_error>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>
#include <cw/materials/MaterialOverrides.h>

#include "Pipeline.h"
#include "Viewer.h"

namespace cw::app {
namespace {

// One footprint per style, 16 m x 12 m, 15 m high (five storeys of windows), 120 m apart along a
// parallel: far enough that a neighbour never enters another's frame at the view below.
constexpr double kWidth_m = 16.0, kDepth_m = 12.0, kHeight_m = 15.0, kSpacing_m = 120.0;
// Somewhere in lon/lat (GeoJSON's frame; the importer picks the UTM zone): Berlin.
constexpr double kLongitude_deg = 13.4, kLatitude_deg = 52.52;
constexpr double kMetresPerDegreeLatitude = 111320.0;
// The view: from the south-west, a little above, so two facades and the roof show.
constexpr double kViewYaw_deg = 35.0, kViewPitch_deg = -12.0;
// The desktop screen's half-width over its distance (render::desktopScreen, desktopHead): the
// horizontal half field of view's tangent.
constexpr double kHalfFovTangent = 0.3 / 0.7;

/// A folder of our own under the system temp folder, removed with its content on destruction.
class ScratchFolder {
public:
    ScratchFolder() : m_path(std::filesystem::temp_directory_path() / ("citywall-materials-preview-" + std::to_string(::getpid()))) {
        std::filesystem::remove_all(m_path);
        std::filesystem::create_directories(m_path);
    }
    ScratchFolder(const ScratchFolder&) = delete;
    ScratchFolder& operator=(const ScratchFolder&) = delete;
    ~ScratchFolder() {
        std::error_code ignored;
        std::filesystem::remove_all(m_path, ignored);
    }
    const std::filesystem::path& path() const noexcept { return m_path; }

private:
    std::filesystem::path m_path;
};

std::string buildingName(const std::string& style) { return "citywall preview: " + style; }

/// The GeoJSON input: footprint i for style i, west to east.
std::string previewInput(const materials::MaterialLibrary& library) {
    const double metresPerDegreeLongitude = kMetresPerDegreeLatitude * std::cos(kLatitude_deg * std::numbers::pi / 180.0);
    nlohmann::json features = nlohmann::json::array();
    for (std::size_t i = 0; i < library.styles.size(); ++i) {
        const double east_m = static_cast<double>(i) * kSpacing_m;
        const double west = kLongitude_deg + (east_m - 0.5 * kWidth_m) / metresPerDegreeLongitude;
        const double east = kLongitude_deg + (east_m + 0.5 * kWidth_m) / metresPerDegreeLongitude;
        const double south = kLatitude_deg - 0.5 * kDepth_m / kMetresPerDegreeLatitude;
        const double north = kLatitude_deg + 0.5 * kDepth_m / kMetresPerDegreeLatitude;
        features.push_back({{"type", "Feature"},
                            {"properties", {{"name", buildingName(library.styles[i].name)}, {"height", kHeight_m}}},
                            {"geometry",
                             {{"type", "Polygon"},
                              {"coordinates", {{{west, south}, {east, south}, {east, north}, {west, north}, {west, south}}}}}}});
    }
    return nlohmann::json{{"type", "FeatureCollection"}, {"features", features}}.dump() + "\n";
}

/// The --material-overrides file: each footprint gets its style by name.
std::string previewOverrides(const materials::MaterialLibrary& library) {
    nlohmann::json buildings = nlohmann::json::array();
    for (const materials::Style& style : library.styles) buildings.push_back({{"name", buildingName(style.name)}, {"style", style.name}});
    return nlohmann::json{{"buildings", buildings}}.dump() + "\n";
}

/// A camera key in front of `building` (its centre and height), framing it in `frame_px`.
nlohmann::json cameraKeyFor(const generalization::Building& building, double t_s, glm::ivec2 frame_px) {
    double x = 0.0, y = 0.0, radius_m = 0.0;
    const auto& ring = building.footprint.outer;
    for (const auto& point : ring) {
        x += point.x;
        y += point.y;
    }
    x /= static_cast<double>(ring.size());
    y /= static_cast<double>(ring.size());
    for (const auto& point : ring) radius_m = std::max(radius_m, std::hypot(point.x - x, point.y - y));
    // Far enough that the footprint's circle fits the width and the walls plus a roof the height
    // (measured from the circle's near side).
    const double verticalTangent = kHalfFovTangent * frame_px.y / frame_px.x;
    const double distance_m =
        radius_m + std::max(radius_m / kHalfFovTangent, 0.75 * building.height_m / verticalTangent);
    const double yaw = kViewYaw_deg * std::numbers::pi / 180.0, pitch = kViewPitch_deg * std::numbers::pi / 180.0;
    const double targetZ_m = building.baseZ_m + 0.5 * building.height_m;
    const double position[3] = {x - std::sin(yaw) * std::cos(pitch) * distance_m, y - std::cos(yaw) * std::cos(pitch) * distance_m,
                                targetZ_m - std::sin(pitch) * distance_m};
    return {{"t", t_s}, {"position", position}, {"yaw_deg", kViewYaw_deg}, {"pitch_deg", kViewPitch_deg}};
}

/// "wall brick_red", "roof roof_tiles", ... for the materials a building of the preview got.
std::vector<std::string> drawnMaterials(const materials::MaterialLibrary& library, const materials::MaterialOverrides& overrides,
                                        const generalization::Building& building) {
    const materials::BuildingMaterials drawn = overrides.materialsFor(library, building.sourceId, building.name);
    std::vector<std::string> lines;
    for (std::size_t c = 0; c < materials::kCategoryCount; ++c) {
        if (drawn.material[c] < 0) continue;
        lines.push_back(std::string(materials::categoryName(static_cast<materials::Category>(c))) + " " +
                        library.materials[static_cast<std::size_t>(drawn.material[c])].name);
    }
    return lines;
}

}  // namespace

std::vector<StyleFrame> renderStylePreview(const materials::MaterialLibrary& library, const StylePreviewOptions& options) {
    const ScratchFolder scratch;
    const std::filesystem::path input = scratch.path() / "styles.geojson";
    const std::filesystem::path overridesFile = scratch.path() / "overrides.json";
    writeFileAtomically(input, previewInput(library));
    writeFileAtomically(overridesFile, previewOverrides(library));

    PreprocessOptions preprocess;
    preprocess.inputs = {input.string()};
    preprocess.output = scratch.path() / "styles.cwscene";
    preprocess.library = library;
    preprocess.materialOverridesFile = overridesFile;
    preprocess.textureSize_px = options.textureSize_px;
    preprocess.force = true;
    preprocess.quiet = options.quiet;
    const PreprocessResult baked = runPreprocess(preprocess);
    const materials::MaterialOverrides overrides = materials::MaterialOverrides::load(overridesFile, library);

    std::vector<StyleFrame> frames;
    nlohmann::json keys = nlohmann::json::array();
    for (const materials::Style& style : library.styles) {
        const auto building = std::find_if(baked.city.buildings.begin(), baked.city.buildings.end(),
                                           [&](const generalization::Building& b) { return b.name == buildingName(style.name); });
        if (building == baked.city.buildings.end())
            throw Error("style '" + style.name + "'", "its preview building did not come through the import");
        keys.push_back(cameraKeyFor(*building, static_cast<double>(frames.size()), options.frame_px));
        frames.push_back({style.name, drawnMaterials(library, overrides, *building), {}});
    }
    const std::filesystem::path path = scratch.path() / "camera.json";
    writeFileAtomically(path, nlohmann::json{{"keys", keys}}.dump(2) + "\n");

    ViewOptions view;
    view.scene = preprocess.output;
    view.headless = true;
    view.quiet = options.quiet;
    view.size_px = options.frame_px;
    view.view.fixedLoa = 0;       // the city as it is: the textured facades
    view.effects.legend = false;  // no landmark note over a preview
    view.cameraPath = path;
    view.fps = 1.0;               // frame i at t = i s: exactly key i
    view.frames = static_cast<int>(frames.size());
    view.outDirectory = scratch.path() / "frames";
    runHeadless(view);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "%06zu.png", i);
        frames[i].frame = render::readImage(*view.outDirectory / name);
    }
    return frames;
}

}  // namespace cw::app
