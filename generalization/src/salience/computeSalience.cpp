// The salience score of every building: visual, semantic and structural parts summed (see
// salience.h), each kept as a contribution so that reports can say why.

#include <cw/generalization/polygon.h>
#include <cw/generalization/salience.h>

#include "salience/structuralSalience.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <unordered_map>

namespace cw::generalization {

namespace {

using Kind = SalienceContribution::Kind;

// The weights by tag key, and each weight's group as a number.
struct TagTable {
    std::unordered_map<std::string, std::vector<std::uint16_t>> byKey;
    std::vector<std::uint32_t> groupOf;
    std::uint32_t groups = 0;

    explicit TagTable(const SalienceWeights& weights) {
        std::map<std::string, std::uint32_t> groupIds;
        for (std::size_t i = 0; i < weights.tags.size(); ++i) {
            const TagWeight& tag = weights.tags[i];
            byKey[tag.key].push_back(static_cast<std::uint16_t>(i));
            groupOf.push_back(groupIds.emplace(tag.group, static_cast<std::uint32_t>(groupIds.size())).first->second);
        }
        groups = static_cast<std::uint32_t>(groupIds.size());
    }
};

// The tag contributions of one building: per group the largest matching weight (the first of equals).
void addTags(const Building& building, const SalienceWeights& weights, const TagTable& table,
             std::vector<SalienceContribution>& out) {
    std::vector<std::int32_t> bestOfGroup(table.groups, -1);
    const auto consider = [&](const std::string& key, const std::string& value) {
        const auto found = table.byKey.find(key);
        if (found == table.byKey.end()) return;
        for (std::uint16_t i : found->second) {
            const TagWeight& tag = weights.tags[i];
            if (tag.value != "*" && tag.value != value) continue;
            std::int32_t& best = bestOfGroup[table.groupOf[i]];
            if (best < 0 || weights.tags[static_cast<std::size_t>(best)].weight_m < tag.weight_m) best = i;
        }
    };
    for (const Tag& tag : building.tags) consider(tag.key, tag.value);
    if (!building.name.empty()) consider("name", building.name);
    for (std::int32_t best : bestOfGroup) {
        if (best < 0 || !(weights.tags[static_cast<std::size_t>(best)].weight_m > 0.0)) continue;
        out.push_back({Kind::Tag, static_cast<std::uint16_t>(best),
                       static_cast<float>(weights.tags[static_cast<std::size_t>(best)].weight_m), 0.0f});
    }
}

void addVisual(const Building& building, const SalienceWeights& weights, std::vector<SalienceContribution>& out) {
    const double h = std::max(0.0, building.height_m);
    const double confidence = heightConfidence(building.heightSource);
    if (weights.height > 0.0 && h > 0.0)
        out.push_back({Kind::Height, 0, static_cast<float>(weights.height * confidence * h), static_cast<float>(h)});
    if (weights.size > 0.0 && confidence < 1.0) {
        const double footprint_m2 = area_m2(building.footprint);
        const double size_m = std::sqrt(h * std::cbrt(footprint_m2 * h));
        if (size_m > 0.0)
            out.push_back({Kind::Size, 0, static_cast<float>(weights.size * (1.0 - confidence) * size_m), static_cast<float>(footprint_m2)});
    }
    if (weights.detailedModel_m > 0.0 && (building.cadModel >= 0 || building.detailedModel))
        out.push_back({Kind::DetailedModel, 0, static_cast<float>(weights.detailedModel_m), 0.0f});
}

std::string formatted(const char* format, double value) {
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

}  // namespace

std::vector<BuildingSalience> computeSalience(const CityModel& city, const SalienceWeights& weights) {
    std::vector<BuildingSalience> salience(city.buildings.size());
    if (weights.criterion == SalienceWeights::Criterion::Height) {
        // The paper's criterion exactly: the score is the height, with nothing added or scaled.
        for (std::size_t b = 0; b < city.buildings.size(); ++b) {
            const double h = city.buildings[b].height_m;
            salience[b].score = h;
            salience[b].contributions.push_back({Kind::Height, 0, static_cast<float>(h), static_cast<float>(h)});
        }
        return salience;
    }
    const TagTable table(weights);
    const salience::StructuralSalience structure = salience::structuralSalience(city, weights);
    for (std::size_t b = 0; b < city.buildings.size(); ++b) {
        const Building& building = city.buildings[b];
        std::vector<SalienceContribution>& parts = salience[b].contributions;
        addVisual(building, weights, parts);
        addTags(building, weights, table, parts);
        double base_m = 0.0;  // what the structural fractions multiply
        for (const SalienceContribution& part : parts) base_m += part.points_m;
        const auto add = [&](Kind kind, double fraction, double measure) {
            if (fraction > 0.0) parts.push_back({kind, 0, static_cast<float>(fraction * base_m), static_cast<float>(measure)});
        };
        if (structure.onSquare[b]) add(Kind::Square, weights.square, 0.0);
        if (structure.atMajorJunction[b]) add(Kind::Junction, weights.junction, 0.0);
        if (const double run_m = structure.vistaLength_m[b]; run_m > 0.0)
            add(Kind::Vista, weights.vista * std::min(1.0, run_m / weights.vistaFullLength_m), run_m);
        std::stable_sort(parts.begin(), parts.end(), [](const SalienceContribution& x, const SalienceContribution& y) {
            return x.points_m > y.points_m;
        });
        double score = 0.0;
        for (const SalienceContribution& part : parts) score += part.points_m;
        salience[b].score = score;
    }
    return salience;
}

std::vector<double> scoresOf(const std::vector<BuildingSalience>& salience) {
    std::vector<double> scores(salience.size());
    for (std::size_t b = 0; b < salience.size(); ++b) scores[b] = salience[b].score;
    return scores;
}

std::vector<std::string> reasonsOf(const BuildingSalience& salience, const Building& building,
                                   const SalienceWeights& weights, std::size_t maxReasons) {
    std::vector<std::string> reasons;
    for (const SalienceContribution& part : salience.contributions) {
        if (reasons.size() >= maxReasons) break;
        switch (part.kind) {
        case Kind::Height:
            reasons.push_back(formatted("height %.0f m", part.measure) +
                              (building.heightSource == HeightSource::Levels ? " (levels)"
                               : building.heightSource == HeightSource::Rule ? " (rule)"
                                                                             : ""));
            break;
        case Kind::Size: reasons.push_back(formatted("footprint %.0f m2", part.measure)); break;
        case Kind::DetailedModel: reasons.push_back(building.cadModel >= 0 ? "CAD model" : "detailed model"); break;
        case Kind::Tag: {
            const TagWeight& tag = weights.tags.at(part.tag);
            if (!tag.reason.empty()) {
                reasons.push_back(tag.reason);
            } else if (tag.key == "name") {
                reasons.push_back("name");
            } else if (tag.value != "*") {
                reasons.push_back(tag.value);
            } else {
                const auto found = std::find_if(building.tags.begin(), building.tags.end(), [&](const Tag& t) { return t.key == tag.key; });
                reasons.push_back(tag.key + "=" + (found != building.tags.end() ? found->value : building.name));
            }
            break;
        }
        case Kind::Square: reasons.push_back("on a square"); break;
        case Kind::Junction: reasons.push_back("at a major junction"); break;
        case Kind::Vista: reasons.push_back(formatted("vista %.0f m", part.measure)); break;
        }
    }
    return reasons;
}

bool hasSemanticReason(const BuildingSalience& salience, const SalienceWeights& weights) {
    return std::any_of(salience.contributions.begin(), salience.contributions.end(), [&](const SalienceContribution& part) {
        if (part.kind != Kind::Tag) return false;
        const TagWeight& tag = weights.tags.at(part.tag);
        return tag.key != "name" && tag.key != "roof:shape" && tag.key != "roofType";
    });
}

}  // namespace cw::generalization
