// libFuzzer target for parseDTrackPacket(): whatever the bytes, the parser returns without
// crashing, reading outside the packet or throwing, and what it accepts keeps its promises
// (DTrack.h): finite coordinates within 1 km, tracked rotations that are rotations, joystick
// values in [-1, 1]; what it rejects comes with a one-line message.

#include <cw/tracking/DTrack.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

void checkPosition(const glm::dvec3& position_m) {
    for (int axis = 0; axis < 3; ++axis) require(std::isfinite(position_m[axis]) && std::abs(position_m[axis]) <= 1000.0);
}

void checkTarget(const cw::tracking::DTrackTarget& target) {
    require(target.quality >= -1.0 && target.quality <= 1.0);
    checkPosition(target.position_room_m);
    if (!target.tracked()) return;
    const glm::dmat3& R = target.R_room_target;
    require(std::abs(glm::determinant(R) - 1.0) < 0.05);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view packet(reinterpret_cast<const char*>(data), size);
    cw::tracking::PacketError error;
    const std::optional<cw::tracking::DTrackFrame> frame = cw::tracking::parseDTrackPacket(packet, error);
    if (!frame) {
        require(!error.message.empty() && error.message.find('\n') == std::string::npos);
        return 0;
    }
    if (frame->timestamp_s) require(std::isfinite(*frame->timestamp_s) && *frame->timestamp_s >= 0.0);
    for (const auto& body : frame->bodies) checkTarget(body);
    for (const auto& tool : frame->tools) checkTarget(tool);
    for (const auto& flystick : frame->flysticks) {
        checkTarget(flystick);
        require(flystick.controllers.size() <= 8);
        for (const double value : flystick.controllers) require(value >= -1.0 && value <= 1.0);
    }
    for (const auto& marker : frame->markers) checkPosition(marker.position_room_m);
    return 0;
}
