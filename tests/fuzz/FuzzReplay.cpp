// libFuzzer target for ReplayReader::parse(): any bytes give either records that keep the
// promises of Replay.h (finite times, a named target, finite positions, unit quaternions, at most
// kMaxAxes axes in [-1, 1]) or a cw::Error (the expected rejection) whose one-line message starts
// with the file name. Anything else thrown escapes, and libFuzzer reports it.

#include <cw/core/Error.h>
#include <cw/tracking/Replay.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

constexpr std::string_view kSource = "fuzz.csv";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    std::optional<cw::tracking::ReplayReader> reader;
    try {
        reader.emplace(cw::tracking::ReplayReader::parse(text, kSource));
    } catch (const cw::Error& error) {
        requireOneLineError(error.what(), kSource);
        return 0;
    }
    for (const cw::tracking::ReplayRecord& record : reader->records()) {
        const cw::tracking::TrackerSample& sample = record.sample;
        require(!record.target.empty() && std::isfinite(sample.deviceTime_s));
        require(sample.axisCount <= cw::tracking::kMaxAxes);
        for (std::size_t i = 0; i < sample.axisCount; ++i) require(sample.axes[i] >= -1.0f && sample.axes[i] <= 1.0f);
        if (!sample.hasPose) continue;
        for (int axis = 0; axis < 3; ++axis) require(std::isfinite(sample.pose.position_m[axis]));
        require(std::abs(glm::length(sample.pose.orientation) - 1.0) < 1e-9);
    }
    return 0;
}
