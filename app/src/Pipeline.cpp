#include "Pipeline.h"

#include "CadDrawing.h"
#include "SceneBaking.h"
#include "SceneMaterials.h"

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>
#include <cw/generalization/bake.h>
#include <cw/generalization/export.h>
#include <cw/scene/SceneFile.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <sstream>

#include <sys/resource.h>
#include <unistd.h>

namespace cw::app {
namespace {

using Clock = std::chrono::steady_clock;

// LOA 0's maps in the GLB: a city's few dozen materials and composites at this size keep the file
// in megabytes, and Blender shows a facade tile well at it.
constexpr std::uint32_t kGlbTextureSize_px = 256;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

class ProgressPrinter {
public:
    explicit ProgressPrinter(bool enabled) : m_enabled(enabled), m_start(Clock::now()) {}
    void operator()(const std::string& stage) const {
        if (m_enabled) std::fprintf(stderr, "[%7.3f s] %s\n", secondsSince(m_start), stage.c_str());
    }

private:
    bool m_enabled;
    Clock::time_point m_start;
};

bool isFileInput(const std::string& input) { return !input.starts_with("synthetic:"); }

// The outputs a reuse must find in place: exports and the report cannot be made from a scene file alone.
bool requestedExportsExist(const PreprocessOptions& options, int loaCount) {
    const auto loaFilesExist = [&](const std::filesystem::path& directory, const char* extension) {
        for (int level = 1; level <= loaCount; ++level) {
            if (!std::filesystem::exists(directory / ("loa" + std::to_string(level) + extension))) return false;
        }
        return true;
    };
    if (options.geojsonDirectory && (!loaFilesExist(*options.geojsonDirectory, ".geojson") ||
                                     !std::filesystem::exists(*options.geojsonDirectory / "loa0.geojson"))) {
        return false;
    }
    if (options.previewDirectory && !loaFilesExist(*options.previewDirectory, ".png")) return false;
    if (options.glbFile && !std::filesystem::exists(*options.glbFile)) return false;
    if (options.reportFile && !std::filesystem::exists(*options.reportFile)) return false;
    if (options.watertightFile && !std::filesystem::exists(*options.watertightFile)) return false;
    return true;
}

// Whether options.output was baked from the same inputs and options and its exports are in place. A
// file that does not open as a scene (an older version, a torn write) is not: it is baked again,
// so its cw::Error is the answer "no", not a failure of the run.
bool outputUpToDate(const PreprocessOptions& options, const std::string& inputKey) {
    try {
        const scene::SceneFile existing = scene::SceneFile::open(options.output);
        return existing.inputKey() == inputKey &&
               requestedExportsExist(options, static_cast<int>(existing.loas().size()));
    } catch (const Error&) {
        return false;
    }
}

// What the viewer names a dynamic landmark: its name and why it is one ("Musée Océanographique
// (wikipedia, museum)"); "Landmark (height 60 m)" without a name.
std::string landmarkLabel(const PreprocessResult& result, std::uint32_t building) {
    const generalization::Building& source = result.city.buildings[building];
    std::string label = source.name.empty() ? "Landmark" : source.name;
    if (building >= result.salience.size()) return label;
    std::string why;
    for (const std::string& reason : generalization::reasonsOf(result.salience[building], source, result.salienceWeights)) {
        if (reason == "name") continue;
        why += (why.empty() ? "" : ", ") + reason;
    }
    return why.empty() ? label : label + " (" + why + ")";
}

}  // namespace

std::string inputKeyFor(const PreprocessOptions& options) {
    std::ostringstream key;
    key.precision(17);
    key << "citywall-preprocess-4";
    for (const std::string& input : options.inputs) {
        key << "|" << input;
        if (isFileInput(input)) {
            std::error_code error;
            const auto size = std::filesystem::file_size(input, error);
            const auto modified = std::filesystem::last_write_time(input, error);
            key << ":" << size << ":" << modified.time_since_epoch().count();
        }
    }
    const auto& g = options.generalization;
    const auto& i = options.import;
    key << "|k=" << g.k << "|loas=" << g.loas << "|dstart=" << g.dStart_m << "|dyn=" << g.maxDynamicLandmarks
        << "|cov=" << g.minCoverage << "|builtup=" << g.builtUpRadius_m << "|sliver=" << g.sliverWidth_m
        << "|minarea=" << g.minBlockArea_m2 << "|simplify=" << g.simplifyTolerance_m << "|widths=";
    for (double width : g.roadHalfWidth_m) key << width << ",";
    key << "|height=" << i.heightField << "|weight=" << i.weightField << "|level=" << i.metresPerLevel
        << "|minor=" << i.includeMinorWays;
    const auto& h = i.heightRules;
    key << "|floors=" << h.metresPerFloor << "," << h.knownNeighbourRadius_m << "," << h.minKnownNeighbours << ","
        << h.largeFloors << "," << h.neighbourGap_m << "," << h.neighbourStrength << "," << h.neighbourPasses << ","
        << h.minFloors << "," << h.maxFloors;
    for (const auto& band : h.bands) key << ";" << band.maxArea_m2 << ":" << band.floors;
    key << "|roofs=" << static_cast<int>(options.roofs.style) << "," << options.roofs.pitch_deg;
    const auto fileStamp = [&](const std::filesystem::path& file) {
        std::error_code error;
        key << file.string() << ":" << std::filesystem::file_size(file, error) << ":"
            << std::filesystem::last_write_time(file, error).time_since_epoch().count();
    };
    key << "|salience=";
    if (options.salience == "height" || options.salience == "default") key << options.salience;
    else fileStamp(options.salience);
    key << "|materials=";
    if (options.library) {
        key << "memory:" << options.library->source << ":" << options.library->materials.size();
        for (const materials::Material& material : options.library->materials) key << "," << material.name;
    } else if (options.materialsDirectory) {
        fileStamp(*options.materialsDirectory / "library.json");
    }
    key << "|overrides=";
    if (options.materialOverridesFile) fileStamp(*options.materialOverridesFile);
    const auto& f = options.facades;
    key << "|textures=" << options.textureSize_px << "|facades=" << f.groundFloor_m << "," << f.floorHeight_m << ","
        << f.partyWallDistance_m << "," << f.streetDistance_m;
    if (options.repair) {
        const auto& r = options.repair->options;
        key << "|repair=" << r.snapTolerance_m << "," << r.streetExtension_m << "," << r.minFootprintArea_m2 << ","
            << static_cast<int>(r.nestedLoops);
        if (options.repair->joinsFile) {
            std::error_code error;
            key << "|joins=" << options.repair->joinsFile->string() << ":"
                << std::filesystem::last_write_time(*options.repair->joinsFile, error).time_since_epoch().count();
        }
    }
    if (options.terrainFile) {
        std::error_code error;
        const auto& t = options.terrain;
        key << "|terrain=" << options.terrainFile->string() << ":" << std::filesystem::file_size(*options.terrainFile, error)
            << ":" << std::filesystem::last_write_time(*options.terrainFile, error).time_since_epoch().count() << ","
            << t.margin_m << "," << t.tolerance_m << "," << t.gridSpacing_m << "," << t.streetConstraints;
    }
    return key.str();
}

PreprocessResult runPreprocess(const PreprocessOptions& options) {
    const Clock::time_point start = Clock::now();
    // Progress is for a person watching a terminal; logs and pipes get only the outcome.
    const ProgressPrinter progress(!options.quiet && ::isatty(STDERR_FILENO));
    PreprocessResult result;
    const std::string inputKey = inputKeyFor(options);

    if (!options.force && std::filesystem::exists(options.output)) {
        if (outputUpToDate(options, inputKey)) {
            if (!options.quiet) {
                std::fprintf(stderr, "%s is up to date (same inputs and options); --force rebuilds it\n",
                             options.output.string().c_str());
            }
            result.reused = true;
            result.sceneBytes = std::filesystem::file_size(options.output);
            result.seconds.total = secondsSince(start);
            return result;
        }
    }

    // The library before the inputs: a bad one fails in a moment, not after the import.
    const materials::MaterialLibrary library = options.library              ? *options.library
                                               : options.materialsDirectory ? materials::loadMaterialLibrary(*options.materialsDirectory)
                                                                            : materials::builtInMaterialLibrary();
    const materials::MaterialOverrides overrides =
        options.materialOverridesFile ? materials::MaterialOverrides::load(*options.materialOverridesFile, library)
                                      : materials::MaterialOverrides{};

    result.salienceWeights = generalization::salienceWeightsFor(options.salience);
    generalization::ImportOptions import = options.import;
    import.keptTags = result.salienceWeights.tagKeys();

    progress("import: " + std::to_string(options.inputs.size()) + " input(s)");
    Clock::time_point stage = Clock::now();
    if (options.repair) {
        const RepairedInputs repaired(options.inputs, *options.repair);
        result.city = generalization::importInputs(repaired.inputs(), import);
        result.city.warnings.insert(result.city.warnings.end(), repaired.warnings().begin(), repaired.warnings().end());
    } else {
        result.city = generalization::importInputs(options.inputs, import);
    }
    result.seconds.import = secondsSince(stage);
    progress("import: " + std::to_string(result.city.buildings.size()) + " buildings, " +
             std::to_string(result.city.roads.size()) + " roads, " + std::to_string(result.city.water.size()) +
             " water areas in " + result.city.frame.crs);

    if (options.terrainFile) {
        progress("terrain: " + options.terrainFile->string());
        stage = Clock::now();
        result.terrain = generalization::buildTerrain(result.city, *options.terrainFile, options.terrain);
        result.seconds.terrain = secondsSince(stage);
        progress("terrain: " + std::to_string(result.terrain.vertices) + " vertices, " +
                 std::to_string(result.terrain.triangles) + " triangles, max deviation " +
                 std::to_string(result.terrain.maxDeviation_m) + " m");
    }

    stage = Clock::now();
    progress("salience: " + result.salienceWeights.source);
    result.salience = generalization::computeSalience(result.city, result.salienceWeights);
    result.seconds.salience = secondsSince(stage);
    stage = Clock::now();
    generalization::GeneralizationOptions generalization = options.generalization;
    generalization.salience = generalization::scoresOf(result.salience);
    generalization.localMargin = result.salienceWeights.localMargin_m;
    result.generalized = generalization::generalize(
        result.city, generalization, [&](const std::string& what) { progress(what); });
    result.seconds.generalize = secondsSince(stage);

    progress("bake: meshes");
    stage = Clock::now();
    std::vector<generalization::FeatureMesh> meshes = generalization::bakeMeshes(result.city, result.generalized, options.roofs);
    progress("bake: LOA 0 and facades");
    const std::vector<materials::BuildingMaterials> drawn = drawCityMaterials(result.city, library, overrides);
    generalization::CityAsItIs cityAsItIs = generalization::bakeCityAsItIs(
        result.city, options.roofs, windowWidths(library, drawn), options.facades);
    generalization::dressLandmarks(meshes, cityAsItIs);
    // CAD models replace their prisms (LOA 0 and the landmark meshes) with their own textured
    // meshes; their materials come after the library's in the scene's table.
    materials::MaterialLibrary drawnLibrary = library;
    if (!result.city.cadModels.empty()) {
        progress("bake: " + std::to_string(result.city.cadModels.size()) + " CAD models");
        CadDrawing cad = loadCadDrawing(result.city, library.materials.size(), result.city.warnings);
        drawCadModels(meshes, cad);
        drawCadModels(cityAsItIs.meshes, cad);
        std::move(cad.materials.begin(), cad.materials.end(), std::back_inserter(drawnLibrary.materials));
    }
    progress("bake: " + std::to_string(drawnLibrary.materials.size()) + " materials");
    SceneMaterials materials = sceneMaterials(
        drawnLibrary, materials::bakeTextures(drawnLibrary, options.textureSize_px), drawn, cityAsItIs.facades);
    result.materials.count = drawnLibrary.materials.size();
    result.materials.textureLayers = materials.textures.albedoLayers + materials.textures.normalLayers +
                                     materials.textures.ormLayers;
    for (std::size_t s = 0; s < library.styles.size(); ++s) {
        const auto buildings = static_cast<std::size_t>(std::count_if(
            drawn.begin(), drawn.end(), [&](const materials::BuildingMaterials& b) { return b.style == s; }));
        result.materials.perStyle.emplace_back(library.styles[s].name, buildings);
    }
    progress("bake: scene buffers");
    scene::SceneData scene = toSceneData(result.city, result.generalized, meshes, &cityAsItIs, std::move(materials));
    scene.inputKey = inputKey;
    for (const generalization::DynamicLandmark& landmark : result.generalized.dynamicLandmarks)
        scene.dynamicLandmarkLabels.push_back(landmarkLabel(result, landmark.building));
    result.seconds.bake = secondsSince(stage);

    progress("write: " + options.output.string());
    stage = Clock::now();
    if (options.output.has_parent_path()) std::filesystem::create_directories(options.output.parent_path());
    AtomicFileWriter sceneFile(options.output);
    scene::encodeScene(scene, [&](std::span<const std::byte> piece) { sceneFile.write(piece); });
    result.sceneBytes = sceneFile.bytesWritten();
    sceneFile.commit();
    result.seconds.write = secondsSince(stage);

    stage = Clock::now();
    const generalization::BuildingLooks looks{&library, &drawn};
    if (options.geojsonDirectory) {
        progress("export: GeoJSON to " + options.geojsonDirectory->string());
        generalization::writeGeoJson(*options.geojsonDirectory, result.city, result.generalized, looks,
                                     {&result.salience, &result.salienceWeights});
    }
    if (options.glbFile) {
        progress("export: glTF to " + options.glbFile->string());
        const generalization::TexturedLoa0 loa0{&cityAsItIs, looks, std::min(options.textureSize_px, kGlbTextureSize_px)};
        generalization::writeGlb(*options.glbFile, meshes, result.generalized, &loa0);
    }
    if (options.previewDirectory) {
        progress("export: previews to " + options.previewDirectory->string());
        generalization::writePreviewPngs(*options.previewDirectory, result.city, result.generalized,
                                         options.previewSize_px);
    }
    if (options.watertightFile) {
        progress("export: watertight mesh to " + options.watertightFile->string());
        const generalization::ClosedMesh mesh = generalization::buildWatertightMesh(result.city);
        result.watertightChecks = generalization::checkClosedMesh(mesh);
        const auto& c = result.watertightChecks;
        if (!c.ok()) {
            throw Error("watertight mesh for " + options.watertightFile->string() + " fails the checks (valid " +
                                     std::to_string(c.polygonMesh) + ", closed " + std::to_string(c.closed) +
                                     ", self-intersecting " + std::to_string(c.selfIntersecting) + ", outward " +
                                     std::to_string(c.outwardOriented) + ")");
        }
        if (options.watertightFile->has_parent_path()) std::filesystem::create_directories(options.watertightFile->parent_path());
        generalization::writeClosedMesh(*options.watertightFile, mesh);
        progress("export: watertight " + std::to_string(mesh.vertices.size()) + " vertices, " +
                 std::to_string(mesh.triangles.size()) + " triangles, closed, no self-intersections, volume " +
                 std::to_string(c.volume_m3) + " m^3");
    }
    result.seconds.exports = secondsSince(stage);
    result.seconds.total = secondsSince(start);
    return result;
}

double peakRss_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

}  // namespace cw::app
