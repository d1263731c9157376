#include <cw/generalization/export.h>

#include "ClipperConvert.h"
#include "CrsTransform.h"
#include "OutputFixture.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <cairo.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>
#include <unistd.h>

namespace cw::generalization {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class ExportTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_directory = fs::temp_directory_path() /
                      ("cw_export_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(m_directory);
        fs::create_directories(m_directory);
    }
    void TearDown() override { fs::remove_all(m_directory); }

    std::set<std::string> filesIn(const fs::path& directory) const {
        std::set<std::string> names;
        for (const auto& entry : fs::directory_iterator(directory)) names.insert(entry.path().filename().string());
        return names;
    }

    fs::path m_directory;
    CityModel m_city = test::outputTestCity();
    GeneralizedCity m_generalized = test::outputTestGeneralization();
};

std::string readText(const fs::path& path) {
    std::ifstream stream(path, std::ios::binary);
    std::ostringstream text;
    text << stream.rdbuf();
    return text.str();
}

double signedArea(const json& ring) {
    double twice = 0.0;
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
        const double x0 = ring[i][0], y0 = ring[i][1], x1 = ring[i + 1][0], y1 = ring[i + 1][1];
        twice += x0 * y1 - x1 * y0;
    }
    return 0.5 * twice;
}

std::map<std::string, int> kindCounts(const json& collection) {
    std::map<std::string, int> counts;
    for (const json& feature : collection["features"]) ++counts[feature["properties"]["kind"].get<std::string>()];
    return counts;
}

const json* featureWithId(const json& collection, FeatureId id) {
    for (const json& feature : collection["features"]) {
        if (feature["properties"]["id"] == id) return &feature;
    }
    return nullptr;
}

