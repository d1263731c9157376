#pragma once
/// \file
/// The one way citywall reports an expected failure across a module edge: an exception of type
/// cw::Error whose message names what failed and where (a file and feature, a device, a key), in
/// one line, so that the command line prints it as it is:
///
///     throw cw::Error("scene.cwscene", "checksum mismatch in the mesh block");
///     // what(): "scene.cwscene: checksum mismatch in the mesh block"
///
/// Why exceptions and not result values: the fallible operations (opening and parsing files,
/// creating devices, calibrating) are never on a per-frame path, they nest deeply (a reader calls a
/// parser calls a number parser), and the command line has one place that catches and prints.
/// Per-frame functions stay `noexcept`; a device thread catches at its own edge (tracking::Tracker).
/// Contract violations are not errors: they are CW_ASSERT (Contract.h).

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace cw {

/// `text` with control characters written as \xNN: names and keys quoted from an input may hold
/// a line break, and a message must stay one line.
std::string oneLine(std::string_view text);

class Error : public std::runtime_error {
public:
    /// "where: what", or just `what` when `where` is empty; control characters escaped (oneLine).
    Error(std::string_view where, std::string_view what);
    /// A message that already names its place; control characters escaped (oneLine).
    explicit Error(const std::string& message);

    /// The place the message names (a path, "tracker 'dtrack:udp://:5000'", a key); may be empty.
    const std::string& where() const noexcept { return m_where; }

private:
    std::string m_where;
};

/// What `body` returns; a cw::Error it throws is thrown again as cw::Error(where, its message), so
/// a caller puts the option, spec or file a failure came from in front of a module's message:
///
///     options.stereo = withContext("--stereo", [&] { return render::parseStereoMode(text); });
///     // "--stereo: unknown stereo mode 'wobble' (expected one of mono side-by-side ...)"
template <typename Body>
decltype(auto) withContext(std::string_view where, Body&& body) {
    try {
        return std::forward<Body>(body)();
    } catch (const Error& error) {
        throw Error(where, error.what());
    }
}

}  // namespace cw
