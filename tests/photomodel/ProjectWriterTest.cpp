// PROJECT.json written back: it reads back as the same project, and an edit of the edges keeps
// every other entry as the file had it.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cw/core/Error.h>
#include <cw/photomodel/Project.h>
#include <cw/photomodel/ProjectWriter.h>

#include "SyntheticLandmark.h"

namespace cw::test {
namespace {

photomodel::Project parse(const std::string& text) {
    return photomodel::parseProject(text, "p.json", [](const std::filesystem::path&) { return syntheticCamera(); });
}

// Every field parseProject fills, compared exactly.
void expectSameProject(const photomodel::Project& a, const photomodel::Project& b) {
    ASSERT_EQ(a.photos.size(), b.photos.size());
    for (std::size_t p = 0; p < a.photos.size(); ++p) {
        EXPECT_EQ(a.photos[p].id, b.photos[p].id);
        EXPECT_EQ(a.photos[p].image, b.photos[p].image);
        EXPECT_EQ(a.photos[p].camera, b.photos[p].camera);
        ASSERT_EQ(a.photos[p].guess.has_value(), b.photos[p].guess.has_value());
        if (a.photos[p].guess) {
            EXPECT_EQ(a.photos[p].guess->position_m, b.photos[p].guess->position_m);
            EXPECT_EQ(a.photos[p].guess->look_at_m, b.photos[p].guess->look_at_m);
        }
    }
    ASSERT_EQ(a.blocks.size(), b.blocks.size());
    for (std::size_t i = 0; i < a.blocks.size(); ++i) {
        EXPECT_EQ(a.blocks[i].id, b.blocks[i].id);
        EXPECT_EQ(a.blocks[i].type, b.blocks[i].type);
        EXPECT_EQ(a.blocks[i].params, b.blocks[i].params);
        EXPECT_EQ(a.blocks[i].parent, b.blocks[i].parent);
        EXPECT_EQ(a.blocks[i].offset_m, b.blocks[i].offset_m);
        EXPECT_EQ(a.blocks[i].position_m, b.blocks[i].position_m);
        EXPECT_EQ(a.blocks[i].yaw_deg, b.blocks[i].yaw_deg);
    }
    EXPECT_EQ(a.equal, b.equal);
    EXPECT_EQ(a.fixed, b.fixed);
    ASSERT_EQ(a.edges.size(), b.edges.size());
    for (std::size_t e = 0; e < a.edges.size(); ++e) {
        EXPECT_EQ(a.edges[e].photo, b.edges[e].photo);
        EXPECT_EQ(a.edges[e].block, b.edges[e].block);
        EXPECT_EQ(a.edges[e].kind, b.edges[e].kind);
        EXPECT_EQ(a.edges[e].vertices, b.edges[e].vertices);
        EXPECT_EQ(a.edges[e].segment_px, b.edges[e].segment_px) << "edge " << e;
    }
}

// Noisy segments, perturbed guesses and odd placements: numbers with every digit in use.
photomodel::Project awkwardProject() {
    photomodel::Project project = perturbedStart(hipWithSpire(), 11);
    project.blocks[0].position_m = {1.0 / 3.0, -2.5e-7, 0.1};
    project.blocks[0].yaw_deg = 12.345678901234567;
    project.blocks[2].yaw_deg = -7.0;
    project.photos[1].guess.reset();
    project.source = "p.json";
    return project;
}

TEST(PhotomodelProjectWriter, AWrittenProjectReadsBackExactly) {
    const photomodel::Project project = awkwardProject();
    const std::string text = photomodel::projectJson(project);
    expectSameProject(parse(text), project);
    // Written again from what it read, the text is the same.
    EXPECT_EQ(photomodel::projectJson(parse(text)), text);
}

TEST(PhotomodelProjectWriter, SmallEntriesStayOnOneLine) {
    photomodel::Project project = awkwardProject();
    project.edges.resize(1);
    project.edges[0] = {0, 0, photomodel::EdgeKind::Vertices, {0, 1}, {512.25, 811.0, 990.5, 840.125}};
    const std::string text = photomodel::projectJson(project);
    EXPECT_NE(text.find(R"({"photo": "p0", "block": "body", "edge": [0, 1], "segment_px": [512.25, 811.0, 990.5, 840.125]})"),
              std::string::npos) << text;
    EXPECT_NE(text.find(R"("params": {"radius_m": )"), std::string::npos) << text;

    // A list of numbers never splits, however many digits they have.
    const std::string noisy = photomodel::projectJson(awkwardProject());
    int segments = 0;
    for (std::size_t at = noisy.find("\"segment_px\": ["); at != std::string::npos; at = noisy.find("\"segment_px\": [", at + 1)) {
        EXPECT_EQ(noisy.substr(at, noisy.find(']', at) - at).find('\n'), std::string::npos) << noisy.substr(at, 200);
        ++segments;
    }
    EXPECT_GT(segments, 50);
}

TEST(PhotomodelProjectWriter, AnEditOfTheEdgesKeepsEveryOtherEntryInItsPlace) {
    // Keys in an order of the author's, numbers as they wrote them.
    const std::string original = R"({"blocks": [{"type": "box", "id": "body", "params": {"height_m": 15, "width_m": 20, "depth_m": 12}}],
      "edges": [{"segment_px": [1, 2, 300, 4], "photo": "p0", "block": "body", "edge": [1, 0]}],
      "fixed": {"body.width_m": 20},
      "photos": [{"id": "p0", "camera": "camera.json", "image": "p0.jpg", "guess": {"look_at_m": [0, 0, 8], "position_m": [-30, -40, 2]}}]})";
    photomodel::Project project = parse(original);
    project.edges.push_back({0, 0, photomodel::EdgeKind::Vertices, {4, 5}, {10.5, 20.25, 400.0, 30.0}});
    const std::string edited = photomodel::editedProjectJson(original, project);

    const auto before = nlohmann::ordered_json::parse(original), after = nlohmann::ordered_json::parse(edited);
    std::vector<std::string> keysBefore, keysAfter;
    for (const auto& [key, value] : before.items()) keysBefore.push_back(key);
    for (const auto& [key, value] : after.items()) keysAfter.push_back(key);
    EXPECT_EQ(keysAfter, keysBefore);
    for (const char* key : {"blocks", "fixed", "photos"}) EXPECT_EQ(after[key], before[key]) << key;
    EXPECT_EQ(after["edges"].size(), 2u);

    const photomodel::Project back = parse(edited);
    expectSameProject(back, project);
}

TEST(PhotomodelProjectWriter, AnEditOfSomethingNotJsonIsOneLine) {
    photomodel::Project project = awkwardProject();
    try {
        photomodel::editedProjectJson("[1, 2", project);
        ADD_FAILURE() << "accepted";
    } catch (const Error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("p.json: not JSON"), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

}  // namespace
}  // namespace cw::test