TEST_F(ExportTest, GeoJsonIsRfc7946InWgs84) {
    const fs::path directory = m_directory / "new" / "geojson";  // created by the writer
    writeGeoJson(directory, m_city, m_generalized);
    ASSERT_TRUE(fs::exists(directory / "loa1.geojson"));
    ASSERT_TRUE(fs::exists(directory / "loa2.geojson"));
    EXPECT_EQ(filesIn(directory), (std::set<std::string>{"loa1.geojson", "loa2.geojson"}));

    const json loa1 = json::parse(readText(directory / "loa1.geojson"));
    const json loa2 = json::parse(readText(directory / "loa2.geojson"));
    for (const json* collection : {&loa1, &loa2}) {
        EXPECT_EQ((*collection)["type"], "FeatureCollection");
        EXPECT_FALSE(collection->contains("crs"));  // RFC 7946 removed it
        for (const json& feature : (*collection)["features"]) {
            EXPECT_EQ(feature["type"], "Feature");
            const json& properties = feature["properties"];
            for (const char* key : {"kind", "id", "generalizes_to", "height"}) {
                EXPECT_TRUE(properties.contains(key)) << key;
            }
            EXPECT_EQ(feature["id"], properties["id"]);
            const json& geometry = feature["geometry"];
            ASSERT_EQ(geometry["type"], "Polygon");
            const json& rings = geometry["coordinates"];
            ASSERT_GE(rings.size(), 1u);
            for (std::size_t r = 0; r < rings.size(); ++r) {
                const json& ring = rings[r];
                ASSERT_GE(ring.size(), 4u);
                EXPECT_EQ(ring.front(), ring.back());  // closed
                // Right-hand rule: outer counter-clockwise, holes clockwise.
                if (r == 0) {
                    EXPECT_GT(signedArea(ring), 0.0);
                } else {
                    EXPECT_LT(signedArea(ring), 0.0);
                }
                for (const json& position : ring) {
                    ASSERT_EQ(position.size(), 2u);
                    EXPECT_NEAR(position[0].get<double>(), 13.4, 0.1);  // Berlin
                    EXPECT_NEAR(position[1].get<double>(), 52.5, 0.1);
                }
            }
        }
    }

    EXPECT_EQ(kindCounts(loa1),
              (std::map<std::string, int>{{"block", 3}, {"cell", 2}, {"landmark", 2}, {"road", 1}, {"water", 1}}));
    EXPECT_EQ(kindCounts(loa2),
              (std::map<std::string, int>{{"block", 1}, {"cell", 1}, {"landmark", 1}, {"road", 1}, {"water", 1}}));

    // Exactly PROJ's answer for a corner of cell 6, at 7 decimals.
    const CrsTransform toWgs84("EPSG:32633", "EPSG:4326");
    const Point2 corner = toWgs84.transform(Point2(-200.0, -150.0) + m_city.frame.origin);
    const json* cell = featureWithId(loa1, 6);
    ASSERT_NE(cell, nullptr);
    bool found = false;
    for (const json& position : (*cell)["geometry"]["coordinates"][0]) {
        found = found || (std::abs(position[0].get<double>() - corner.x) < 1e-7 &&
                          std::abs(position[1].get<double>() - corner.y) < 1e-7);
    }
    EXPECT_TRUE(found);
    EXPECT_TRUE(std::regex_search(readText(directory / "loa1.geojson"), std::regex(R"(\[13\.\d{7},52\.\d{7}\])")));

    const json& cellProperties = (*cell)["properties"];
    EXPECT_EQ(cellProperties["kind"], "cell");
    EXPECT_EQ(cellProperties["building_count"], 3);
    EXPECT_DOUBLE_EQ(cellProperties["footprint_area_m2"].get<double>(), 6400.0);
    EXPECT_DOUBLE_EQ(cellProperties["mean_height_m"].get<double>(), 12.0);
    EXPECT_DOUBLE_EQ(cellProperties["height_variance_m2"].get<double>(), 4.0);
    EXPECT_EQ(cellProperties["generalizes_to"], 13);
    EXPECT_TRUE(cellProperties["height"].is_null());

    const json& block = (*featureWithId(loa1, 8))["properties"];
    EXPECT_EQ(block["kind"], "block");
    EXPECT_DOUBLE_EQ(block["height"].get<double>(), 13.5);
    EXPECT_DOUBLE_EQ(block["coverage"].get<double>(), 0.4);
    EXPECT_EQ(block["building_count"], 2);
    EXPECT_EQ(block["cell"], 6);
    EXPECT_EQ((*featureWithId(loa1, 8))["geometry"]["coordinates"].size(), 2u);  // with its hole

    const json& tower = (*featureWithId(loa1, 4))["properties"];
    EXPECT_EQ(tower["kind"], "landmark");
    EXPECT_EQ(tower["name"], "Tower \"Nord\"");
    EXPECT_EQ(tower["hierarchy_level"], 1);
    EXPECT_EQ(tower["generalizes_to"], 4);  // still a landmark at LOA2
    EXPECT_DOUBLE_EQ(tower["height"].get<double>(), 80.0);
    EXPECT_EQ(tower["dynamic"], true);
    const json& hall = (*featureWithId(loa1, 5))["properties"];
    EXPECT_EQ(hall["hierarchy_level"], 0);
    EXPECT_EQ(hall["generalizes_to"], 14);  // absorbed by LOA2's block
    EXPECT_EQ(hall["dynamic"], false);

    const json& road = (*featureWithId(loa1, 11))["properties"];
    EXPECT_EQ(road["kind"], "road");
    EXPECT_EQ(road["weight"], 3);
    EXPECT_TRUE(road["height"].is_null());
    EXPECT_TRUE(road["generalizes_to"].is_null());
    const json& water = *featureWithId(loa1, 12);
    EXPECT_EQ(water["properties"]["kind"], "water");
    EXPECT_EQ(water["geometry"]["coordinates"].size(), 2u);

    // generalizes_to points from LOA1 into LOA2, and LOA2, the last, points nowhere.
    for (const json& feature : loa1["features"]) {
        const json& target = feature["properties"]["generalizes_to"];
        if (target.is_null()) continue;
        EXPECT_NE(featureWithId(loa2, target.get<FeatureId>()), nullptr) << feature["properties"]["id"];
    }
    for (const json& feature : loa2["features"]) EXPECT_TRUE(feature["properties"]["generalizes_to"].is_null());
}

TEST_F(ExportTest, GeoJsonOfALocalFrameKeepsMetres) {
    m_city.frame.crs = "LOCAL";
    m_city.frame.origin = {1000.0, 2000.0};  // means nothing without a CRS: not added
    writeGeoJson(m_directory, m_city, m_generalized);
    const json loa2 = json::parse(readText(m_directory / "loa2.geojson"));
    const json* cell = featureWithId(loa2, 13);
    ASSERT_NE(cell, nullptr);
    const json& ring = (*cell)["geometry"]["coordinates"][0];
    ASSERT_EQ(ring.size(), 5u);
    double lowX = 1e9, highY = -1e9;
    for (const json& position : ring) {
        lowX = std::min(lowX, position[0].get<double>());
        highY = std::max(highY, position[1].get<double>());
    }
    EXPECT_DOUBLE_EQ(lowX, -200.0);
    EXPECT_DOUBLE_EQ(highY, 150.0);
}

TEST_F(ExportTest, GeoJsonWithAnUnknownCrsThrowsNamingTheFile) {
    m_city.frame.crs = "EPSG:999999";
    try {
        writeGeoJson(m_directory, m_city, m_generalized);
        FAIL() << "no exception";
    } catch (const std::runtime_error& error) {
        EXPECT_NE(std::string(error.what()).find((m_directory / "loa1.geojson").string()), std::string::npos) << error.what();
    }
    EXPECT_TRUE(filesIn(m_directory).empty());
}

