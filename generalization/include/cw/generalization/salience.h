#pragma once
/// \file
/// How salient each building is: the score that seed 000's local landmark test (§4.2, eq. 1) and
/// hierarchy vote (§4.3, the lessThan of Fig. 5) compare. The paper uses height, "lacking other
/// measures for salience"; this model adds what the data says, after Winter et al.'s visual,
/// semantic and structural salience. The visual and semantic parts are in metres of height ("a
/// wikidata entry is worth 40 m"), so that the height-only criterion is the special case with
/// every other weight 0 and the k sigma test keeps its meaning; the structural part multiplies
/// their sum (standing at the end of a long street makes a building seen, not a landmark by
/// itself). generalization/README.md gives the weights and why.
///
///     const SalienceWeights weights = salienceWeightsFor("default");  // or "height", or a file
///     options.import.keptTags = weights.tagKeys();
///     CityModel city = importInputs(inputs, options.import);
///     const std::vector<BuildingSalience> salience = computeSalience(city, weights);
///     generalization.salience = scoresOf(salience);
///     for (const std::string& why : reasonsOf(salience[b], city.buildings[b], weights, 3)) ...

#include <cw/generalization/CityModel.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cw::generalization {

/// How far a height of this source is trusted, 0 to 1: measured, CityGML and CAD heights 1,
/// `building:levels` 0.8 (storey heights vary), the rule's 0.2 (it is a function of the footprint
/// area, in whole floors, capped: it says little the footprint does not).
double heightConfidence(HeightSource source) noexcept;

/// A tag that makes a building known (semantic salience) or look distinct (a dome).
struct TagWeight {
    std::string key;    ///< "wikidata", "building", CityGML "function"; "name" matches Building::name
    std::string value;  ///< the value, or "*" for any
    /// Tags of one group count once, with the largest weight among those that match:
    /// `wikidata` and `wikipedia` both say "well known", `building=church` and
    /// `amenity=place_of_worship` both say "a church".
    std::string group;
    double weight_m = 0.0;  ///< salience in metres of height
    std::string reason;     ///< reported reason; empty: the value (key=value for "*")
};

/// The model's weights; see generalization/README.md for the defaults and why.
struct SalienceWeights {
    /// Height: the paper's criterion, the score is height_m and nothing else (exactly as before
    /// this model). Weighted: the model below.
    enum class Criterion : std::uint8_t { Height, Weighted };
    Criterion criterion = Criterion::Weighted;
    std::string source = "default";  ///< "height", "default" or the weights file, for reports

    // Visual: height times its confidence c; where c < 1 the building's size fills in.
    double height = 1.0;  ///< per metre of height, times c
    /// Per metre of size sqrt(h x cbrt(A h)) (the geometric mean of the height and the edge of a
    /// cube of the building's volume: a wide low hall stands out less than its volume says), times
    /// 1 - c. It breaks the rule's ties (its heights are whole floors up to a cap) by footprint.
    double size = 1.0;
    double detailedModel_m = 10.0;  ///< a CAD model or CityGML LoD3/4 geometry: modelled because it matters

    std::vector<TagWeight> tags;  ///< semantic tags and roof shapes

    /// A local landmark's score exceeds its cell's mean by k sigma and by at least this much: in a
    /// cell of equal houses (sigma near 0) a name or a corner site alone would otherwise stand out.
    /// 0 for the height criterion (the paper's test exactly).
    double localMargin_m = 5.0;

    // Structural: where the building stands in the street network, as fractions of the visual and
    // semantic score added to it.
    double square = 0.1;                  ///< within squareDistance_m of a square or pedestrian area
    double squareDistance_m = 10.0;
    double junction = 0.1;                ///< within junctionDistance_m of a junction of major roads
    double junctionDistance_m = 30.0;
    int majorRoadWeight = 4;              ///< secondary and up (Road::weight)
    /// Terminating a straight street of length L (at least vistaMinLength_m) seen from along it:
    /// vista x min(1, L / vistaFullLength_m). The street's axis, continued past its end by at most
    /// vistaReach_m, meets the building first.
    double vista = 0.2;
    double vistaMinLength_m = 200.0;
    double vistaFullLength_m = 1000.0;
    double vistaReach_m = 60.0;
    double vistaTolerance_deg = 5.0;      ///< a street is straight while it turns less than this

    /// The tag keys the weights name, sorted, without "name": importers keep these (ImportOptions::keptTags).
    std::vector<std::string> tagKeys() const;
};

/// The weights of generalization/README.md.
SalienceWeights defaultSalienceWeights();
/// The paper's criterion: height only.
SalienceWeights heightSalienceWeights();

/// A weights file: JSON with optional "visual", "tags" and "structural" (see the README); what it
/// leaves out keeps its default, and a "tags" list replaces the default list.
/// \throws InputError (one line: file, entry, what is wrong) on unreadable or malformed files.
SalienceWeights loadSalienceWeights(const std::filesystem::path& file);

/// `--salience`: "height", "default", or a weights file.
SalienceWeights salienceWeightsFor(const std::string& criterion);

/// One part of a building's score.
struct SalienceContribution {
    enum class Kind : std::uint8_t { Height, Size, DetailedModel, Tag, Square, Junction, Vista };
    Kind kind = Kind::Height;
    std::uint16_t tag = 0;  ///< Tag: index into SalienceWeights::tags
    float points_m = 0.0f;  ///< what it adds to the score
    float measure = 0.0f;   ///< Height: metres; Size: footprint m2; Vista: street length m
};

struct BuildingSalience {
    double score = 0.0;  ///< the sum of the contributions
    std::vector<SalienceContribution> contributions;  ///< largest first (ties in Kind order)
};

/// The salience of every building (index = building index).
std::vector<BuildingSalience> computeSalience(const CityModel& city, const SalienceWeights& weights);

/// The scores alone, as GeneralizationOptions::salience takes them.
std::vector<double> scoresOf(const std::vector<BuildingSalience>& salience);

/// The leading reasons, largest first, at most maxReasons: "wikidata", "place_of_worship",
/// "height 75 m", "footprint 2400 m2", "on a square", "at a major junction", "vista 850 m".
std::vector<std::string> reasonsOf(const BuildingSalience& salience, const Building& building,
                                   const SalienceWeights& weights, std::size_t maxReasons = 3);

/// Whether any contribution is semantic (a tag other than a roof shape, or a name).
bool hasSemanticReason(const BuildingSalience& salience, const SalienceWeights& weights);

}  // namespace cw::generalization
