#pragma once
/// \file
/// Reading map data of every supported kind into one CityModel.

#include <cw/core/Error.h>
#include <cw/generalization/CityModel.h>
#include <cw/generalization/heights.h>  // assignMissingHeights(), called by importInputs()
#include <cw/generalization/salience.h>  // the default keptTags

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace cw::generalization {

/// A fatal input problem: the message is one line naming the file and, where known, the feature.
/// A cw::Error, the one error type across module edges.
class InputError : public Error {
public:
    using Error::Error;
};

struct ImportOptions {
    std::string heightField = "height";  ///< GIS attribute with the building height in metres
    std::string weightField = "weight";  ///< GIS attribute with the road weight class (integer, larger = more important)
    double metresPerLevel = 3.0;         ///< for OSM `building:levels`
    bool includeMinorWays = false;       ///< also take footways, paths, cycleways and tracks (weight 1)
    HeightRules heightRules;             ///< how buildings without heights get theirs
    /// The building tags (OSM keys, GIS field names, CityGML `function`, `usage`, `roofType`) kept
    /// in Building::tags: those the salience weights name (SalienceWeights::tagKeys()).
    std::vector<std::string> keptTags = defaultSalienceWeights().tagKeys();
};

/// Reads every input and merges them into one model in one city frame. An input is a file path
/// (.osm.pbf, .osm, .shp, .gpkg, .gml/.xml CityGML, .json CAD manifest) or a `synthetic:` name.
/// The frame is that of the first georeferenced input (geographic inputs get their UTM zone);
/// the origin is the centre of all data. Skipped features are appended to CityModel::warnings.
/// \throws InputError on unreadable, malformed or empty input.
CityModel importInputs(std::span<const std::string> inputs, const ImportOptions& options);

/// The weight class of an OSM `highway=*` value, or 0 for ways that are not roads by default
/// (footway, path, cycleway, track, steps, ...; with includeMinorWays they get 1).
int roadWeightForHighway(std::string_view highway, bool includeMinorWays);

}  // namespace cw::generalization
