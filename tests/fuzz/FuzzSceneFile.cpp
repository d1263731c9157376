// libFuzzer target for SceneFile::fromBytes(): any bytes give either a scene every span and
// string of which can be walked without reading outside the buffer, or a cw::Error with a one-line
// message that starts with the source name (anything else escaping is a bug). Each input is tried
// twice: as it is, and with the header's file size and CRC-32 patched to match, so that the section
// table and the cross-reference checks behind the checksum are reached too.

#include <cw/core/Error.h>
#include <cw/scene/SceneFile.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include <zlib.h>

#include "FuzzSupport.h"

namespace {

using cw::fuzz::require;
using cw::fuzz::requireOneLineError;

constexpr std::string_view kSource = "fuzz.cwscene";
// Where SceneFileHeader (SceneFile.cpp) keeps the checksum and the file size.
constexpr std::size_t kChecksumOffset = 20;
constexpr std::size_t kFileSizeOffset = 24;
constexpr std::size_t kHeaderSize = 64;

void patchSizeAndChecksum(std::vector<std::byte>& bytes) {
    const std::uint64_t fileSize = bytes.size();
    std::memcpy(bytes.data() + kFileSizeOffset, &fileSize, sizeof(fileSize));
    std::memset(bytes.data() + kChecksumOffset, 0, sizeof(std::uint32_t));
    const auto crc = static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
    std::memcpy(bytes.data() + kChecksumOffset, &crc, sizeof(crc));
}

// Touches every element the scene hands out, so that AddressSanitizer sees any range that lies.
void walk(const cw::scene::SceneFile& scene) {
    std::uint64_t sum = scene.crs().size() + scene.inputKey().size();
    for (const auto& vertex : scene.vertices()) sum += vertex.featureId;
    for (const auto& mesh : scene.meshes()) {
        require(std::uint64_t{mesh.firstIndex} + mesh.indexCount <= scene.indices().size());
        for (std::uint32_t i = 0; i < mesh.indexCount; ++i) {
            const std::uint32_t index = scene.indices()[mesh.firstIndex + i];
            require(index < scene.vertices().size());
            sum += scene.vertices()[index].normalAndFlags;
        }
        if (mesh.cadModel >= 0) sum += scene.cadModels()[static_cast<std::size_t>(mesh.cadModel)].featureId;
    }
    for (const auto& feature : scene.features()) sum += feature.id;
    for (const auto& loa : scene.loas()) sum += loa.level;
    for (const auto& landmark : scene.dynamicLandmarks()) sum += landmark.featureId;
    for (const auto& node : scene.hierarchy()) sum += node.featureId;
    for (const auto& model : scene.cadModels()) sum += scene.cadModelPath(model).size();
    volatile std::uint64_t sink = sum;
    (void)sink;
}

void parse(std::vector<std::byte> bytes) {
    try {
        walk(cw::scene::SceneFile::fromBytes(std::move(bytes), kSource));
    } catch (const cw::Error& error) {
        requireOneLineError(error.what(), kSource);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto* begin = reinterpret_cast<const std::byte*>(data);
    std::vector<std::byte> bytes(begin, begin + size);
    parse(bytes);
    if (bytes.size() >= kHeaderSize) {
        patchSizeAndChecksum(bytes);
        parse(std::move(bytes));
    }
    return 0;
}
