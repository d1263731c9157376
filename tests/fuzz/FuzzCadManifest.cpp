// libFuzzer target for parseCadManifest(): any bytes give either model entries with a file, a
// finite position and rotation and a positive finite scale, or an InputError whose one-line
// message starts with the manifest's path. Any other exception escapes and is reported.

#include "CadManifest.h"

#include <cw/generalization/import.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

const std::string kSource = "fuzz/landmarks.json";

void requireFinite(const glm::dvec3& v) {
    for (int axis = 0; axis < 3; ++axis) require(std::isfinite(v[axis]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    namespace detail = cw::generalization::detail;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const detail::CadManifest manifest = detail::parseCadManifest(text, kSource, "/fuzz");
        for (const detail::CadManifestEntry& entry : manifest.models) {
            require(!entry.file.empty());
            requireFinite(entry.position);
            requireFinite(entry.rotation_deg);
            require(std::isfinite(entry.scale) && entry.scale > 0.0);
        }
    } catch (const cw::generalization::InputError& error) {
        const std::string_view message = error.what();
        require(message.starts_with(kSource) && message.find('\n') == std::string_view::npos);
    }
    return 0;
}
