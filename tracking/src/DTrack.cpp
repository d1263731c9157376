// The DTrack device: one UDP socket, every datagram parsed (DTrackParser.cpp) and its targets
// published in DTrack's room frame.

#include <cw/tracking/DTrack.h>

#include <algorithm>
#include <charconv>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "UdpSocket.h"

namespace cw::tracking {
namespace {

/// "body12" without allocating: a target name lives only for the publish call.
class TargetName {
public:
    TargetName(std::string_view kind, int id) noexcept {
        m_size = std::min(kind.size(), sizeof m_text - 12);
        std::copy_n(kind.data(), m_size, m_text);
        m_size = static_cast<std::size_t>(std::to_chars(m_text + m_size, m_text + sizeof m_text, id).ptr - m_text);
    }
    std::string_view view() const noexcept { return {m_text, m_size}; }

private:
    char m_text[32] = {};
    std::size_t m_size = 0;
};

TrackerSample frameSample(const DTrackFrame& frame, double arrival_s) {
    TrackerSample sample;
    sample.time_s = arrival_s;
    sample.deviceTime_s = frame.timestamp_s.value_or(std::numeric_limits<double>::quiet_NaN());
    sample.frame = frame.frameCounter;
    return sample;
}

void setPose(TrackerSample& sample, const DTrackTarget& target) {
    sample.hasPose = target.tracked();
    sample.quality = target.tracked() ? static_cast<float>(std::clamp(target.quality, 0.0, 1.0)) : 0.0f;
    if (!target.tracked()) return;  // DTrack's dummy zeros are no pose
    sample.pose.position_m = target.position_room_m;
    sample.pose.orientation = glm::normalize(glm::quat_cast(target.R_room_target));
}

void publishFrame(const DTrackFrame& frame, double arrival_s, SampleSink& sink) {
    const TrackerSample base = frameSample(frame, arrival_s);
    for (const DTrackTarget& body : frame.bodies) {
        TrackerSample sample = base;
        setPose(sample, body);
        sink.publish(TargetName("body", body.id).view(), sample);
    }
    for (const DTrackFlystick& flystick : frame.flysticks) {
        TrackerSample sample = base;
        setPose(sample, flystick);
        sample.buttons = flystick.buttons;
        sample.axisCount = static_cast<std::uint8_t>(std::min(flystick.controllers.size(), kMaxAxes));
        for (std::size_t axis = 0; axis < sample.axisCount; ++axis)
            sample.axes[axis] = static_cast<float>(flystick.controllers[axis]);
        sink.publish(TargetName("flystick", flystick.id).view(), sample);
    }
    for (const DTrackTool& tool : frame.tools) {
        TrackerSample sample = base;
        setPose(sample, tool);
        sample.buttons = tool.buttons;
        sink.publish(TargetName("tool", tool.id).view(), sample);
    }
    for (const DTrackMarker& marker : frame.markers) {
        TrackerSample sample = base;
        sample.hasPose = marker.quality >= 0.0;
        sample.quality = static_cast<float>(std::clamp(marker.quality, 0.0, 1.0));
        sample.pose.position_m = marker.position_room_m;  // a point: the orientation stays identity
        sink.publish(TargetName("marker", marker.id).view(), sample);
    }
}

}  // namespace

DTrackDevice::DTrackDevice(UdpEndpoint endpoint) : UdpTrackerDevice("dtrack", std::move(endpoint), kDTrackMaxPacketBytes) {}

bool DTrackDevice::isStale(std::uint32_t frame) const noexcept {
    if (!m_newestFrame) return false;
    // Unsigned arithmetic makes a counter that wraps past 2^32 read as newer.
    const std::uint32_t behind = *m_newestFrame - frame;
    return behind <= kDTrackRestartFrames;
}

void DTrackDevice::handle(std::span<const std::byte> datagram, bool truncated, double arrival_s, SampleSink& sink) {
    if (truncated) {
        sink.countTruncated(source() + ": a datagram longer than " + std::to_string(kDTrackMaxPacketBytes) + " bytes");
        return;
    }
    PacketError error;
    const std::string_view packet(reinterpret_cast<const char*>(datagram.data()), datagram.size());
    const std::optional<DTrackFrame> frame = parseDTrackPacket(packet, error);
    if (!frame) {
        const std::string what = source() + ": " + error.message;
        if (error.fault == PacketFault::Truncated) sink.countTruncated(what);
        else sink.countMalformed(what);
        return;
    }
    sink.countPacket();
    if (isStale(frame->frameCounter)) {
        sink.countReordered();
        return;
    }
    m_newestFrame = frame->frameCounter;
    publishFrame(*frame, arrival_s, sink);
}

std::unique_ptr<TrackerDevice> makeDTrackDevice(const TrackerSpec& spec) {
    return std::make_unique<DTrackDevice>(detail::udpEndpointOf(spec, "dtrack"));
}

}  // namespace cw::tracking
