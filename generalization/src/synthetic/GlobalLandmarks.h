#pragma once
// The named city-wide landmarks (towers, offices, churches, slabs): their footprints are placed
// first, their heights and names are set last, and the layout decides how many a city gets.
// Private to src/synthetic.

#include <array>
#include <cstdint>

namespace cw::generalization::synthetic {

enum class LandmarkShape : std::uint8_t { Tower, Office, Church, Slab };

struct GlobalLandmark {
    const char* name;
    double height_m;
    LandmarkShape shape;
    double size_m;          // tower radius or office/church length
    double radiusFraction;  // position: fraction of the city radius ...
    double angle_deg;       // ... and bearing (0 east, 90 north)
};

// Ordered so that the first few are spread widely: small cities take a prefix.
inline constexpr std::array<GlobalLandmark, 14> kGlobalLandmarks{{
    {"Fernsehturm", 250.0, LandmarkShape::Tower, 16.0, 0.03, 45.0},
    {"Funkturm", 147.0, LandmarkShape::Tower, 10.0, 0.42, 255.0},
    {"Treptowers", 125.0, LandmarkShape::Office, 34.0, 0.33, 345.0},
    {"Ideal-Hochhaus", 89.0, LandmarkShape::Slab, 50.0, 0.55, 130.0},
    {"Berliner Dom", 98.0, LandmarkShape::Church, 70.0, 0.05, 170.0},
    {"Park Inn", 125.0, LandmarkShape::Office, 40.0, 0.06, 80.0},
    {"Kollhoff-Tower", 103.0, LandmarkShape::Office, 30.0, 0.11, 215.0},
    {"Kaiser-Wilhelm-Gedächtniskirche", 71.0, LandmarkShape::Church, 50.0, 0.22, 232.0},
    {"Steglitzer Kreisel", 119.0, LandmarkShape::Office, 36.0, 0.48, 205.0},
    {"Estrel Tower", 176.0, LandmarkShape::Office, 32.0, 0.38, 300.0},
    {"Rathaus Schöneberg", 70.0, LandmarkShape::Slab, 60.0, 0.26, 262.0},
    {"Hochhaus Märkisches Viertel", 64.0, LandmarkShape::Slab, 55.0, 0.7, 95.0},
    {"Fernmeldeturm Schäferberg", 212.0, LandmarkShape::Tower, 11.0, 0.8, 235.0},
    {"Rathaus Spandau", 80.0, LandmarkShape::Office, 40.0, 0.78, 280.0},
}};

}  // namespace cw::generalization::synthetic
