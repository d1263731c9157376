#include <cw/generalization/import.h>
#include <cw/generalization/terrain.h>

#include "TestData.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

namespace cw::generalization {
namespace {

// The synthetic city lives in UTM 32N around (500000, 4800000); the DEM covers +-300 m at 5 m.
const Point2 kOrigin(500000.0, 4800000.0);
constexpr double kHalfExtent_m = 300.0;
constexpr double kPixel_m = 5.0;

double plane(Point2 p) { return 100.0 + 0.05 * p.x + 0.02 * p.y; }
double hill(Point2 p) {
    const Point2 d = p - Point2(100.0, 100.0);
    return 15.0 * std::exp(-glm::dot(d, d) / (2.0 * 40.0 * 40.0));
}

// A Float32 GeoTIFF of height(city point) in EPSG:32632 written with GDAL.
template <class Height>
std::filesystem::path writeDem(const std::filesystem::path& path, Height height, Point2 centre = Point2(0.0)) {
    GDALAllRegister();
    GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
    const int size = static_cast<int>(2.0 * kHalfExtent_m / kPixel_m);
    GDALDataset* dataset = driver->Create(path.c_str(), size, size, 1, GDT_Float32, nullptr);
    double geo[6]{kOrigin.x + centre.x - kHalfExtent_m, kPixel_m, 0.0, kOrigin.y + centre.y + kHalfExtent_m, 0.0, -kPixel_m};
    dataset->SetGeoTransform(geo);
    OGRSpatialReference srs;
    srs.importFromEPSG(32632);
    dataset->SetSpatialRef(&srs);
    std::vector<float> cells(static_cast<std::size_t>(size) * size);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const Point2 city(geo[0] + (x + 0.5) * kPixel_m - kOrigin.x, geo[3] - (y + 0.5) * kPixel_m - kOrigin.y);
            cells[static_cast<std::size_t>(y * size + x)] = static_cast<float>(height(city));
        }
    }
    EXPECT_EQ(dataset->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, size, size, cells.data(), size, size, GDT_Float32, 0, 0, nullptr), CE_None);
    GDALClose(dataset);
    return path;
}

Building box(double x0, double y0, double x1, double y1, double height_m, std::string id) {
    Building building;
    building.sourceId = std::move(id);
    building.footprint.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    building.height_m = height_m;
    return building;
}

// Two buildings sharing a wall, one on the hill, one across the street.
CityModel testCity() {
    CityModel city;
    city.frame.crs = "EPSG:32632";
    city.frame.origin = kOrigin;
    city.buildings.push_back(box(-110, -110, -90, -90, 10.0, "a"));
    city.buildings.push_back(box(-90, -110, -70, -90, 20.0, "b"));
    city.buildings.push_back(box(90, 90, 110, 110, 15.0, "hill"));
    city.buildings.push_back(box(-20, -3, 20, 10, 8.0, "across"));
    city.roads.push_back(Road{"r", "Main", {{-200.0, 0.0}, {200.0, 0.0}}, 3});
    return city;
}

std::optional<std::size_t> triangleAt(const TerrainMesh& terrain, Point2 p) {
    for (std::size_t t = 0; t < terrain.triangles.size(); ++t) {
        const auto& tri = terrain.triangles[t];
        const auto side = [&](int i, int j) {
            const glm::dvec3 a = terrain.vertices[tri[i]], b = terrain.vertices[tri[j]];
            return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        };
        if (side(0, 1) >= 0 && side(1, 2) >= 0 && side(2, 0) >= 0) return t;
    }
    return std::nullopt;
}

std::filesystem::path hillDem(const std::string& name) {
    return writeDem(cw::test::scratchDirectory(name) / "dem.tif", [](Point2 p) { return plane(p) + hill(p); });
}

TEST(Terrain, HeightsMatchTheDem) {
    CityModel city = testCity();
    const TerrainStats stats = buildTerrain(city, hillDem("TerrainHeights"), {});
    ASSERT_FALSE(city.terrain.empty());
    EXPECT_EQ(city.terrain.classes.size(), city.terrain.triangles.size());
    for (const glm::dvec3& v : city.terrain.vertices) {
        ASSERT_NEAR(v.z, plane(Point2(v)) + hill(Point2(v)), 0.1) << v.x << ", " << v.y;
    }
    EXPECT_LE(stats.maxDeviation_m, 0.5);
    EXPECT_EQ(stats.triangles, city.terrain.triangles.size());
}