TEST_F(ExportTest, GlbLoadsBackWithLoaNodesAndSharedLandmarks) {
    const std::vector<FeatureMesh> meshes = bakeMeshes(m_city, m_generalized);
    const fs::path file = m_directory / "city.glb";
    writeGlb(file, meshes, m_generalized);
    EXPECT_EQ(filesIn(m_directory), (std::set<std::string>{"city.glb"}));
    const std::string bytes = readText(file);
    ASSERT_GE(bytes.size(), 12u);
    EXPECT_EQ(bytes.substr(0, 4), "glTF");

    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string error, warning;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, file.string())) << error;
    EXPECT_TRUE(error.empty()) << error;
    ASSERT_EQ(model.scenes.size(), 1u);
    ASSERT_EQ(model.scenes[0].nodes.size(), 2u);
    const tinygltf::Node& loa1 = model.nodes[static_cast<std::size_t>(model.scenes[0].nodes[0])];
    const tinygltf::Node& loa2 = model.nodes[static_cast<std::size_t>(model.scenes[0].nodes[1])];
    EXPECT_EQ(loa1.name, "LOA1");
    EXPECT_EQ(loa2.name, "LOA2");
    EXPECT_EQ(loa1.children.size(), 7u);  // 2 landmarks, 3 blocks, road, water
    EXPECT_EQ(loa2.children.size(), 4u);  // 1 landmark, block, road, water
    EXPECT_EQ(model.meshes.size(), 10u);  // the LOA1+LOA2 landmark is one mesh
    EXPECT_EQ(model.materials.size(), 4u);

    const auto childNamed = [&](const tinygltf::Node& root, const std::string& name) -> const tinygltf::Node* {
        for (const int child : root.children) {
            if (model.nodes[static_cast<std::size_t>(child)].name == name) return &model.nodes[static_cast<std::size_t>(child)];
        }
        return nullptr;
    };
    const tinygltf::Node* tower1 = childNamed(loa1, "landmark 4");
    const tinygltf::Node* tower2 = childNamed(loa2, "landmark 4");
    ASSERT_TRUE(tower1 && tower2);
    EXPECT_EQ(tower1->mesh, tower2->mesh);
    EXPECT_EQ(tower1->extras.Get("id").GetNumberAsInt(), 4);
    EXPECT_EQ(tower1->extras.Get("kind").Get<std::string>(), "landmark");
    ASSERT_NE(childNamed(loa1, "block 8"), nullptr);
    EXPECT_EQ(childNamed(loa1, "block 8")->extras.Get("kind").Get<std::string>(), "block");
    EXPECT_EQ(childNamed(loa2, "block 8"), nullptr);
    EXPECT_NE(childNamed(loa2, "water 16"), nullptr);

    // POSITION min/max are the data's, and glTF is y-up: the tower's top (city z 80) is y 80.
    const tinygltf::Buffer& buffer = model.buffers.at(0);
    for (const tinygltf::Mesh& mesh : model.meshes) {
        ASSERT_EQ(mesh.primitives.size(), 1u);
        const tinygltf::Primitive& primitive = mesh.primitives[0];
        ASSERT_TRUE(primitive.attributes.count("POSITION") && primitive.attributes.count("NORMAL"));
        const tinygltf::Accessor& accessor = model.accessors[static_cast<std::size_t>(primitive.attributes.at("POSITION"))];
        const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(accessor.bufferView)];
        ASSERT_EQ(accessor.minValues.size(), 3u);
        std::vector<double> low(3, 1e30), high(3, -1e30);
        for (std::size_t v = 0; v < accessor.count; ++v) {
            float xyz[3];
            std::memcpy(xyz, buffer.data.data() + view.byteOffset + accessor.byteOffset + 12 * v, sizeof xyz);
            for (int c = 0; c < 3; ++c) low[c] = std::min(low[c], double(xyz[c])), high[c] = std::max(high[c], double(xyz[c]));
        }
        EXPECT_EQ(low, accessor.minValues) << mesh.name;
        EXPECT_EQ(high, accessor.maxValues) << mesh.name;
        const tinygltf::Accessor& indices = model.accessors[static_cast<std::size_t>(primitive.indices)];
        EXPECT_EQ(indices.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
        EXPECT_EQ(indices.count % 3, 0u);
        if (mesh.name == "landmark 4") {
            EXPECT_DOUBLE_EQ(high[1], 80.0);
            EXPECT_DOUBLE_EQ(low[1], 0.0);
            EXPECT_DOUBLE_EQ(low[2], -90.0);  // city y 60..90 -> glTF z -90..-60
            EXPECT_DOUBLE_EQ(high[2], -60.0);
        }
    }
}

