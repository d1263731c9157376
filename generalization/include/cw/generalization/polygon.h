#pragma once
/// \file
/// Measures of the data model's polygons, shared by every stage and by the app, so that "the centre"
/// and "the area" of a feature mean one thing everywhere.

#include <cw/generalization/CityModel.h>

namespace cw::generalization {

/// Signed area of a ring, m^2: positive counter-clockwise.
double signedArea_m2(const Ring& ring);

/// Area of a polygon, m^2: outer ring minus holes, whatever their orientation.
double area_m2(const Polygon& polygon);

/// Area centroid of the polygon (holes subtracted), city frame; the vertex mean for a zero-area one.
Point2 centroidOf(const Polygon& polygon);

}  // namespace cw::generalization
