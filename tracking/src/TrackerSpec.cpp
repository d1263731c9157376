#include <cw/tracking/TrackerSpec.h>

#include <charconv>

#include <cw/core/Error.h>

namespace cw::tracking {

std::optional<std::string> TrackerSpec::option(std::string_view key) const {
    const auto it = options.find(key);
    if (it == options.end()) return std::nullopt;
    return it->second;
}

TrackerSpec parseTrackerSpec(std::string_view text) {
    TrackerSpec spec;
    spec.text = std::string(text);
    const std::size_t question = text.find('?');
    const std::string_view head = text.substr(0, question);
    const std::size_t colon = head.find(':');
    spec.scheme = std::string(head.substr(0, colon));
    if (colon != std::string_view::npos) spec.location = std::string(head.substr(colon + 1));
    const std::string where = "tracker '" + spec.text + "'";
    if (spec.scheme.empty()) throw Error(where, "no scheme (dtrack:, opentrack:, spacemouse, apriltag:, replay:)");
    if (question == std::string_view::npos) return spec;
    std::string_view query = text.substr(question + 1);
    while (!query.empty()) {
        const std::size_t amp = query.find('&');
        const std::string_view pair = query.substr(0, amp);
        query = amp == std::string_view::npos ? std::string_view{} : query.substr(amp + 1);
        if (pair.empty()) continue;
        const std::size_t equals = pair.find('=');
        if (equals == std::string_view::npos || equals == 0)
            throw Error(where, "option '" + std::string(pair) + "' is not key=value");
        const std::string key(pair.substr(0, equals));
        if (!spec.options.emplace(key, std::string(pair.substr(equals + 1))).second)
            throw Error(where, "option '" + key + "' is given twice");
    }
    return spec;
}

UdpEndpoint parseUdpEndpoint(std::string_view location) {
    constexpr std::string_view kPrefix = "udp://";
    // Built by appending: GCC 12 misreports `"'" + std::string` as an overlapping copy (-Wrestrict).
    std::string quoted = "'";
    quoted += location;
    quoted += '\'';
    if (location.substr(0, kPrefix.size()) != kPrefix) throw Error(quoted + " is not udp://[HOST]:PORT");
    const std::string_view rest = location.substr(kPrefix.size());
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string_view::npos) throw Error(quoted + " has no :PORT");
    UdpEndpoint endpoint;
    endpoint.host = std::string(rest.substr(0, colon));
    const std::string_view port = rest.substr(colon + 1);
    const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), endpoint.port);
    if (ec != std::errc{} || end != port.data() + port.size() || endpoint.port < 0 || endpoint.port > 65535)
        throw Error(quoted, "port '" + std::string(port) + "' is not 0 to 65535");
    return endpoint;
}

}  // namespace cw::tracking
