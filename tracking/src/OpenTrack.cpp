// The opentrack device: one UDP socket, one `head` sample per datagram.

#include <cw/tracking/OpenTrack.h>

#include <array>
#include <optional>
#include <string>
#include <utility>

#include "UdpSocket.h"

namespace cw::tracking {
namespace {

// A datagram longer than this is not opentrack's and is counted as malformed, not read whole.
constexpr std::size_t kReceiveBytes = 512;

}  // namespace

OpenTrackDevice::OpenTrackDevice(UdpEndpoint endpoint) : UdpTrackerDevice("opentrack", std::move(endpoint), kReceiveBytes) {}

void OpenTrackDevice::handle(std::span<const std::byte> datagram, bool truncated, double arrival_s, SampleSink& sink) {
    if (truncated) {
        sink.countMalformed(source() + ": a datagram longer than " + std::to_string(kReceiveBytes) + " bytes, expected " +
                            std::to_string(kOpenTrackPacketBytes));
        return;
    }
    PacketError error;
    const std::optional<Pose> pose = parseOpenTrackPacket(datagram, error);
    if (!pose) {
        const std::string what = source() + ": " + error.message;
        if (error.fault == PacketFault::Truncated) sink.countTruncated(what);
        else sink.countMalformed(what);
        return;
    }
    sink.countPacket();
    TrackerSample sample;
    sample.time_s = arrival_s;
    sample.frame = ++m_poseCount;
    sample.pose = *pose;
    sample.hasPose = true;
    sink.publish("head", sample);
}

std::unique_ptr<TrackerDevice> makeOpenTrackDevice(const TrackerSpec& spec) {
    return std::make_unique<OpenTrackDevice>(detail::udpEndpointOf(spec, "opentrack"));
}

}  // namespace cw::tracking
