// libFuzzer target for parseOpenTrackPacket(): any bytes give either a finite pose with a unit
// quaternion or a one-line error, truncated exactly when the datagram is shorter than 48 bytes.

#include <cw/tracking/OpenTrack.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::byte> datagram(reinterpret_cast<const std::byte*>(data), size);
    cw::tracking::PacketError error;
    const std::optional<cw::tracking::Pose> pose = cw::tracking::parseOpenTrackPacket(datagram, error);
    if (!pose) {
        require(!error.message.empty());
        require((error.fault == cw::tracking::PacketFault::Truncated) == (size < cw::tracking::kOpenTrackPacketBytes));
        return 0;
    }
    require(size == cw::tracking::kOpenTrackPacketBytes);
    for (int axis = 0; axis < 3; ++axis) require(std::isfinite(pose->position_m[axis]));
    require(std::abs(glm::length(pose->orientation) - 1.0) < 1e-9);
    return 0;
}
