#include "NodeCache.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <cw/core/AtomicFile.h>
#include <cw/core/Error.h>

namespace cw::textures::detail {
namespace {

constexpr char kMagic[8] = {'C', 'W', 'R', 'A', 'S', 'T', '0', '1'};

struct Header {
    char magic[8];
    std::uint32_t width;
    std::uint32_t height;
    double px_per_m;
};
static_assert(sizeof(Header) == 24);

// The header of a cache entry, checked; nothing for a missing, foreign or implausible one.
std::optional<Header> readHeader(std::ifstream& in) {
    Header header{};
    if (!in || !in.read(reinterpret_cast<char*>(&header), sizeof header) || std::memcmp(header.magic, kMagic, sizeof kMagic) != 0 ||
        header.width == 0 || header.height == 0 || header.width > 100000 || header.height > 100000)
        return std::nullopt;
    return header;
}

}  // namespace

Hash& Hash::add(std::string_view bytes) noexcept {
    for (const char c : bytes) {
        m_state ^= static_cast<unsigned char>(c);
        m_state *= 1099511628211ull;
    }
    // The length too, so that ("ab", "c") and ("a", "bc") differ.
    add(static_cast<std::uint64_t>(bytes.size()));
    return *this;
}

Hash& Hash::add(std::uint64_t value) noexcept {
    for (int i = 0; i < 8; ++i) {
        m_state ^= (value >> (8 * i)) & 0xffu;
        m_state *= 1099511628211ull;
    }
    return *this;
}

std::string Hash::hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(m_state));
    return text;
}

std::optional<cv::Size> NodeCache::sizeOf(const std::string& key) const {
    std::ifstream in(pathOf(key), std::ios::binary);
    const std::optional<Header> header = readHeader(in);
    if (!header) return std::nullopt;
    return cv::Size(static_cast<int>(header->width), static_cast<int>(header->height));
}

std::optional<NodeCache::Stamp> NodeCache::findStamp(const std::string& key) const {
    std::ifstream in(m_directory / (key + ".stamp"));
    Stamp stamp;
    if (!(in >> stamp.bytesHash >> stamp.size.width >> stamp.size.height)) return std::nullopt;
    return stamp;
}

void NodeCache::storeStamp(const std::string& key, const Stamp& stamp) const {
    std::error_code error;
    std::filesystem::create_directories(m_directory, error);
    if (error) throw Error(m_directory.string(), "cannot create the cache folder: " + error.message());
    writeFileAtomically(m_directory / (key + ".stamp"), stamp.bytesHash + " " + std::to_string(stamp.size.width) + " " +
                                                        std::to_string(stamp.size.height) + "\n");
}

std::optional<Raster> NodeCache::find(const std::string& key) const {
    std::ifstream in(pathOf(key), std::ios::binary);
    const std::optional<Header> found = readHeader(in);
    if (!found) return std::nullopt;
    const Header& header = *found;
    cv::Mat stored(static_cast<int>(header.height), static_cast<int>(header.width), CV_16UC4);
    const auto bytes = static_cast<std::streamsize>(stored.total() * stored.elemSize());
    if (!in.read(reinterpret_cast<char*>(stored.data), bytes)) return std::nullopt;
    Raster raster;
    stored.convertTo(raster.rgba, CV_32F, 1.0 / 65535.0);
    raster.px_per_m = header.px_per_m;
    return raster;
}

Raster NodeCache::store(const std::string& key, const Raster& raster) const {
    std::error_code error;
    std::filesystem::create_directories(m_directory, error);
    if (error) throw Error(m_directory.string(), "cannot create the cache folder: " + error.message());
    cv::Mat stored;
    raster.rgba.convertTo(stored, CV_16U, 65535.0);
    Header header{};
    std::memcpy(header.magic, kMagic, sizeof kMagic);
    header.width = static_cast<std::uint32_t>(stored.cols);
    header.height = static_cast<std::uint32_t>(stored.rows);
    header.px_per_m = raster.px_per_m;
    const std::size_t payload = stored.total() * stored.elemSize();
    std::vector<std::byte> bytes(sizeof header + payload);
    std::memcpy(bytes.data(), &header, sizeof header);
    std::memcpy(bytes.data() + sizeof header, stored.data, payload);
    writeFileAtomically(pathOf(key), bytes);
    Raster stored_raster;
    stored.convertTo(stored_raster.rgba, CV_32F, 1.0 / 65535.0);
    stored_raster.px_per_m = raster.px_per_m;
    return stored_raster;
}

}  // namespace cw::textures::detail
