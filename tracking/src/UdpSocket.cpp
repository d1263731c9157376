#include "UdpSocket.h"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>

#include <cw/core/Error.h>

namespace cw::tracking::detail {
namespace {

// A few hundred milliseconds of a 300 Hz DTrack stream with dozens of bodies: enough that a device
// thread which misses one poll does not lose packets, small enough not to queue stale poses.
constexpr int kReceiveBufferBytes = 256 * 1024;

std::string endpointText(const std::string& host, int port) {
    return "udp://" + (host.empty() ? std::string("0.0.0.0") : host) + ":" + std::to_string(port);
}

std::string systemError(const std::string& endpoint, const char* call, int error) {
    return endpoint + ": " + call + ": " + std::strerror(error);
}

}  // namespace

UdpSocket::UdpSocket(int fd, int port, std::string endpoint) noexcept
    : m_fd(fd), m_port(port), m_endpoint(std::move(endpoint)) {}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : m_fd(std::exchange(other.m_fd, -1)), m_port(other.m_port), m_endpoint(std::move(other.m_endpoint)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
    if (this != &other) {
        closeFd();
        m_fd = std::exchange(other.m_fd, -1);
        m_port = other.m_port;
        m_endpoint = std::move(other.m_endpoint);
    }
    return *this;
}

UdpSocket::~UdpSocket() { closeFd(); }

void UdpSocket::closeFd() noexcept {
    if (m_fd >= 0) ::close(m_fd);
    m_fd = -1;
}

UdpSocket UdpSocket::bind(const std::string& host, int port) {
    const std::string requested = endpointText(host, port);
    if (port < 0 || port > 65535) throw Error(requested, "port must be 0..65535");
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_ANY);
    if (!host.empty() && ::inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1)
        throw Error(requested, "'" + host + "' is not an IPv4 address");

    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw Error(systemError(requested, "socket", errno));
    UdpSocket socket(fd, port, requested);  // closes fd on every throw below
    // Best effort: the kernel caps it at net.core.rmem_max, and the default still works.
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &kReceiveBufferBytes, sizeof kReceiveBufferBytes);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0)
        throw Error(systemError(requested, "bind", errno));
    sockaddr_in bound{};
    socklen_t boundSize = sizeof bound;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &boundSize) != 0)
        throw Error(systemError(requested, "getsockname", errno));
    socket.m_port = ntohs(bound.sin_port);
    socket.m_endpoint = endpointText(host, socket.m_port);
    return socket;
}

UdpSocket::Receipt UdpSocket::receive(std::span<std::byte> buffer, std::chrono::milliseconds timeout) {
    Receipt receipt;
    if (m_fd < 0) {
        receipt.status = Status::Error;
        receipt.error = m_endpoint + ": socket is closed";
        return receipt;
    }
    pollfd waiting{m_fd, POLLIN, 0};
    const auto wait_ms = std::clamp<std::int64_t>(timeout.count(), 0, std::numeric_limits<int>::max());
    const int ready = ::poll(&waiting, 1, static_cast<int>(wait_ms));
    if (ready == 0 || (ready < 0 && errno == EINTR)) return receipt;
    if (ready < 0) {
        receipt.status = Status::Error;
        receipt.error = systemError(m_endpoint, "poll", errno);
        return receipt;
    }

    iovec slice{buffer.data(), buffer.size()};
    msghdr message{};
    message.msg_iov = &slice;
    message.msg_iovlen = 1;
    const ssize_t received = ::recvmsg(m_fd, &message, MSG_DONTWAIT);
    if (received < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return receipt;
        receipt.status = Status::Error;
        receipt.error = systemError(m_endpoint, "recvmsg", errno);
        return receipt;
    }
    receipt.status = Status::Datagram;
    receipt.size = static_cast<std::size_t>(received);
    receipt.truncated = (message.msg_flags & MSG_TRUNC) != 0;
    return receipt;
}

PollStatus pollDatagrams(UdpSocket& socket, std::span<std::byte> buffer, std::chrono::milliseconds timeout,
                         const std::function<void(const UdpSocket::Receipt&)>& handle) {
    std::chrono::milliseconds wait = timeout;
    for (int datagram = 0; datagram < kMaxDatagramsPerPoll; ++datagram) {
        const UdpSocket::Receipt receipt = socket.receive(buffer, wait);
        if (receipt.status == UdpSocket::Status::Timeout) return PollStatus::Ok;
        if (receipt.status == UdpSocket::Status::Error) return PollStatus::Lost;
        handle(receipt);
        wait = std::chrono::milliseconds(0);
    }
    return PollStatus::Ok;
}

UdpEndpoint udpEndpointOf(const TrackerSpec& spec, std::string_view scheme) {
    if (spec.scheme != scheme) throw Error(spec.text, "not a " + std::string(scheme) + " spec");
    if (!spec.options.empty())
        throw Error(spec.text, std::string(scheme) + " takes no options, got '" + spec.options.begin()->first + "'");
    return withContext(spec.text, [&] { return parseUdpEndpoint(spec.location); });
}

}  // namespace cw::tracking::detail
