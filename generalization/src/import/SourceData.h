#pragma once
// What each reader hands to the merge step in importInputs(): features in the reader's own CRS,
// not yet cleaned. The merge step projects, shifts to the city origin and normalizes them all
// the same way, so readers stay small and every format gets the same repairs and warnings.

#include <cw/generalization/CityModel.h>
#include <cw/generalization/import.h>

#include <string>
#include <vector>

namespace cw::generalization::detail {

/// A CRS value meaning "metric coordinates with no georeference": used as they are, never
/// reprojected (a shapefile without .prj, for example).
inline constexpr const char* kLocalCrs = "LOCAL";
/// A CRS value meaning "already in the city frame": not projected and not shifted to the origin
/// (a CAD manifest with "crs": "local").
inline constexpr const char* kCityFrameCrs = "CITY";

/// One reader's output for one CRS.
struct SourceData {
    std::string source;  ///< the file or input name, for warnings and errors
    std::string crs;     ///< a PROJ CRS string, kLocalCrs or kCityFrameCrs

    /// Footprints in `crs` coordinates. A building with cadModel >= 0 is the exception: its
    /// footprint is in metres relative to that model's position (x, y), because a placed model is
    /// rigid and must not be bent by a projection.
    std::vector<Building> buildings;
    std::vector<Road> roads;
    std::vector<WaterArea> water;
    std::vector<Square> squares;
    /// Positions in `crs` coordinates (x, y; z in metres); building indices refer to `buildings`.
    std::vector<CadModel> cadModels;
    std::vector<Warning> warnings;

    void warn(std::string feature, std::string reason) {
        warnings.push_back(Warning{source, std::move(feature), std::move(reason)});
    }
};

/// `path: message` as an InputError, the single format of every fatal import problem (one line:
/// cw::Error escapes control characters quoted from the input).
[[noreturn]] inline void throwInputError(const std::string& path, const std::string& message) {
    throw InputError(path, message);
}

SourceData readOsm(const std::string& path, const ImportOptions& options);
/// One SourceData per layer (layers may differ in CRS).
std::vector<SourceData> readGdal(const std::string& path, const ImportOptions& options);
SourceData readCityGml(const std::string& path, const ImportOptions& options);
SourceData readCadManifest(const std::string& path, const ImportOptions& options);

/// A CityGML srsName (EPSG URN or URL, OGC compound URN, AdV "urn:adv:crs:..." names) as a PROJ
/// CRS string for its horizontal part, or empty when it is not recognized.
std::string crsFromSrsName(const std::string& srsName);

/// Parses an OSM-style length: "12", "12.5 m", "12,5", "40'", "40 ft", "10'6\"". Metres, or a
/// negative value when the text is not a length.
double parseLength_m(const std::string& text);

}  // namespace cw::generalization::detail