TEST(Terrain, FlatGroundNeedsNoDemPoints) {
    CityModel flat = testCity(), hilly = testCity();
    const auto planeDem = writeDem(cw::test::scratchDirectory("TerrainFlat") / "plane.tif", plane);
    const TerrainStats flatStats = buildTerrain(flat, planeDem, {});
    const TerrainStats hillStats = buildTerrain(hilly, hillDem("TerrainFlatHill"), {});
    EXPECT_EQ(flatStats.demPointsAdded, 0u);  // a tilted plane is exact with the constraint vertices alone
    EXPECT_GT(hillStats.demPointsAdded, 10u);
    EXPECT_LT(flatStats.triangles, hillStats.triangles);
}

TEST(Terrain, TrianglesAreClassified) {
    CityModel city = testCity();
    buildTerrain(city, hillDem("TerrainClasses"), {});
    const auto classAt = [&](Point2 p) {
        const auto t = triangleAt(city.terrain, p);
        EXPECT_TRUE(t.has_value());
        return t ? city.terrain.classes[*t] : GroundClass::Water;
    };
    EXPECT_EQ(classAt({-100.0, -100.0}), GroundClass::Building);
    EXPECT_EQ(classAt({0.0, 5.0}), GroundClass::Building);  // the building wins over the street under it
    EXPECT_EQ(classAt({150.0, 1.0}), GroundClass::Street);
    EXPECT_EQ(classAt({150.0, -150.0}), GroundClass::Open);
}

TEST(Terrain, BuildingsStandOnTheLowestTerrainPoint) {
    CityModel city = testCity();
    buildTerrain(city, hillDem("TerrainBases"), {});
    for (const Building& building : city.buildings) {
        double lowest = std::numeric_limits<double>::infinity();
        for (const glm::dvec3& v : city.terrain.vertices) {
            const Point2 p(v);
            const auto& r = building.footprint.outer;
            if (p.x >= r[0].x - 1e-9 && p.x <= r[2].x + 1e-9 && p.y >= r[0].y - 1e-9 && p.y <= r[2].y + 1e-9) lowest = std::min(lowest, v.z);
        }
        EXPECT_NEAR(building.baseZ_m, lowest, 1e-9) << building.sourceId;
        for (Point2 corner : building.footprint.outer) {
            EXPECT_LE(building.baseZ_m, plane(corner) + hill(corner) + 0.05) << building.sourceId;
        }
    }
    // The hill building's base is its downhill corner, well below its uphill one.
    EXPECT_LT(city.buildings[2].baseZ_m, plane({110.0, 110.0}) + hill({110.0, 110.0}) - 1.0);
}

TEST(Terrain, WatertightMeshPassesTheChecks) {
    CityModel city = testCity();
    buildTerrain(city, hillDem("TerrainWatertight"), {});
    const ClosedMesh mesh = buildWatertightMesh(city);
    EXPECT_EQ(mesh.buildingGroups, 3u);  // the two buildings that share a wall are one prism
    std::vector<bool> used(mesh.vertices.size(), false);  // the files carry the surface and nothing else
    for (const auto& triangle : mesh.triangles)
        for (const std::uint32_t v : triangle) used.at(v) = true;
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0) << "vertices no triangle uses";
    const MeshChecks checks = checkClosedMesh(mesh);
    EXPECT_TRUE(checks.polygonMesh);
    EXPECT_TRUE(checks.closed);
    EXPECT_FALSE(checks.selfIntersecting);
    EXPECT_TRUE(checks.outwardOriented);
    EXPECT_GT(checks.volume_m3, 484.0 * 484.0 * 10.0);  // at least the 10 m slab under the lowest point
}

std::string readAll(const std::filesystem::path& path) {
    std::ifstream stream(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(stream), {});
}

