// PROJECT.json: a valid file parses to what it says; every malformed one is one line naming the
// file and the entry.

#include <gtest/gtest.h>

#include <cw/core/Error.h>
#include <cw/photomodel/Project.h>
#include <cw/photomodel/ProjectWriter.h>

#include "SyntheticLandmark.h"

namespace cw::test {
namespace {

photomodel::Project parse(const std::string& text) {
    return photomodel::parseProject(text, "p.json", [](const std::filesystem::path& camera) {
        if (camera != "camera.json") throw Error(camera.string(), "cannot open the camera file");
        return syntheticCamera();
    });
}

const std::string kPhotos = R"("photos": [{"id": "p0", "image": "p0.jpg", "camera": "camera.json",
                                          "guess": {"position_m": [-30, -40, 2], "look_at_m": [0, 0, 8]}}])";
const std::string kBlocks = R"("blocks": [
    {"id": "body", "type": "box", "params": {"width_m": 20, "depth_m": 12, "height_m": 15}},
    {"id": "roof", "type": "wedge", "parent": "body", "params": {"width_m": 20, "depth_m": 12, "height_m": 5}},
    {"id": "spire", "type": "cylinder", "parent": "roof", "offset_m": [6, 0], "yaw_deg": 10, "params": {"radius_m": 1.5, "height_m": 12}}])";

std::string project(const std::string& edges, const std::string& extra = R"("equal": [["roof.width_m", "body.width_m"]], "fixed": {"body.width_m": 20.0})") {
    return "{" + kPhotos + ", " + kBlocks + ", " + extra + ", \"edges\": [" + edges + "]}";
}

const std::string kEdge = R"({"photo": "p0", "block": "body", "edge": [0, 1], "segment_px": [512.3, 811.0, 990.8, 840.2]})";

TEST(PhotomodelProjectFile, TheIssuesExampleParses) {
    const photomodel::Project p = parse(project(kEdge + R"(, {"photo": "p0", "block": "spire", "edge": "silhouette-left", "segment_px": [1, 2, 3, 40]})"));
    ASSERT_EQ(p.blocks.size(), 3u);
    EXPECT_EQ(p.blocks[2].parent, 1);
    EXPECT_EQ(p.blocks[2].offset_m, glm::dvec2(6, 0));
    EXPECT_EQ(p.blocks[2].yaw_deg, 10.0);
    EXPECT_EQ(p.blocks[1].params, (std::vector<double>{20, 12, 5}));
    ASSERT_TRUE(p.photos[0].guess);
    EXPECT_EQ(p.photos[0].guess->look_at_m, glm::dvec3(0, 0, 8));
    EXPECT_EQ(p.photos[0].intrinsics.fx, 2200.0);
    ASSERT_EQ(p.equal.size(), 1u);
    EXPECT_EQ(p.equal[0][0], (photomodel::ParameterRef{1, 0}));
    ASSERT_EQ(p.fixed.size(), 1u);
    EXPECT_EQ(p.fixed[0].second, 20.0);
    ASSERT_EQ(p.edges.size(), 2u);
    EXPECT_EQ(p.edges[0].vertices, (std::array<int, 2>{0, 1}));
    EXPECT_EQ(p.edges[1].kind, photomodel::EdgeKind::SilhouetteLeft);
    EXPECT_EQ(p.edges[1].block, 2);
}

TEST(PhotomodelProjectFile, AWrittenProjectReadsBackAsItWas) {
    const SyntheticScene scene = hipWithSpire();
    const photomodel::Project start = perturbedStart(scene, 7);
    const photomodel::Project back = parse(photomodel::projectJson(start));
    ASSERT_EQ(back.blocks.size(), start.blocks.size());
    for (std::size_t b = 0; b < back.blocks.size(); ++b) {
        EXPECT_EQ(back.blocks[b].params, start.blocks[b].params);
        EXPECT_EQ(back.blocks[b].parent, start.blocks[b].parent);
        EXPECT_EQ(back.blocks[b].offset_m, start.blocks[b].offset_m);
    }
    ASSERT_EQ(back.edges.size(), start.edges.size());
    for (std::size_t e = 0; e < back.edges.size(); ++e) {
        EXPECT_EQ(back.edges[e].kind, start.edges[e].kind);
        EXPECT_EQ(back.edges[e].segment_px, start.edges[e].segment_px);
        EXPECT_EQ(back.edges[e].photo, start.edges[e].photo);
    }
    EXPECT_EQ(back.equal, start.equal);
    EXPECT_EQ(back.photos[3].guess->look_at_m, start.photos[3].guess->look_at_m);
}

