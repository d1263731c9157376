#pragma once
// Structural salience (Winter et al.): where a building stands in the street network. Three
// measures, each per building: it fronts a square, it stands at a junction of major roads, it
// terminates a long straight street (the street's axis, continued past its end, meets it first:
// seen from along the whole street, as a palace at the end of an avenue is).
//
//     const StructuralSalience where = structuralSalience(city, weights);
//     if (where.onSquare[b]) ...

#include <cw/generalization/CityModel.h>
#include <cw/generalization/salience.h>

#include <vector>

namespace cw::generalization::salience {

struct StructuralSalience {
    std::vector<char> onSquare;             ///< per building
    std::vector<char> atMajorJunction;      ///< per building
    std::vector<double> vistaLength_m;      ///< per building: the longest straight street it terminates, or 0
};

/// The measures of every building. Streets of weight 2 and up count for vistas (service ways and
/// paths are not seen along); a junction is a road vertex where at least three arms of roads of
/// weight >= weights.majorRoadWeight meet. Road vertices shared by several ways (OSM nodes)
/// project to identical coordinates, which is how ways are joined.
StructuralSalience structuralSalience(const CityModel& city, const SalienceWeights& weights);

}  // namespace cw::generalization::salience
