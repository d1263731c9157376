#pragma once
// A small hand-built city and its two-LOA generalization for the bake and export tests. Built by
// hand rather than by generalize() so these tests check the output code alone.
//
// Ids: buildings 0..5; LOA1 cells 6, 7, blocks 8, 9, 10, road 11, water 12;
// LOA2 cell 13, block 14, road 15, water 16. Landmarks: building 4 (both LOAs, dynamic, hierarchy
// level 1) and building 5 (LOA1 only, CAD model 0, level 0), absorbed into block 14 at LOA2.

#include <cw/generalization/generalize.h>

namespace cw::generalization::test {

inline Ring rectangle(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}
inline Ring reversed(Ring ring) { return Ring(ring.rbegin(), ring.rend()); }

inline CityModel outputTestCity() {
    CityModel city;
    city.frame.crs = "EPSG:32633";  // UTM 33N: the origin lies in Berlin
    city.frame.origin = {391000.0, 5820000.0};
    const auto addBuilding = [&](Ring footprint, double height_m, std::string name = {}) {
        Building building;
        building.sourceId = "test:" + std::to_string(city.buildings.size());
        building.name = std::move(name);
        building.footprint.outer = std::move(footprint);
        building.height_m = height_m;
        building.heightSource = HeightSource::Measured;
        city.buildings.push_back(std::move(building));
    };
    addBuilding(rectangle(-170, -70, -130, -30), 12);
    addBuilding(rectangle(-90, 40, -40, 110), 15);
    addBuilding(rectangle(30, -120, 90, -60), 9);
    addBuilding(rectangle(120, 20, 180, 120), 18);
    addBuilding(rectangle(60, 60, 90, 90), 80, "Tower \"Nord\"");
    addBuilding(rectangle(-60, -60, -40, -40), 40, "Hall");
    city.buildings[3].baseZ_m = 2.0;
    city.buildings[5].cadModel = 0;
    CadModel cad;
    cad.path = "/models/hall.glb";
    cad.building = 5;
    city.cadModels.push_back(cad);
    return city;
}

inline GeneralizedCity outputTestGeneralization() {
    GeneralizedCity result;
    result.hierarchy.levels = {{4, 5}, {4}};
    result.hierarchy.edges = {{{0, 1}}, {}};
    DynamicLandmark dynamic;
    dynamic.building = 4;
    dynamic.id = 4;
    dynamic.centre = {75, 75};
    dynamic.height_m = 80;
    dynamic.radius_m = 21.2;
    dynamic.dStart_m = 2500;
    dynamic.dEnd_m = 4000;
    dynamic.topLevel = 1;
    result.dynamicLandmarks.push_back(dynamic);

    Loa loa1;
    loa1.level = 1;
    loa1.minRoadWeight = 1;
    Cell west{6, 13, {rectangle(-200, -150, -5, 150), {}}, {3, 6400, 12.0, 4.0}};
    Cell east{7, 13, {rectangle(5, -150, 200, 150), {}}, {3, 9600, 11.0, 16.0}};
    loa1.cells = {west, east};
    Block withHole{8, 14, 6, {rectangle(-180, -90, -20, 130), {reversed(rectangle(-120, -20, -100, 0))}}, 13.5, 0.4, 2};
    Block lShape{9, 14, 7, {{{20, -130}, {100, -130}, {100, -50}, {60, -50}, {60, 0}, {20, 0}}, {}}, 9.0, 0.6, 1};
    Block small{10, 14, 7, {rectangle(110, 10, 190, 130), {}}, 18.0, 0.6, 1};
    loa1.blocks = {withHole, lShape, small};
    loa1.landmarks = {4, 5};
    loa1.buildingGeneralizesTo = {8, 8, 9, 10, 4, 5};
    loa1.roads = {Area{11, FeatureKind::Road, {rectangle(-5, -150, 5, 150), {}}, 3}};
    loa1.water = {Area{12, FeatureKind::Water,
                       {rectangle(-195, -145, -100, -100), {reversed(rectangle(-160, -135, -140, -115))}}, 0}};
    loa1.streets = 1;

    Loa loa2;
    loa2.level = 2;
    loa2.minRoadWeight = 2;
    loa2.cells = {Cell{13, kNoFeature, {rectangle(-200, -150, 200, 150), {}}, {6, 16000, 11.5, 9.0}}};
    loa2.blocks = {Block{14, kNoFeature, 13, {rectangle(-180, -130, 190, 130), {reversed(rectangle(60, 60, 90, 90))}},
                         12.0, 0.3, 5}};
    loa2.landmarks = {4};
    loa2.buildingGeneralizesTo = {14, 14, 14, 14, 4, 14};
    loa2.roads = {Area{15, FeatureKind::Road, {rectangle(-200, -3, 200, 3), {}}, 5}};
    loa2.water = {Area{16, FeatureKind::Water, {rectangle(-195, -145, -100, -100), {}}, 0}};

    result.loas = {loa1, loa2};
    result.nextFeatureId = 17;
    return result;
}

}  // namespace cw::generalization::test
