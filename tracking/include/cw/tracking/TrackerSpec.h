#pragma once
/// \file
/// A tracker is named by one string: `scheme:location?key=value&key=value`, e.g.
/// `dtrack:udp://:5000`, `opentrack:udp://:4242`, `spacemouse`, `apriltag:/dev/video0?tag_size=0.04&camera=camera.json`,
/// `replay:FILE.csv?speed=max`.

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace cw::tracking {

struct TrackerSpec {
    std::string text;      ///< the whole spec, for messages
    std::string scheme;    ///< before the first ':' ("dtrack")
    std::string location;  ///< between ':' and '?' ("udp://:5000"); may be empty ("spacemouse")
    std::map<std::string, std::string, std::less<>> options;  ///< after '?', '&'-separated key=value

    /// The option `key` or std::nullopt.
    std::optional<std::string> option(std::string_view key) const;
};

/// Splits `text`. Throws cw::Error naming the spec ("tracker 'TEXT': ...") for an empty scheme, an
/// option without '=', or a key given twice.
TrackerSpec parseTrackerSpec(std::string_view text);

/// A UDP endpoint `udp://[HOST]:PORT` (HOST empty or an IPv4 address to bind; PORT 1..65535; port
/// 0 asks the kernel for a free one).
struct UdpEndpoint {
    std::string host;  ///< empty: any address
    int port = 0;
};
/// Reads `location`. Throws cw::Error quoting `location` when it is not udp://[HOST]:PORT or its
/// port is not 0 to 65535.
UdpEndpoint parseUdpEndpoint(std::string_view location);

}  // namespace cw::tracking