TEST(PhotomodelProjectFile, EveryMalformedFileIsOneLineNamingTheEntry) {
    const auto edge = [](const std::string& block, const std::string& which) {
        return R"({"photo": "p0", "block": ")" + block + R"(", "edge": )" + which + R"(, "segment_px": [0, 0, 100, 0]})";
    };
    const std::vector<std::pair<std::string, std::string>> cases{
        {"{", "p.json: not JSON"},
        {project(kEdge, R"("colour": 1)"), "p.json: unknown key 'colour'"},
        {project(kEdge + ", " + edge("roof", "[0, 7]")), "p.json: edges[1]: block 'roof' (wedge) has no vertex 7"},
        {project(kEdge + ", " + edge("body", "[3, 3]")), "p.json: edges[1]: edge [i, j] needs two different vertices"},
        {project(edge("spire", "[0, 1]")), "p.json: edges[0]: block 'spire' (cylinder) has no numbered vertices"},
        {project(edge("body", "\"silhouette-left\"")), "p.json: edges[0]: block 'body' (box) has no edge 'silhouette-left'"},
        {project(edge("spire", "\"rim-middle\"")), "p.json: edges[0]: unknown edge 'rim-middle'"},
        {project(edge("tower", "[0, 1]")), "p.json: edges[0]: block 'tower' is no block of the project"},
        {project(R"({"photo": "p9", "block": "body", "edge": [0, 1], "segment_px": [0, 0, 9, 9]})"), "p.json: edges[0]: photo 'p9' is no photo"},
        {project(R"({"photo": "p0", "block": "body", "edge": [0, 1], "segment_px": [0, 0, 9]})"), "p.json: edges[0]: segment_px: expected 4 numbers"},
        {project(R"({"photo": "p0", "block": "body", "edge": [0, 1], "segment_px": [0, 0, 1e999, 9]})"), "p.json: not JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'"},
        {project(R"({"photo": "p0", "block": "body", "edge": [0, 1], "segment_px": [5, 5, 5, 5]})"), "p.json: edges[0]: segment_px: the segment is shorter than 1 px"},
        {project(R"({"photo": "p0", "block": "body", "edge": [0, 1], "segment_px": [0, 0, 9, 9], "weight": 2})"), "p.json: edges[0]: unknown key 'weight'"},
        {project(kEdge, R"("fixed": {"body.length_m": 3})"), "p.json: fixed: body.length_m: block 'body' (box) has no parameter 'length_m'"},
        {project(kEdge, R"("fixed": {"body.width_m": -3})"), "p.json: fixed: body.width_m: must be positive"},
        {project(kEdge, R"("equal": [["roof.width_m", "tower.width_m"]])"), "p.json: equal[0]: 'tower.width_m' names no block"},
        {project(kEdge, R"("equal": [["roof.width_m"]])"), "p.json: equal[0]: expected [\"block.parameter\", \"block.parameter\"]"},
        {"{" + kPhotos + R"(, "blocks": [{"id": "a", "type": "dome", "params": {}}], "edges": []})", "p.json: blocks[0]: unknown block type 'dome'"},
        {"{" + kPhotos + R"(, "blocks": [{"id": "a", "type": "box", "params": {"width_m": 1, "depth_m": 1, "height_m": 1}},
            {"id": "b", "type": "box", "parent": "c", "params": {"width_m": 1, "depth_m": 1, "height_m": 1}},
            {"id": "c", "type": "box", "parent": "a", "params": {"width_m": 1, "depth_m": 1, "height_m": 1}}], "edges": []})",
         "p.json: blocks[1]: parent 'c' is no earlier block"},
        {"{" + kPhotos + R"(, "blocks": [{"id": "a", "type": "box", "params": {"width_m": 1, "depth_m": 1}}], "edges": []})", "p.json: blocks[0]: params: block 'a' (box) needs 'height_m'"},
        {"{" + kPhotos + R"(, "blocks": [{"id": "a", "type": "cone", "params": {"radius_m": 1, "height_m": 1, "width_m": 2}}], "edges": []})", "p.json: blocks[0]: params: block 'a' (cone) has no parameter 'width_m'"},
        {"{" + kPhotos + R"(, "blocks": [{"id": "a", "type": "hip", "params": {"width_m": 5, "depth_m": 8, "height_m": 1}}], "edges": []})", "p.json: blocks[0]: params: block 'a' (hip): a hip roof needs width_m >= depth_m"},
        {"{" + kPhotos + R"(, "blocks": [{"id": "a", "type": "cone", "params": {"radius_m": 1, "height_m": 1}}], "edges": [)" + edge("a", "\"rim-top\"") + "]}", "p.json: edges[0]: block 'a' (cone) has no rim-top"},
        {R"({"photos": [{"id": "p0", "image": "p0.jpg", "camera": "other.json"}], )" + kBlocks + R"(, "edges": []})", "p.json: photos[0]: camera: other.json: cannot open the camera file"},
        {R"({"photos": [{"id": "p0", "image": "p0.jpg", "camera": "camera.json", "guess": {"position_m": [0, 0, 0], "look_at_m": [0, 0, 9]}}], )" + kBlocks + R"(, "edges": []})", "p.json: photos[0]: guess: look_at_m must differ"},
        {R"({"photos": [{"id": "p0", "image": "p0.jpg", "camera": "camera.json", "lens": 1}], )" + kBlocks + R"(, "edges": []})", "p.json: photos[0]: unknown key 'lens'"},
        {R"({"photos": [{"id": "p0", "image": "p0.jpg", "camera": "camera.json"}, {"id": "p0", "image": "p1.jpg", "camera": "camera.json"}], )" + kBlocks + R"(, "edges": []})", "p.json: photos[1]: photo id 'p0' is used twice"},
        {"{" + kPhotos + ", " + kBlocks + "}", "p.json: missing key 'edges'"},
    };
    for (const auto& [text, expected] : cases) {
        try {
            parse(text);
            ADD_FAILURE() << "accepted, expected \"" << expected << "\": " << text;
        } catch (const Error& error) {
            const std::string message = error.what();
            EXPECT_NE(message.find(expected), std::string::npos) << "message: " << message << "\nexpected: " << expected;
            EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        }
    }
}

}  // namespace
}  // namespace cw::test
