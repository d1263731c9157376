#include <cw/core/Angles.h>
#include <cw/core/Error.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

namespace cw {
namespace {

TEST(Error, NamesWhereAndWhatInOneLine) {
    const Error error("city.cwscene", "checksum mismatch in the mesh block");
    EXPECT_STREQ(error.what(), "city.cwscene: checksum mismatch in the mesh block");
    EXPECT_EQ(error.where(), "city.cwscene");
    const std::runtime_error& asStd = error;  // caught by the command line as any runtime error
    EXPECT_STREQ(asStd.what(), error.what());
}

TEST(Error, WithoutAPlaceIsJustTheMessage) {
    EXPECT_STREQ(Error("", "no inputs").what(), "no inputs");
    EXPECT_STREQ(Error(std::string("wall.json: key 'x' is unknown")).what(), "wall.json: key 'x' is unknown");
    EXPECT_TRUE(Error(std::string("m")).where().empty());
}

TEST(Error, StaysOneLineWhateverTheInputQuoted) {
    const Error error("wall.json", std::string("screens[0].name: 'a\nb\x7f' is used twice\r"));
    EXPECT_STREQ(error.what(), "wall.json: screens[0].name: 'a\\x0ab\\x7f' is used twice\\x0d");
    EXPECT_EQ(oneLine("plain"), "plain");
    EXPECT_STREQ(Error(std::string("x\ty")).what(), "x\\x09y");
}

TEST(Error, WithContextPutsThePlaceInFrontOfWhatTheBodyThrows) {
    EXPECT_EQ(withContext("--stereo", [] { return 7; }), 7);
    bool ran = false;
    withContext("--record", [&] { ran = true; });  // a body returning nothing
    EXPECT_TRUE(ran);
    try {
        withContext("--stereo", []() -> int { throw Error("", "unknown stereo mode 'wobble'"); });
        FAIL() << "nothing thrown";
    } catch (const Error& error) {
        EXPECT_STREQ(error.what(), "--stereo: unknown stereo mode 'wobble'");
        EXPECT_EQ(error.where(), "--stereo");
    }
    // Only cw::Error gets the place: anything else is not a message for the user and passes as it is.
    EXPECT_THROW(withContext("--x", []() -> int { throw std::logic_error("bug"); }), std::logic_error);
}

TEST(Angles, WrapIntoMinusPiExclusiveToPiInclusive) {
    constexpr double pi = std::numbers::pi;
    EXPECT_DOUBLE_EQ(wrapAngle_rad(0.0), 0.0);
    EXPECT_DOUBLE_EQ(wrapAngle_rad(pi), pi);
    EXPECT_DOUBLE_EQ(wrapAngle_rad(-pi), pi) << "-pi is the same direction as pi, which is inside";
    EXPECT_NEAR(wrapAngle_rad(3.0 * pi / 2.0), -pi / 2.0, 1e-12);
    EXPECT_NEAR(wrapAngle_rad(-7.0 * pi / 2.0), pi / 2.0, 1e-12);
    EXPECT_NEAR(wrapAngle_rad(1000.0), std::remainder(1000.0, 2.0 * pi), 1e-9);
    for (double angle = -20.0; angle <= 20.0; angle += 0.37) {
        const double wrapped = wrapAngle_rad(angle);
        EXPECT_GT(wrapped, -pi);
        EXPECT_LE(wrapped, pi);
        EXPECT_NEAR(std::cos(wrapped), std::cos(angle), 1e-12);
        EXPECT_NEAR(std::sin(wrapped), std::sin(angle), 1e-12);
    }
}

TEST(Angles, NonFiniteAnglesWrapToZero) {
    EXPECT_EQ(wrapAngle_rad(std::numeric_limits<double>::quiet_NaN()), 0.0);
    EXPECT_EQ(wrapAngle_rad(std::numeric_limits<double>::infinity()), 0.0);
    EXPECT_EQ(wrapAngle_rad(-std::numeric_limits<double>::infinity()), 0.0);
}

TEST(Angles, DegreesAndRadians) {
    static_assert(radiansFromDegrees(180.0) == std::numbers::pi);
    EXPECT_DOUBLE_EQ(degreesFromRadians(std::numbers::pi / 2.0), 90.0);
    EXPECT_DOUBLE_EQ(radiansFromDegrees(degreesFromRadians(0.3)), 0.3);
}

}  // namespace
}  // namespace cw