struct SurfaceDeleter {
    void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};

TEST_F(ExportTest, PreviewPngsHaveTheSizeAndShowTheCity) {
    writePreviewPngs(m_directory, m_city, m_generalized, 400);
    EXPECT_EQ(filesIn(m_directory), (std::set<std::string>{"loa1.png", "loa2.png"}));
    for (const char* name : {"loa1.png", "loa2.png"}) {
        const std::string bytes = readText(m_directory / name);
        ASSERT_GE(bytes.size(), 8u);
        EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));

        std::unique_ptr<cairo_surface_t, SurfaceDeleter> image(
            cairo_image_surface_create_from_png((m_directory / name).c_str()));
        ASSERT_EQ(cairo_surface_status(image.get()), CAIRO_STATUS_SUCCESS);
        const int width = cairo_image_surface_get_width(image.get());
        const int height = cairo_image_surface_get_height(image.get());
        EXPECT_EQ(width, 400);  // the data is 400 m wide and 300 m high: landscape, plus caption bands
        EXPECT_GT(height, 300);
        EXPECT_LT(height, 400);

        const unsigned char* data = cairo_image_surface_get_data(image.get());
        const int stride = cairo_image_surface_get_stride(image.get());
        const auto pixel = [&](int x, int y) {
            std::uint32_t value;
            std::memcpy(&value, data + y * stride + 4 * x, 4);
            return value & 0xffffffu;
        };
        const std::uint32_t background = pixel(1, 1);
        int different = 0, orange = 0;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                const std::uint32_t p = pixel(x, y);
                if (p != background) ++different;
                const int r = int(p >> 16), g = int((p >> 8) & 0xff), b = int(p & 0xff);
                if (r > 200 && g > 100 && b < 120) ++orange;  // a landmark
            }
        }
        EXPECT_GT(different, width * height / 4) << name;
        EXPECT_GT(orange, 50) << name;
    }
}

TEST_F(ExportTest, PreviewPngRejectsATinyWidth) {
    EXPECT_THROW(writePreviewPngs(m_directory, m_city, m_generalized, 3), std::runtime_error);
    EXPECT_TRUE(filesIn(m_directory).empty());
}

TEST_F(ExportTest, WritersUnderARegularFileThrowNamingThePathAndLeaveNothing) {
    const fs::path blocker = m_directory / "blocker";
    std::ofstream(blocker) << "not a directory";
    const std::vector<FeatureMesh> meshes = bakeMeshes(m_city, m_generalized);
    const auto expectFailure = [&](const std::function<void()>& write, const fs::path& named) {
        try {
            write();
            ADD_FAILURE() << "no exception for " << named;
        } catch (const std::runtime_error& error) {
            EXPECT_NE(std::string(error.what()).find(named.string()), std::string::npos) << error.what();
        }
    };
    expectFailure([&] { writeGeoJson(blocker / "out", m_city, m_generalized); }, blocker / "out" / "loa1.geojson");
    expectFailure([&] { writeGlb(blocker / "city.glb", meshes, m_generalized); }, blocker / "city.glb");
    expectFailure([&] { writePreviewPngs(blocker / "out", m_city, m_generalized); }, blocker / "out" / "loa1.png");
    EXPECT_EQ(filesIn(m_directory), (std::set<std::string>{"blocker"}));
    EXPECT_EQ(readText(blocker), "not a directory");
}

TEST_F(ExportTest, RewritingReplacesFilesAndLeavesNoTemporaries) {
    const std::vector<FeatureMesh> meshes = bakeMeshes(m_city, m_generalized);
    writeGlb(m_directory / "city.glb", meshes, m_generalized);
    writeGeoJson(m_directory, m_city, m_generalized);
    const std::string before = readText(m_directory / "loa2.geojson");
    m_generalized.loas[1].water.clear();
    writeGeoJson(m_directory, m_city, m_generalized);
    writeGlb(m_directory / "city.glb", {}, m_generalized);
    const std::string after = readText(m_directory / "loa2.geojson");
    EXPECT_NE(before, after);
    EXPECT_EQ(after.find("\"water\""), std::string::npos);
    EXPECT_NO_THROW(json::parse(after));
    EXPECT_EQ(filesIn(m_directory), (std::set<std::string>{"city.glb", "loa1.geojson", "loa2.geojson"}));

    // An empty mesh list is still a valid file with the LOA nodes.
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string error, warning;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, (m_directory / "city.glb").string())) << error;
    EXPECT_EQ(model.nodes.size(), 2u);
    EXPECT_TRUE(model.meshes.empty());
}

}  // namespace
}  // namespace cw::generalization
