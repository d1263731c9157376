#pragma once
// A module's cw::Error with the command line's context in front: the option or file it came from,
// so that the one line the user reads names what they typed.

#include <string_view>
#include <utility>

#include <cw/core/Error.h>

namespace cw::app {

/// What `body` returns; a cw::Error it throws is thrown again as cw::Error(where, its message):
///
///     options.view.stereo = withContext("--stereo", [&] { return render::parseStereoMode(text); });
///     // "--stereo: unknown stereo mode 'wobble' (expected one of mono side-by-side ...)"
template <typename Body>
decltype(auto) withContext(std::string_view where, Body&& body) {
    try {
        return std::forward<Body>(body)();
    } catch (const Error& error) {
        throw Error(where, error.what());
    }
}

}  // namespace cw::app
