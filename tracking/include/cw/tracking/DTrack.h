#pragma once
/// \file
/// ART DTrack2 / DTRACK3 "ASCII" output over UDP: the packet parser and the tracker device.
///
/// One datagram is one measurement frame, one line per data type, lines ending in CRLF (LF is
/// accepted too), e.g.
///
///     fr 21753
///     ts 39596.024831
///     6dcal 2
///     6d 1 [0 1.000][326.848 -187.216 109.503][-0.940508 -0.339238 -0.019025 ...]
///     6df2 1 1 [0 1.000 6 2][...][b0 ... b8][5 0.000 -0.500]
///     3d 1 [71 1.000][-331.364 -58.633 1048.259]
///
/// Positions arrive in millimetres and are stored in metres. The nine values b0..b8 are the
/// rotation matrix *column-wise*: b0 b1 b2 is the first column, R = [b0 b3 b6; b1 b4 b7; b2 b5 b8]
/// (DTrack2 user manual, technical appendix B.2.3; DTrackSDK's DTrackDataTypes.hpp: "Rotation
/// matrix (column-wise)"). R maps target axes into the room: p_room = R * p_target + position.
/// Everything is in DTrack's *room* frame, which its room calibration defines (the device frame of
/// TrackerSample; the Tracker maps it into the wall frame).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include <cw/tracking/PacketError.h>
#include <cw/tracking/TrackerDevice.h>
#include <cw/tracking/TrackerSpec.h>
#include <cw/tracking/UdpTrackerDevice.h>

namespace cw::tracking {

/// The largest datagram the device reads whole; a longer one is counted as truncated. DTrack
/// frames with dozens of bodies stay well below it.
inline constexpr std::size_t kDTrackMaxPacketBytes = 60 * 1024;

/// A 6-DoF target of one frame: a standard body (`6d`), or the pose part of a Flystick or tool.
struct DTrackTarget {
    int id = 0;              ///< DTrack's id, from 0
    double quality = -1.0;   ///< 0..1 while tracked; negative (-1): not tracked now
    glm::dvec3 position_room_m{0.0};   ///< zero while not tracked
    glm::dmat3 R_room_target{0.0};     ///< a rotation while tracked; DTrack sends zeros otherwise

    bool tracked() const noexcept { return quality >= 0.0; }
};

/// A Flystick (`6df2`, or the old `6df`): its pose, buttons and joystick.
struct DTrackFlystick : DTrackTarget {
    int buttonCount = 0;        ///< buttons the device has (`nbt`)
    std::uint32_t buttons = 0;  ///< bit i set: button i pressed (the first 32)
    std::vector<double> controllers;  ///< joystick values in [-1, 1]: [0] horizontal, [1] vertical
};

/// A Measurement Tool (`6dmt2`, or the old `6dmt`).
struct DTrackTool : DTrackTarget {
    int buttonCount = 0;
    std::uint32_t buttons = 0;  ///< bit 0: a point measurement is active
    double tipRadius_m = 0.0;   ///< `6dmt2` only
};

/// A single marker (`3d`). DTrack ids start from 1 and are not reused while tracking runs.
struct DTrackMarker {
    int id = 0;
    double quality = 0.0;
    glm::dvec3 position_room_m{0.0};
};

/// One parsed datagram. Line types this parser does not know (`6di`, `gl`, `6dj`, `st`, `6dmtr`,
/// `6dcov`, and whatever DTrack adds) are skipped.
struct DTrackFrame {
    std::uint32_t frameCounter = 0;      ///< `fr`: counts at the synchronisation frequency
    std::optional<double> timestamp_s;   ///< `ts`: the controller's seconds since 00:00 UTC
    std::optional<int> calibratedBodies; ///< `6dcal`: bodies, Flysticks and tools calibrated
    std::vector<DTrackTarget> bodies;    ///< `6d`: tracked standard bodies
    std::vector<DTrackFlystick> flysticks;  ///< every calibrated Flystick, tracked or not
    std::vector<DTrackTool> tools;
    std::vector<DTrackMarker> markers;
};

/// Parses one datagram. Never reads outside `packet` and throws nothing but std::bad_alloc.
/// std::nullopt and `error` for a packet without `fr`, with bytes that are not printable ASCII,
/// a bad number, a broken block, a count that does not match its blocks, a tracked rotation that
/// is not a rotation or a coordinate beyond 1 km (PacketFault::Malformed), or one whose last line
/// stops mid-line (PacketFault::Truncated). Per datagram, so it reports a bad packet as a value
/// and does not throw cw::Error: a bad packet is a normal outcome the device counts and goes on.
std::optional<DTrackFrame> parseDTrackPacket(std::string_view packet, PacketError& error);

/// The device behind `dtrack:udp://[HOST]:PORT`: binds the port DTrack sends to and publishes,
/// per datagram, `body<id>` (6d), `flystick<id>` (6df2/6df; untracked ones without a pose but
/// with buttons and axes), `tool<id>` (6dmt2/6dmt) and `marker<id>` (3d, identity orientation),
/// all in DTrack's room frame, frame = `fr`, deviceTime_s = `ts`, quality = `qu` clamped to [0, 1].
///
/// Reordering: a datagram whose `fr` is not newer than the newest used is skipped as reordered,
/// unless it lies more than kDTrackRestartFrames behind it: then DTrack was restarted (or its
/// counter wrapped) and the datagram starts a new sequence. A datagram that parses counts as a
/// packet even when it is then skipped as reordered.
class DTrackDevice final : public UdpTrackerDevice {
public:
    /// Frames back beyond which an older `fr` means a restart: 10 s at DTrack's highest rates.
    static constexpr std::uint32_t kDTrackRestartFrames = 3000;

    /// Only remembers `endpoint`; open() binds it.
    explicit DTrackDevice(UdpEndpoint endpoint);

private:
    void handle(std::span<const std::byte> datagram, bool truncated, double arrival_s, SampleSink& sink) override;
    void restart() noexcept override { m_newestFrame.reset(); }
    /// Not newer than the newest used, and not so far behind that DTrack must have restarted.
    bool isStale(std::uint32_t frame) const noexcept;

    std::optional<std::uint32_t> m_newestFrame;  // `fr` of the newest datagram used
};

/// Makes the device for `spec` (scheme `dtrack`, location `udp://[HOST]:PORT`, no options).
/// Never null; throws cw::Error naming the spec for a bad location or an unknown option.
std::unique_ptr<TrackerDevice> makeDTrackDevice(const TrackerSpec& spec);

}  // namespace cw::tracking
