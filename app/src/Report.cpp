#include "Report.h"

#include <cstdio>
#include <map>

namespace cw::app {

nlohmann::json makeReport(const PreprocessOptions& options, const PreprocessResult& result) {
    using nlohmann::json;
    const auto& city = result.city;
    const auto& generalized = result.generalized;

    // Warnings from every stage, counted by reason, with the first ones listed in full.
    constexpr std::size_t kListedWarnings = 200;
    std::map<std::string, std::size_t> byReason;
    json listed = json::array();
    for (const auto* warnings : {&city.warnings, &generalized.warnings}) {
        for (const auto& warning : *warnings) {
            ++byReason[warning.reason];
            if (listed.size() < kListedWarnings) {
                listed.push_back({{"source", warning.source}, {"feature", warning.feature}, {"reason", warning.reason}});
            }
        }
    }
    std::size_t warningCount = city.warnings.size() + generalized.warnings.size();

    json loas = json::array();
    for (const auto& loa : generalized.loas) {
        loas.push_back({
            {"level", loa.level},
            {"min_road_weight", loa.minRoadWeight},
            {"streets", loa.streets},
            {"cells", loa.cells.size()},
            {"blocks", loa.blocks.size()},
            {"landmarks", loa.landmarks.size()},
            {"slivers_removed", loa.slivers},
            {"shrunk_cells", loa.shrunkCells},
            {"reused_cells", loa.reusedCells},
            {"coverage", loa.coverage},
            {"seconds",
             {{"arrangement", loa.seconds.arrangement_s},
              {"point_in_polygon", loa.seconds.pointInPolygon_s},
              {"buffering", loa.seconds.buffering_s},
              {"boolean_ops", loa.seconds.booleanOps_s},
              {"total", loa.seconds.total_s}}},
        });
    }
    json hierarchy = json::array();
    for (const auto& level : generalized.hierarchy.levels) hierarchy.push_back(level.size());
    json spread = json::array();
    for (const auto& level : generalized.hierarchySpread)
        spread.push_back({{"landmarks", level.landmarks}, {"reduction", level.reduction}, {"clark_evans", level.clarkEvans}});
    std::map<std::string, std::size_t> heights;
    for (const auto& building : city.buildings) ++heights[generalization::toString(building.heightSource)];
    json dynamic = json::array();
    for (const auto& landmark : generalized.dynamicLandmarks) {
        const auto& building = city.buildings[landmark.building];
        const bool scored = landmark.building < result.salience.size();
        dynamic.push_back({{"id", landmark.id},
                           {"source_id", building.sourceId},
                           {"name", building.name},
                           {"salience", scored ? result.salience[landmark.building].score : building.height_m},
                           {"reasons", scored ? generalization::reasonsOf(result.salience[landmark.building], building,
                                                                          result.salienceWeights)
                                              : std::vector<std::string>{}},
                           {"height_source", generalization::toString(building.heightSource)},
                           {"x", landmark.centre.x},
                           {"y", landmark.centre.y},
                           {"height", landmark.height_m},
                           {"d_start", landmark.dStart_m},
                           {"d_end", landmark.dEnd_m},
                           {"top_level", landmark.topLevel}});
    }
    json perStyle = json::object();
    for (const auto& [style, buildings] : result.materials.perStyle) perStyle[style] = buildings;
    return {
        {"inputs", options.inputs},
        {"output", options.output.string()},
        {"crs", city.frame.crs},
        {"origin", {city.frame.origin.x, city.frame.origin.y}},
        {"buildings", city.buildings.size()},
        {"roads", city.roads.size()},
        {"water_areas", city.water.size()},
        {"cad_models", city.cadModels.size()},
        {"warnings", {{"count", warningCount}, {"by_reason", byReason}, {"items", listed}}},
        {"loas", loas},
        {"heights", heights},
        {"salience", result.salienceWeights.source},
        {"hierarchy", hierarchy},
        {"hierarchy_spread", spread},
        {"dynamic_landmarks", dynamic},
        {"materials",
         {{"count", result.materials.count}, {"texture_layers", result.materials.textureLayers}, {"per_style", perStyle}}},
        {"scene_bytes", result.sceneBytes},
        {"stage_seconds",
         {{"import", result.seconds.import},
          {"salience", result.seconds.salience},
          {"generalize", result.seconds.generalize},
          {"bake", result.seconds.bake},
          {"write", result.seconds.write},
          {"exports", result.seconds.exports}}},
        {"seconds_total", result.seconds.total},
        {"peak_rss_mb", peakRss_mb()},
    };
}

std::string summaryTable(const PreprocessResult& result) {
    std::string table;
    char line[256];
    std::snprintf(line, sizeof line, "%zu buildings, %zu roads, %zu water areas, %zu CAD models, %zu warnings\n",
                  result.city.buildings.size(), result.city.roads.size(), result.city.water.size(),
                  result.city.cadModels.size(), result.city.warnings.size() + result.generalized.warnings.size());
    table += line;
    table += "LOA  streets   cells  blocks  landmarks  slivers  coverage  seconds\n";
    for (const auto& loa : result.generalized.loas) {
        std::snprintf(line, sizeof line, "%3d  %7zu  %6zu  %6zu  %9zu  %7zu  %8.2f  %7.3f\n", loa.level, loa.streets,
                      loa.cells.size(), loa.blocks.size(), loa.landmarks.size(), loa.slivers, loa.coverage,
                      loa.seconds.total_s);
        table += line;
    }
    std::snprintf(line, sizeof line,
                  "hierarchy levels %zu, dynamic landmarks %zu; import %.3f s, generalize %.3f s, bake %.3f s, "
                  "write %.3f s, exports %.3f s, total %.3f s, peak RSS %.0f MiB\n",
                  result.generalized.hierarchy.levels.size(), result.generalized.dynamicLandmarks.size(),
                  result.seconds.import, result.seconds.generalize, result.seconds.bake, result.seconds.write,
                  result.seconds.exports, result.seconds.total, peakRss_mb());
    table += line;
    return table;
}

}  // namespace cw::app
