#pragma once
/// \file
/// What the UDP trackers (DTrack, opentrack) share: one bound socket, a poll that waits at most its
/// timeout for the first datagram and then drains the queue, and the port for tests that bind
/// port 0. A protocol only says what one datagram means.

#include <chrono>
#include <cstddef>
#include <memory>
#include <span>
#include <string>

#include <cw/tracking/TrackerDevice.h>
#include <cw/tracking/TrackerSpec.h>

namespace cw::tracking {

class UdpTrackerDevice : public TrackerDevice {
public:
    ~UdpTrackerDevice() override;
    UdpTrackerDevice(const UdpTrackerDevice&) = delete;
    UdpTrackerDevice& operator=(const UdpTrackerDevice&) = delete;

    /// Binds the endpoint; throws cw::Error "PROTOCOL udp://HOST:PORT: reason" when it cannot.
    void open() final;
    PollStatus poll(std::chrono::milliseconds timeout, SampleSink& sink) final;
    void close() noexcept final;

    /// The port open() bound (the kernel's choice for port 0); 0 while closed.
    int boundPort() const noexcept;

protected:
    /// Only remembers `endpoint`; datagrams longer than `maxDatagramBytes` arrive truncated.
    UdpTrackerDevice(std::string protocol, UdpEndpoint endpoint, std::size_t maxDatagramBytes);

    /// One datagram as received (cut at maxDatagramBytes when `truncated`), arrived at `arrival_s`.
    virtual void handle(std::span<const std::byte> datagram, bool truncated, double arrival_s, SampleSink& sink) = 0;
    /// open() starts a new stream: forget what the last one said (frame counters).
    virtual void restart() noexcept = 0;
    /// "PROTOCOL udp://HOST:PORT", for messages.
    const std::string& source() const noexcept { return m_source; }

private:
    struct Socket;
    std::string m_protocol;
    UdpEndpoint m_endpoint;
    std::size_t m_maxDatagramBytes;
    std::string m_source;
    std::unique_ptr<Socket> m_socket;  // while open
};

}  // namespace cw::tracking
