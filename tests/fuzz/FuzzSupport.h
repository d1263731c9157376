#pragma once
// What every fuzz target checks: a broken invariant aborts (libFuzzer then keeps the input), and a
// refused input gets one line that names its source.

#include <cstdlib>
#include <string>
#include <string_view>

namespace cw::fuzz {

inline void require(bool condition) {
    if (!condition) std::abort();
}

/// The error of a refused input: one line, naming `source` first.
inline void requireOneLineError(const std::string& error, std::string_view source) {
    require(error.starts_with(source) && error.find('\n') == std::string::npos);
}

}  // namespace cw::fuzz
