// libFuzzer target for parseManualJoins(): any bytes give either joins with finite ends or an
// InputError whose one-line message starts with the file name. Any other exception escapes and
// is reported.

#include <cw/generalization/import.h>
#include <cw/generalization/repair.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

constexpr std::string_view kSource = "joins.json";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        for (const cw::generalization::ManualJoin& join : cw::generalization::parseManualJoins(text, kSource)) {
            require(std::isfinite(join.from.x) && std::isfinite(join.from.y));
            require(std::isfinite(join.to.x) && std::isfinite(join.to.y));
        }
    } catch (const cw::generalization::InputError& error) {
        const std::string_view message = error.what();
        require(message.starts_with(kSource) && message.find('\n') == std::string_view::npos);
    }
    return 0;
}
