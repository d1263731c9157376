// Street names: a German stem and suffix drawn from the caller's stream, so a name costs exactly two
// draws wherever it is asked for.

#include "CityBuilder.h"

#include <array>
#include <string>

namespace cw::generalization::synthetic {

namespace {

constexpr std::array<const char*, 24> kStreetStems{"Linden", "Birken",  "Eichen",  "Rosen",     "Goethe",  "Schiller",
                                                   "Kant",   "Hegel",   "Fontane", "Heine",     "Lessing", "Humboldt",
                                                   "Mozart", "Bach",    "Ahorn",   "Kastanien", "Weiden",  "Buchen",
                                                   "Tannen", "Flieder", "Nelken",  "Dahlien",   "Tulpen",  "Herder"};
constexpr std::array<const char*, 6> kStreetSuffixes{"straße", "weg", "allee", "ring", "damm", "gasse"};

}  // namespace

std::string CityBuilder::streetName(Random& random) const {
    return std::string(kStreetStems[static_cast<std::size_t>(random.uniformInt(0, kStreetStems.size() - 1))]) +
           kStreetSuffixes[static_cast<std::size_t>(random.uniformInt(0, kStreetSuffixes.size() - 1))];
}

}  // namespace cw::generalization::synthetic
