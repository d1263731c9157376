#include <cw/tracking/UdpTrackerDevice.h>

#include <optional>
#include <utility>
#include <vector>

#include <cw/core/Error.h>

#include "UdpSocket.h"

namespace cw::tracking {

struct UdpTrackerDevice::Socket {
    detail::UdpSocket socket;
    std::vector<std::byte> buffer;
};

UdpTrackerDevice::UdpTrackerDevice(std::string protocol, UdpEndpoint endpoint, std::size_t maxDatagramBytes)
    : m_protocol(std::move(protocol)), m_endpoint(std::move(endpoint)), m_maxDatagramBytes(maxDatagramBytes) {}

UdpTrackerDevice::~UdpTrackerDevice() = default;

void UdpTrackerDevice::open() {
    close();
    std::optional<detail::UdpSocket> socket;
    try {
        socket.emplace(detail::UdpSocket::bind(m_endpoint.host, m_endpoint.port));
    } catch (const Error& failure) {
        throw Error(m_protocol + " " + failure.what());  // "dtrack udp://0.0.0.0:5000: bind: ..."
    }
    m_source = m_protocol + " " + socket->endpoint();
    m_socket = std::make_unique<Socket>(Socket{std::move(*socket), std::vector<std::byte>(m_maxDatagramBytes)});
    restart();
}

PollStatus UdpTrackerDevice::poll(std::chrono::milliseconds timeout, SampleSink& sink) {
    if (!m_socket) return PollStatus::Lost;
    return detail::pollDatagrams(m_socket->socket, m_socket->buffer, timeout, [&](const detail::UdpSocket::Receipt& receipt) {
        handle(std::span<const std::byte>(m_socket->buffer).first(receipt.size), receipt.truncated, sink.clock().now_s(), sink);
    });
}

void UdpTrackerDevice::close() noexcept { m_socket.reset(); }

int UdpTrackerDevice::boundPort() const noexcept { return m_socket ? m_socket->socket.port() : 0; }

}  // namespace cw::tracking
