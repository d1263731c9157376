// libFuzzer target for decodeFrameState() (what a cluster's ranks receive from rank 0 every frame,
// issue 16): any bytes give either a state that encodes back to exactly those bytes (bar the
// status text's padding after its terminator) with every number finite, or a cw::Error whose
// one-line message starts with "frame state:". The first byte picks the landmark count expected.

#include <cw/core/Error.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "FrameState.h"
#include "FuzzSupport.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace cw::app;
    if (size == 0) return 0;
    const std::size_t landmarks = data[0] % 12;
    const std::span<const std::uint8_t> bytes(data + 1, size - 1);
    FrameState state;
    try {
        state = decodeFrameState(bytes, landmarks);
    } catch (const cw::Error& error) {
        cw::fuzz::requireOneLineError(error.what(), "frame state:");
        return 0;
    }
    cw::fuzz::require(state.landmarks.size() == 0 || state.landmarks.size() == landmarks);
    cw::fuzz::require(std::isfinite(state.time_s) && std::isfinite(state.ipd_m) && state.loaBlend >= 0.0f && state.loaBlend <= 1.0f);
    const std::vector<std::uint8_t> again = encodeFrameState(state);
    cw::fuzz::require(again.size() == bytes.size());
    cw::fuzz::require(decodeFrameState(again, landmarks) == state);
    return 0;
}
