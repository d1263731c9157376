#pragma once
/// \file
/// The embedded default city: a seeded procedural generator, so citywall runs with no data at all.

#include <cw/generalization/CityModel.h>

#include <cstdint>
#include <optional>
#include <string_view>

namespace cw::generalization {

struct SyntheticCitySpec {
    int buildings = 300;        ///< target building count (the result is within a few percent)
    int roadFeatures = 80;      ///< target road feature count
    std::uint64_t seed = 1;
    /// One ring and two radials instead of a metropolis's rings and radials: the arterials, and so
    /// the coarse LOAs, form a few huge cells of thousands of buildings each (cell-based
    /// generalization's costly case: the benchmark's second city).
    bool fewArterials = false;
};

/// The named presets: "tiny" (a few hundred buildings), "small" (~5k), "berlin" (62k buildings,
/// 13k road features: the size of Table 1 of the generalization paper), "superblocks" (berlin's
/// buildings and streets between few arterials). Empty for unknown names.
std::optional<SyntheticCitySpec> syntheticCityPreset(std::string_view name);

/// A deterministic city: a road hierarchy (a motorway ring, arterials, a street grid, service lanes),
/// buildings with varied heights and a few towers, a river and a lake. Georeferenced near Berlin
/// (frame "EPSG:32633", UTM 33N), so exports land on a real map.
CityModel generateSyntheticCity(const SyntheticCitySpec& spec);

}  // namespace cw::generalization