TEST(Terrain, WritersRoundTripTheCounts) {
    CityModel city = testCity();
    buildTerrain(city, hillDem("TerrainWriters"), {});
    const ClosedMesh mesh = buildWatertightMesh(city);
    const auto directory = cw::test::scratchDirectory("TerrainWritersOut");
    const std::size_t nv = mesh.vertices.size(), nf = mesh.triangles.size();

    writeClosedMesh(directory / "city.ply", mesh);
    const std::string ply = readAll(directory / "city.ply");
    EXPECT_EQ(ply.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
    EXPECT_NE(ply.find("element vertex " + std::to_string(nv) + "\n"), std::string::npos);
    EXPECT_NE(ply.find("element face " + std::to_string(nf) + "\n"), std::string::npos);
    const std::size_t body = ply.find("end_header\n") + 11;
    ASSERT_EQ(ply.size() - body, nv * 24 + nf * 13);
    double x = 0.0;
    std::memcpy(&x, ply.data() + body, sizeof x);
    EXPECT_EQ(x, mesh.vertices[0].x);

    writeClosedMesh(directory / "city.obj", mesh);
    std::istringstream obj(readAll(directory / "city.obj"));
    std::size_t vs = 0, fs = 0;
    for (std::string line; std::getline(obj, line);) vs += line.rfind("v ", 0) == 0, fs += line.rfind("f ", 0) == 0;
    EXPECT_EQ(vs, nv);
    EXPECT_EQ(fs, nf);

    writeClosedMesh(directory / "city.STL", mesh);
    const std::string stl = readAll(directory / "city.STL");
    ASSERT_EQ(stl.size(), 84 + 50 * nf);
    std::uint32_t count = 0;
    std::memcpy(&count, stl.data() + 80, sizeof count);
    EXPECT_EQ(count, nf);

    EXPECT_THROW(writeClosedMesh(directory / "city.xyz", mesh), std::runtime_error);
}

// An ESRI ASCII grid has no CRS: it is taken to be in the city's, with a warning; its void cells
// are filled from their neighbours, with a warning.
TEST(Terrain, AsciiGridWithVoidsIsReadInTheCityCrs) {
    GDALAllRegister();
    const int size = static_cast<int>(2.0 * kHalfExtent_m / kPixel_m);
    GDALDataset* memory = GetGDALDriverManager()->GetDriverByName("MEM")->Create("", size, size, 1, GDT_Float32, nullptr);
    double geo[6]{kOrigin.x - kHalfExtent_m, kPixel_m, 0.0, kOrigin.y + kHalfExtent_m, 0.0, -kPixel_m};
    memory->SetGeoTransform(geo);
    constexpr float kNoData = -9999.0f;
    std::vector<float> cells(static_cast<std::size_t>(size) * size);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const Point2 city(geo[0] + (x + 0.5) * kPixel_m - kOrigin.x, geo[3] - (y + 0.5) * kPixel_m - kOrigin.y);
            const bool hole = std::abs(city.x - 50.0) < 7.0 && std::abs(city.y + 50.0) < 7.0;  // 2 x 2 cells
            cells[static_cast<std::size_t>(y * size + x)] = hole ? kNoData : static_cast<float>(plane(city));
        }
    }
    GDALRasterBand* band = memory->GetRasterBand(1);
    band->SetNoDataValue(kNoData);
    ASSERT_EQ(band->RasterIO(GF_Write, 0, 0, size, size, cells.data(), size, size, GDT_Float32, 0, 0, nullptr), CE_None);
    const auto path = cw::test::scratchDirectory("TerrainAscii") / "dem.asc";
    GDALClose(GetGDALDriverManager()->GetDriverByName("AAIGrid")->CreateCopy(path.c_str(), memory, FALSE, nullptr, nullptr, nullptr));
    GDALClose(memory);

    CityModel city = testCity();
    const TerrainStats stats = buildTerrain(city, path, {});
    EXPECT_EQ(stats.filledVoidCells, 4u);
    const auto warned = [&](std::string_view reason) {
        return std::any_of(city.warnings.begin(), city.warnings.end(), [&](const Warning& w) { return w.reason.find(reason) != std::string::npos; });
    };
    EXPECT_TRUE(warned("without CRS"));
    EXPECT_TRUE(warned("void cells filled"));
    for (const glm::dvec3& v : city.terrain.vertices) ASSERT_NEAR(v.z, plane(Point2(v)), 0.5) << v.x << ", " << v.y;
}

