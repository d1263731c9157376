#pragma once
/// \file
/// Exports of a generalized city for GIS and DCC tools. Every file is written atomically.

#include <cw/generalization/bake.h>

#include <filesystem>

namespace cw::generalization {

/// Writes DIR/loa1.geojson, loa2.geojson, ... (RFC 7946: WGS84 longitude/latitude, counter-clockwise
/// outer rings). Each feature has properties kind (cell, block, landmark, road, water), id,
/// generalizes_to, height and, for cells, building_count, footprint_area_m2, mean_height_m,
/// height_variance_m2. \throws std::runtime_error naming the file on failure.
void writeGeoJson(const std::filesystem::path& directory, const CityModel& city,
                  const GeneralizedCity& generalized);

/// Writes one glTF 2.0 binary with a node per LOA ("LOA1", ...) holding its meshes (a landmark
/// shown in several LOAs is one mesh instanced by several nodes). glTF is y-up: city (x, y, z) maps
/// to glTF (x, z, -y). \throws std::runtime_error naming the file on failure.
void writeGlb(const std::filesystem::path& file, const std::vector<FeatureMesh>& meshes,
              const GeneralizedCity& generalized);

/// Writes DIR/loa1.png, ... plan views: blocks grey, landmarks coloured by hierarchy level, roads,
/// water. widthPx is the longer side. \throws std::runtime_error naming the file on failure.
void writePreviewPngs(const std::filesystem::path& directory, const CityModel& city,
                      const GeneralizedCity& generalized, int widthPx = 2048);

}  // namespace cw::generalization
