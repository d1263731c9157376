// libFuzzer target for parseHidRecording(): any bytes give either records that account for every
// byte after the magic, each at most kMaxHidReportSize long and none earlier than the one before,
// or a cw::Error (the expected rejection) whose one-line message starts with the file name.
// Anything else thrown escapes, and libFuzzer reports it.

#include "HidRecording.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string_view>
#include <vector>

#include <cw/core/Error.h>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

constexpr std::string_view kSource = "fuzz.cwhid";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    namespace detail = cw::tracking::detail;
    std::vector<detail::HidRecord> records;
    try {
        records = detail::parseHidRecording(std::span(data, size), kSource);
    } catch (const cw::Error& error) {
        requireOneLineError(error.what(), kSource);
        return 0;
    }
    std::size_t bytes = detail::kHidRecordingMagic.size();
    for (std::size_t i = 0; i < records.size(); ++i) {
        const detail::HidRecord& record = records[i];
        require(record.report.size() <= detail::kMaxHidReportSize);
        if (i > 0) require(record.time_us >= records[i - 1].time_us);
        bytes += detail::kHidRecordHeaderSize + record.report.size();
    }
    require(bytes == size);
    return 0;
}
