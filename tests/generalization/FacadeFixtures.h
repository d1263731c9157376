#pragma once
// Buildings for the LOA 0 facade tests (FacadesTest, FacadeTilesTest): boxes with measured heights,
// and roof rules that keep every roof flat.

#include <cw/generalization/CityModel.h>
#include <cw/generalization/roofs.h>

#include <string>
#include <utility>

namespace cw::generalization::test {

/// An axis-aligned box building [x0, x1] x [y0, y1] of a measured height.
inline Building box(double x0, double y0, double x1, double y1, double height_m, std::string id = "osm:w1") {
    Building building;
    building.sourceId = std::move(id);
    building.footprint.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    building.height_m = height_m;
    building.heightSource = HeightSource::Measured;
    return building;
}

/// The roof rule switched off: every building a flat-roofed prism.
inline RoofRules flatRoofs() {
    RoofRules rules;
    rules.style = RoofStyle::None;
    return rules;
}

}  // namespace cw::generalization::test
