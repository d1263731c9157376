#include <cw/tracking/TrackerSpec.h>

#include <gtest/gtest.h>

#include "ThrownError.h"

namespace cw::tracking {
namespace {

using cw::test::thrownMessage;

TEST(TrackerSpec, SplitsSchemeLocationAndOptions) {
    const TrackerSpec spec = parseTrackerSpec("apriltag:/dev/video0?tag_size=0.04&camera=camera.json");
    EXPECT_EQ(spec.scheme, "apriltag");
    EXPECT_EQ(spec.location, "/dev/video0");
    EXPECT_EQ(spec.option("tag_size"), "0.04");
    EXPECT_EQ(spec.option("camera"), "camera.json");
    EXPECT_FALSE(spec.option("speed"));
}

TEST(TrackerSpec, SchemeAlone) {
    const TrackerSpec spec = parseTrackerSpec("spacemouse");
    EXPECT_EQ(spec.scheme, "spacemouse");
    EXPECT_TRUE(spec.location.empty());
    EXPECT_TRUE(spec.options.empty());
}

TEST(TrackerSpec, RejectsWhatItCannotRead) {
    std::string error = thrownMessage([] { parseTrackerSpec(""); });
    EXPECT_NE(error.find("no scheme"), std::string::npos) << error;
    EXPECT_FALSE(thrownMessage([] { parseTrackerSpec(":5000"); }).empty());
    error = thrownMessage([] { parseTrackerSpec("replay:a.csv?speed"); });
    EXPECT_NE(error.find("'speed' is not key=value"), std::string::npos) << error;
    error = thrownMessage([] { parseTrackerSpec("replay:a.csv?speed=1&speed=2"); });
    EXPECT_NE(error.find("given twice"), std::string::npos) << error;
}

TEST(UdpEndpoint, ReadsHostAndPort) {
    const UdpEndpoint any = parseUdpEndpoint("udp://:5000");
    EXPECT_EQ(any.host, "");
    EXPECT_EQ(any.port, 5000);
    const UdpEndpoint loopback = parseUdpEndpoint("udp://127.0.0.1:0");
    EXPECT_EQ(loopback.host, "127.0.0.1");
    EXPECT_EQ(loopback.port, 0);
    for (const char* bad : {"tcp://:5000", "udp://5000", "udp://:65536", "udp://:-1", "udp://:50x"})
        EXPECT_FALSE(thrownMessage([&] { parseUdpEndpoint(bad); }).empty()) << bad;
}

}  // namespace
}  // namespace cw::tracking
