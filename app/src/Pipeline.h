#pragma once
// The preprocessing pipeline shared by `citywall preprocess` and `citywall bench preprocess`:
// import -> generalize -> bake -> scene file (+ exports), with the time of every stage.

#include <cw/generalization/facades.h>
#include <cw/generalization/generalize.h>
#include <cw/generalization/import.h>
#include <cw/generalization/repair.h>
#include <cw/generalization/roofs.h>
#include <cw/generalization/salience.h>
#include <cw/generalization/terrain.h>
#include <cw/materials/MaterialLibrary.h>

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cw::app {

/// `preprocess --repair`: line inputs (DXF, shapefile, GeoPackage) are repaired like `citywall
/// repair` does before they are imported.
struct InlineRepair {
    generalization::RepairOptions options;
    std::optional<std::filesystem::path> joinsFile;
};

/// Line inputs replaced by one repaired GeoPackage (a temporary file, removed with this object).
class RepairedInputs {
public:
    RepairedInputs(const std::vector<std::string>& inputs, const InlineRepair& repair);
    RepairedInputs(const RepairedInputs&) = delete;
    RepairedInputs& operator=(const RepairedInputs&) = delete;
    ~RepairedInputs();

    const std::vector<std::string>& inputs() const { return m_inputs; }
    /// One per ambiguity the repair left ("dangling edge", "nested loop", ...).
    const std::vector<generalization::Warning>& warnings() const { return m_warnings; }

private:
    std::vector<std::string> m_inputs;
    std::vector<generalization::Warning> m_warnings;
    std::filesystem::path m_temporary;
};

struct PreprocessOptions {
    std::vector<std::string> inputs;
    std::filesystem::path output;
    generalization::ImportOptions import;  ///< keptTags comes from the salience weights
    generalization::GeneralizationOptions generalization;  ///< salience comes from the weights
    std::string salience = "default";      ///< --salience: "height", "default" or a weights file
    generalization::RoofRules roofs;  ///< --roofs none|simple, --roof-pitch
    std::optional<std::filesystem::path> geojsonDirectory;
    std::optional<std::filesystem::path> glbFile;
    std::optional<std::filesystem::path> previewDirectory;
    int previewSize_px = 2048;
    std::optional<std::filesystem::path> reportFile;
    bool force = false;
    bool quiet = false;
    std::optional<InlineRepair> repair;
    std::optional<std::filesystem::path> terrainFile;     ///< --terrain DEM: terrain under the city, buildings on it
    generalization::TerrainOptions terrain;
    std::optional<std::filesystem::path> watertightFile;  ///< --watertight OUT.{ply,obj,stl}: needs terrainFile
    std::optional<std::filesystem::path> materialsDirectory;  ///< --materials DIR (library.json); else the built-in library
    /// A library in memory (`bench render --materials N`); wins over materialsDirectory when set. The
    /// scene's input key names its source, size and material names, so a different one bakes again.
    std::optional<materials::MaterialLibrary> library;
    std::optional<std::filesystem::path> materialOverridesFile;  ///< --material-overrides FILE.json
    std::uint32_t textureSize_px = 512;   ///< --texture-size: texture layer size
    generalization::FacadeRules facades;
};

struct StageSeconds {
    double import = 0.0;
    double terrain = 0.0;
    double salience = 0.0;
    double generalize = 0.0;
    double bake = 0.0;
    double write = 0.0;
    double exports = 0.0;
    double total = 0.0;
};

struct PreprocessResult {
    bool reused = false;   ///< the existing output was up to date; nothing was recomputed
    generalization::CityModel city;
    generalization::SalienceWeights salienceWeights;
    std::vector<generalization::BuildingSalience> salience;  ///< per building
    generalization::GeneralizedCity generalized;
    StageSeconds seconds;
    std::size_t sceneBytes = 0;
    generalization::TerrainStats terrain;        ///< with --terrain
    generalization::MeshChecks watertightChecks;  ///< with --watertight
    /// The materials: how many, the texture layers, and buildings per style (by style name).
    struct Materials {
        std::size_t count = 0;
        std::uint32_t textureLayers = 0;
        std::vector<std::pair<std::string, std::size_t>> perStyle;
    } materials;
};

/// A string that changes whenever an input file, an option or the program version changes.
std::string inputKeyFor(const PreprocessOptions& options);

/// Runs the pipeline. Prints progress to stderr unless quiet.
/// \throws cw::Error (generalization::InputError is one) with a one-line message.
PreprocessResult runPreprocess(const PreprocessOptions& options);

/// Peak resident set size of this process so far, MiB.
double peakRss_mb();

}  // namespace cw::app
