#pragma once
// A bound IPv4 UDP socket: the receiving end of the DTrack and OpenTrack drivers. Move-only; the
// destructor closes it.
//
//     auto socket = detail::UdpSocket::bind("", 5000);   // every address, port 5000; throws cw::Error
//     std::array<std::byte, 2048> buffer;
//     auto got = socket.receive(buffer, std::chrono::milliseconds(100));

#include <chrono>
#include <functional>
#include <cstddef>
#include <span>
#include <string>

#include <cw/tracking/TrackerDevice.h>
#include <cw/tracking/TrackerSpec.h>

namespace cw::tracking::detail {

class UdpSocket {
public:
    /// Binds `host`:`port` (host empty: every address, else an IPv4 address; port 0: a free port
    /// the kernel picks). Throws cw::Error naming the endpoint and the reason when it cannot.
    static UdpSocket bind(const std::string& host, int port);

    UdpSocket(UdpSocket&& other) noexcept;
    UdpSocket& operator=(UdpSocket&& other) noexcept;
    UdpSocket(const UdpSocket&) = delete;
    UdpSocket& operator=(const UdpSocket&) = delete;
    ~UdpSocket();

    /// The port actually bound (the kernel's choice when bind() was given port 0).
    int port() const noexcept { return m_port; }
    /// "udp://HOST:PORT" with the bound port, for messages.
    const std::string& endpoint() const noexcept { return m_endpoint; }

    enum class Status { Datagram, Timeout, Error };
    struct Receipt {
        Status status = Status::Timeout;
        std::size_t size = 0;    ///< bytes written to the buffer (Status::Datagram)
        bool truncated = false;  ///< the datagram was longer than the buffer and its tail is lost
        std::string error;       ///< Status::Error: one line naming the endpoint and the reason
    };
    /// Waits at most `timeout` (zero: does not wait) for one datagram and copies it into `buffer`.
    /// An interrupted wait reads as a timeout. Per datagram, so it does not throw: a socket error is
    /// a Receipt with Status::Error, which the device reports as lost.
    Receipt receive(std::span<std::byte> buffer, std::chrono::milliseconds timeout);

private:
    UdpSocket(int fd, int port, std::string endpoint) noexcept;
    void closeFd() noexcept;

    int m_fd = -1;
    int m_port = 0;
    std::string m_endpoint;
};

/// One poll() of a datagram device: waits at most `timeout` for the first datagram, then drains
/// what is queued without waiting, at most kMaxDatagramsPerPoll (so that close() and the tracker's
/// stop request are never starved when datagrams arrive faster than they are handled), handing
/// each to `handle`. A socket error is PollStatus::Lost.
inline constexpr int kMaxDatagramsPerPoll = 1000;
PollStatus pollDatagrams(UdpSocket& socket, std::span<std::byte> buffer, std::chrono::milliseconds timeout,
                         const std::function<void(const UdpSocket::Receipt&)>& handle);

/// The endpoint of a `SCHEME:udp://[HOST]:PORT` spec that takes no options; throws cw::Error
/// naming the spec otherwise.
UdpEndpoint udpEndpointOf(const TrackerSpec& spec, std::string_view scheme);

}  // namespace cw::tracking::detail
