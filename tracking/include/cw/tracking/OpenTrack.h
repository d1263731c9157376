#pragma once
/// \file
/// opentrack's "UDP over network" output (proto-udp: `writeDatagram(headpose, sizeof(double[6]))`):
/// one 48-byte datagram per pose, six little-endian IEEE-754 doubles x, y, z (centimetres), yaw,
/// pitch, roll (degrees).
///
/// Device frame: x to the user's right, y up, z backwards (from the screen the user faces toward
/// the user), metres; a head at identity orientation looks along -z. opentrack's axes are not that
/// frame: its trackers that start from such a right-handed x-right/y-up/z-back pose (tracker-rift-140
/// and tracker-steamvr in opentrack/opentrack) send TX = -x, TY = y, TZ = z, Yaw = -(turn about +y),
/// Pitch = +(turn about +x), Roll = +(turn about +z). So opentrack's x grows to the user's left,
/// yaw grows turning right, pitch looking up, roll tilting the head to the left, and the pose is
///
///     position_m  = (-x, y, z) / 100
///     orientation = R_y(-yaw) * R_x(pitch) * R_z(roll)     (yaw outermost, as opentrack composes)

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include <cw/tracking/PacketError.h>
#include <cw/tracking/Sample.h>
#include <cw/tracking/TrackerDevice.h>
#include <cw/tracking/TrackerSpec.h>
#include <cw/tracking/UdpTrackerDevice.h>

namespace cw::tracking {

inline constexpr std::size_t kOpenTrackPacketBytes = 6 * sizeof(double);

/// The head pose in the device frame above. std::nullopt and `error` for a datagram shorter than
/// 48 bytes (PacketFault::Truncated), a longer one, a value that is not finite, a position beyond
/// 1 km or an angle beyond +-360 degrees (PacketFault::Malformed). Never reads outside `datagram`.
/// Per datagram, so it reports a bad one as a value and does not throw cw::Error: a bad datagram
/// is a normal outcome the device counts and goes on.
std::optional<Pose> parseOpenTrackPacket(std::span<const std::byte> datagram, PacketError& error);

/// The device behind `opentrack:udp://[HOST]:PORT`: publishes target `head` for every datagram,
/// frame = a running count (1 for the first datagram after open()), quality 1, no device time
/// (opentrack sends none).
class OpenTrackDevice final : public UdpTrackerDevice {
public:
    /// Only remembers `endpoint`; open() binds it.
    explicit OpenTrackDevice(UdpEndpoint endpoint);

private:
    void handle(std::span<const std::byte> datagram, bool truncated, double arrival_s, SampleSink& sink) override;
    void restart() noexcept override { m_poseCount = 0; }

    std::uint64_t m_poseCount = 0;  // frame of the newest pose since open()
};

/// Makes the device for `spec` (scheme `opentrack`, location `udp://[HOST]:PORT`, no options).
/// Never null; throws cw::Error naming the spec for a bad location or an unknown option.
std::unique_ptr<TrackerDevice> makeOpenTrackDevice(const TrackerSpec& spec);

}  // namespace cw::tracking
