#include <cw/render/CameraPath.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "TestData.h"
#include "ThrownError.h"

namespace {

using namespace cw::render;
using cw::test::thrownMessage;
namespace fs = std::filesystem;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

CameraKey key(double t_s, const glm::dvec3& position_city_m, double yaw_deg = 0.0, double pitch_deg = 0.0) {
    CameraKey k;
    k.t_s = t_s;
    k.pose.position_city_m = position_city_m;
    k.pose.yaw_rad = yaw_deg * kDeg;
    k.pose.pitch_rad = pitch_deg * kDeg;
    return k;
}

CameraPath makePath(std::vector<CameraKey> keys) { return CameraPath::create(std::move(keys)); }

// The difference of two angles, wrapped into (-pi, pi].
double angleDifference(double a_rad, double b_rad) { return std::remainder(a_rad - b_rad, 2.0 * kPi); }

void expectNear(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

const std::vector<CameraKey> kFourKeys{
    key(1.0, {0.0, 0.0, 100.0}, 0.0, -10.0),
    key(2.5, {50.0, 20.0, 90.0}, 45.0, -20.0),
    key(3.0, {70.0, 60.0, 80.0}, 120.0, 0.0),
    key(6.0, {0.0, 100.0, 200.0}, -150.0, 30.0),
};

TEST(CameraPath, PassesThroughEveryKeyAndClamps) {
    const CameraPath path = makePath(kFourKeys);
    EXPECT_EQ(path.startTime_s(), 1.0);
    EXPECT_EQ(path.endTime_s(), 6.0);
    EXPECT_EQ(path.duration_s(), 5.0);
    ASSERT_EQ(path.keys().size(), 4u);
    for (const CameraKey& k : kFourKeys) {
        const CameraPose pose = path.at(k.t_s);
        expectNear(pose.position_city_m, k.pose.position_city_m, 1e-12);
        EXPECT_NEAR(angleDifference(pose.yaw_rad, k.pose.yaw_rad), 0.0, 1e-12) << k.t_s;
        EXPECT_NEAR(pose.pitch_rad, k.pose.pitch_rad, 1e-12) << k.t_s;
    }
    expectNear(path.at(-100.0).position_city_m, kFourKeys.front().pose.position_city_m, 0.0);
    expectNear(path.at(0.999).position_city_m, kFourKeys.front().pose.position_city_m, 0.0);
    expectNear(path.at(6.001).position_city_m, kFourKeys.back().pose.position_city_m, 0.0);
    EXPECT_NEAR(path.at(1e9).yaw_rad, -150.0 * kDeg, 1e-12);
    expectNear(path.at(std::nan("")).position_city_m, kFourKeys.front().pose.position_city_m, 0.0);
    // Between keys it moves: not stuck on a key.
    EXPECT_GT(glm::distance(path.at(1.75).position_city_m, kFourKeys[0].pose.position_city_m), 1.0);
}

TEST(CameraPath, VelocityIsContinuousAtInnerKeys) {
    const CameraPath path = makePath(kFourKeys);
    constexpr double kH_s = 1e-6;
    for (const double t_s : {2.5, 3.0}) {
        const glm::dvec3 before = (path.at(t_s).position_city_m - path.at(t_s - kH_s).position_city_m) / kH_s;
        const glm::dvec3 after = (path.at(t_s + kH_s).position_city_m - path.at(t_s).position_city_m) / kH_s;
        expectNear(before, after, 1e-3 * (1.0 + glm::length(after)));
        const double yawBefore = angleDifference(path.at(t_s).yaw_rad, path.at(t_s - kH_s).yaw_rad) / kH_s;
        const double yawAfter = angleDifference(path.at(t_s + kH_s).yaw_rad, path.at(t_s).yaw_rad) / kH_s;
        EXPECT_NEAR(yawBefore, yawAfter, 1e-3 * (1.0 + std::abs(yawAfter))) << t_s;
    }
    // Catmull-Rom tangent at t = 2.5: (p[2] - p[0]) / (t[2] - t[0]).
    const glm::dvec3 tangent = (path.at(2.5 + kH_s).position_city_m - path.at(2.5 - kH_s).position_city_m) / (2.0 * kH_s);
    expectNear(tangent, (glm::dvec3(70.0, 60.0, 80.0) - glm::dvec3(0.0, 0.0, 100.0)) / 2.0, 1e-3);
}

TEST(CameraPath, TwoKeysAreLinearAndConstantSpeedStaysConstant) {
    const CameraPath two = makePath({key(0.0, {0.0, 0.0, 0.0}, 0.0, 0.0), key(4.0, {40.0, -8.0, 4.0}, 40.0, -40.0)});
    const CameraPose quarter = two.at(1.0);
    expectNear(quarter.position_city_m, {10.0, -2.0, 1.0}, 1e-12);
    EXPECT_NEAR(quarter.yaw_rad, 10.0 * kDeg, 1e-12);
    EXPECT_NEAR(quarter.pitch_rad, -10.0 * kDeg, 1e-12);

    // Unevenly spaced keys on a straight line at 3 m/s: the path stays on the line at 3 m/s.
    const glm::dvec3 velocity_mps(3.0, 0.0, 0.0);
    const CameraPath line = makePath({key(0.0, glm::dvec3(0.0)), key(0.5, 0.5 * velocity_mps),
                                      key(2.0, 2.0 * velocity_mps), key(2.25, 2.25 * velocity_mps)});
    for (double t_s = 0.0; t_s <= 2.25; t_s += 0.05) expectNear(line.at(t_s).position_city_m, t_s * velocity_mps, 1e-9);
}

TEST(CameraPath, YawTakesTheShorterWayRound) {
    const CameraPath path = makePath({key(0.0, glm::dvec3(0.0), 350.0), key(2.0, glm::dvec3(0.0), 10.0)});
    EXPECT_NEAR(path.at(1.0).yaw_rad, 0.0, 1e-12);
    EXPECT_NEAR(path.at(0.5).yaw_rad, -5.0 * kDeg, 1e-12);
    for (double t_s = 0.0; t_s <= 2.0; t_s += 0.01) {
        const double yaw_rad = path.at(t_s).yaw_rad;
        EXPECT_LE(std::abs(yaw_rad), 10.0 * kDeg + 1e-12) << t_s;
    }
    // And across south: 170 -> -170 passes through 180, not through north.
    const CameraPath south = makePath({key(0.0, glm::dvec3(0.0), 170.0), key(1.0, glm::dvec3(0.0), -170.0)});
    EXPECT_NEAR(std::abs(south.at(0.5).yaw_rad), kPi, 1e-12);
    for (double t_s = 0.0; t_s <= 1.0; t_s += 0.01) EXPECT_GE(std::abs(south.at(t_s).yaw_rad), 170.0 * kDeg - 1e-12);
    // Returned yaw is always wrapped into (-pi, pi].
    const CameraPath turns = makePath({key(0.0, glm::dvec3(0.0), 0.0), key(1.0, glm::dvec3(0.0), 170.0),
                                       key(2.0, glm::dvec3(0.0), 340.0), key(3.0, glm::dvec3(0.0), 510.0)});
    for (double t_s = 0.0; t_s <= 3.0; t_s += 0.01) {
        const double yaw_rad = turns.at(t_s).yaw_rad;
        EXPECT_GT(yaw_rad, -kPi);
        EXPECT_LE(yaw_rad, kPi);
    }
    EXPECT_NEAR(turns.at(3.0).yaw_rad, 150.0 * kDeg, 1e-12);
}

TEST(CameraPath, CreateRejectsBadKeys) {
    std::string error = thrownMessage([] { CameraPath::create({}); });
    EXPECT_NE(error.find("no keys"), std::string::npos) << error;

    error = thrownMessage([] {
        CameraPath::create({key(0.0, glm::dvec3(0.0)), key(1.0, glm::dvec3(0.0)), key(1.0, glm::dvec3(0.0))});
    });
    EXPECT_NE(error.find("keys[2]"), std::string::npos) << error;
    EXPECT_NE(error.find("keys[1]"), std::string::npos) << error;
    EXPECT_NE(error.find("increase"), std::string::npos) << error;

    error = thrownMessage([] { CameraPath::create({key(0.0, glm::dvec3(0.0)), key(1.0, {0.0, std::nan(""), 0.0})}); });
    EXPECT_NE(error.find("keys[1]: position"), std::string::npos) << error;

    std::vector<CameraKey> keys{key(0.0, glm::dvec3(0.0))};
    keys[0].pose.yaw_rad = std::numeric_limits<double>::infinity();
    error = thrownMessage([&] { CameraPath::create(keys); });
    EXPECT_NE(error.find("keys[0]: yaw"), std::string::npos) << error;

    // Found fuzzing: keys 1e308 m apart made the Hermite tangent infinite and at() non-finite; so
    // did any jump over a time step near zero.
    error = thrownMessage([] { CameraPath::create({key(0.0, {1e308, 0.0, 0.0}), key(1.0, {-1e308, 0.0, 0.0})}); });
    EXPECT_NE(error.find("keys[0]: position is farther than 1e9 m"), std::string::npos) << error;
    error = thrownMessage([] { CameraPath::create({key(0.0, glm::dvec3(0.0)), key(1e-300, {1e9, 0.0, 0.0})}); });
    EXPECT_NE(error.find("keys[1]: t = 1e-300 s is not after keys[0]"), std::string::npos) << error;
    const CameraPath far = makePath({key(0.0, {1e9, 0.0, 0.0}), key(1e-6, {-1e9, 0.0, 0.0}), key(1.0, glm::dvec3(1e9))});
    for (const double t_s : {0.25e-6, 0.5e-6, 0.5, 0.75}) {
        const CameraPose pose = far.at(t_s);
        EXPECT_TRUE(std::isfinite(pose.position_city_m.x) && std::isfinite(pose.position_city_m.y)) << t_s;
    }

    // A single key is a valid (still) path; pitch is clamped.
    const CameraPath still = makePath({key(5.0, {1.0, 2.0, 3.0}, 0.0, -90.0)});
    EXPECT_EQ(still.duration_s(), 0.0);
    EXPECT_NEAR(still.at(7.0).pitch_rad, -kMaxPitch_rad, 1e-15);
}

class CameraPathFile : public ::testing::Test {
protected:
    void SetUp() override {
        m_directory = cw::test::scratchDirectory(
            std::string("CameraPathFile_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    }

    fs::path write(const std::string& name, const std::string& text) const {
        const fs::path file = m_directory / name;
        std::ofstream(file, std::ios::binary) << text;
        return file;
    }

    // Loading fails, and the one-line message names the file and contains `expected`.
    void expectError(const std::string& text, const std::string& expected) const {
        const fs::path file = write("bad.json", text);
        SCOPED_TRACE(text);
        const std::string error = thrownMessage([&] { loadCameraPath(file); });
        EXPECT_EQ(error.rfind(file.string(), 0), 0u) << error;
        EXPECT_NE(error.find(expected), std::string::npos) << text << " -> " << error;
        EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    }

    fs::path m_directory;
};

TEST_F(CameraPathFile, LoadsKeysInDegrees) {
    const fs::path file = write("flight.json", R"({
      "comment": "ignored",
      "keys": [
        {"t": 0.5, "position": [0, -800, 300], "yaw_deg": 350, "pitch_deg": -20},
        {"t": 8, "position": [400.5, 0, 120], "yaw_deg": 90, "pitch_deg": -95, "note": "clamped"}
      ]
    })");
    const CameraPath path = loadCameraPath(file);
    ASSERT_EQ(path.keys().size(), 2u);
    EXPECT_EQ(path.startTime_s(), 0.5);
    EXPECT_EQ(path.duration_s(), 7.5);
    expectNear(path.at(0.5).position_city_m, {0.0, -800.0, 300.0}, 0.0);
    EXPECT_NEAR(path.at(0.5).yaw_rad, -10.0 * kDeg, 1e-12);
    EXPECT_NEAR(path.at(0.5).pitch_rad, -20.0 * kDeg, 1e-12);
    expectNear(path.at(8.0).position_city_m, {400.5, 0.0, 120.0}, 0.0);
    EXPECT_NEAR(path.at(8.0).yaw_rad, kPi / 2.0, 1e-12);
    EXPECT_NEAR(path.at(8.0).pitch_rad, -kMaxPitch_rad, 1e-12);
}

TEST_F(CameraPathFile, ReportsErrorsWithFileKeyAndField) {
    const fs::path missing = m_directory / "missing.json";
    const std::string error = thrownMessage([&] { loadCameraPath(missing); });
    EXPECT_NE(error.find(missing.string()), std::string::npos) << error;
    EXPECT_NE(error.find("cannot open"), std::string::npos) << error;

    expectError("{\"keys\": [", "not valid JSON");
    expectError("[1, 2]", "\"keys\"");
    expectError("{\"frames\": []}", "missing \"keys\"");
    expectError("{\"keys\": []}", "empty");
    expectError(R"({"keys": [3]})", "keys[0] is not an object");
    const std::string good = R"({"t": 0, "position": [0, 0, 0], "yaw_deg": 0, "pitch_deg": 0})";
    expectError(R"({"keys": [)" + good + R"(, {"position": [0, 0, 0], "yaw_deg": 0, "pitch_deg": 0}]})",
                "keys[1]: missing \"t\"");
    expectError(R"({"keys": [)" + good + R"(, {"t": 1, "yaw_deg": 0, "pitch_deg": 0}]})",
                "keys[1]: missing \"position\"");
    expectError(R"({"keys": [{"t": 0, "position": [0, 0], "yaw_deg": 0, "pitch_deg": 0}]})",
                "keys[0]: \"position\" is not an array of three numbers");
    expectError(R"({"keys": [{"t": 0, "position": [0, "1", 0], "yaw_deg": 0, "pitch_deg": 0}]})",
                "keys[0]: \"position\" is not an array of three numbers");
    expectError(R"({"keys": [{"t": 0, "position": [0, 0, 0], "yaw_deg": "north", "pitch_deg": 0}]})",
                "keys[0]: \"yaw_deg\" is not a number");
    expectError(R"({"keys": [{"t": 0, "position": [0, 0, 0], "yaw_deg": 0}]})", "keys[0]: missing \"pitch_deg\"");
    // JSON has no NaN or infinity; a number too large for a double is a parse error.
    expectError(R"({"keys": [{"t": 0, "position": [0, 0, 1e999], "yaw_deg": 0, "pitch_deg": 0}]})", "1e999");
    expectError(R"({"keys": [)" + good + "," + good + "]}", "keys[1]: t = 0 s is not after keys[0]");
}

}  // namespace