TEST(Terrain, DemNotCoveringTheCityIsAnInputError) {
    CityModel city = testCity();
    city.buildings.push_back(box(900, 900, 920, 920, 5.0, "far"));
    const auto dem = hillDem("TerrainNotCovering");
    try {
        buildTerrain(city, dem, {});
        FAIL() << "expected InputError";
    } catch (const InputError& error) {
        EXPECT_NE(std::string(error.what()).find(dem.string()), std::string::npos) << error.what();
        EXPECT_NE(std::string(error.what()).find("does not cover"), std::string::npos) << error.what();
    }
}

TEST(Terrain, UnreadableDemIsAnInputError) {
    CityModel city = testCity();
    const auto bad = cw::test::scratchDirectory("TerrainUnreadable") / "dem.tif";
    std::ofstream(bad) << "not a raster\n";
    EXPECT_THROW(buildTerrain(city, bad, {}), InputError);
    EXPECT_THROW(buildTerrain(city, bad.parent_path() / "missing.tif", {}), InputError);
}

// Part of Monaco (a 1.2 km square around the centre) on the SRTM tile that covers it.
TEST(Terrain, MonacoOnSrtmIsWatertightAndGrounded) {
    CW_REQUIRE_TEST_DATA(osm, "osm/monaco.osm.pbf");
    CW_REQUIRE_TEST_DATA(hgt, "dem/N43E007.hgt");
    const std::string input = osm.string();
    CityModel city = importInputs(std::span(&input, 1), {});
    const auto inside = [](const std::vector<Point2>& points) {
        return std::all_of(points.begin(), points.end(), [](Point2 p) { return std::abs(p.x) < 600.0 && std::abs(p.y) < 600.0; });
    };
    std::erase_if(city.buildings, [&](const Building& b) { return !inside(b.footprint.outer); });
    std::erase_if(city.roads, [&](const Road& r) { return !inside(r.line); });
    std::erase_if(city.water, [&](const WaterArea& w) { return !inside(w.area.outer); });
    city.cadModels.clear();
    ASSERT_GT(city.buildings.size(), 500u);

    const auto start = std::chrono::steady_clock::now();
    const TerrainStats stats = buildTerrain(city, hgt, {});
    const ClosedMesh mesh = buildWatertightMesh(city);
    const MeshChecks checks = checkClosedMesh(mesh);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("Monaco crop: %zu buildings, terrain %zu vertices %zu triangles (%zu DEM points added, max deviation "
                "%.2f m, %.2f s); watertight %zu vertices %zu triangles, %zu groups; %.2f s in all\n",
                city.buildings.size(), stats.vertices, stats.triangles, stats.demPointsAdded, stats.maxDeviation_m,
                stats.seconds, mesh.vertices.size(), mesh.triangles.size(), mesh.buildingGroups, seconds);
    EXPECT_TRUE(checks.polygonMesh);
    EXPECT_TRUE(checks.closed);
    EXPECT_FALSE(checks.selfIntersecting);
    EXPECT_TRUE(checks.outwardOriented);
    EXPECT_GT(checks.volume_m3, 0.0);

    // Every building stands on the terrain: its base is at or below the ground at each of its corners.
    std::map<std::pair<double, double>, double> groundAt;
    for (const glm::dvec3& v : city.terrain.vertices) groundAt[{v.x, v.y}] = v.z;
    for (const Building& building : city.buildings) {
        for (Point2 corner : building.footprint.outer) {
            const auto found = groundAt.find({corner.x, corner.y});
            ASSERT_NE(found, groundAt.end()) << building.sourceId << ": a footprint corner is not a terrain vertex";
            ASSERT_LE(building.baseZ_m, found->second + 1e-9) << building.sourceId;
        }
    }
}

}  // namespace
}  // namespace cw::generalization
