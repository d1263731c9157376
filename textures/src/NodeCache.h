#pragma once
// Node results kept between runs, named by a hash of everything that determines them: the op, its
// settings, the bytes of the files it reads and its inputs' hashes. Stored as raw 16-bit RGBA
// (half the memory of the float working copy, and no encoder to wait for).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "ImageOps.h"

namespace cw::textures::detail {

/// FNV-1a, 64 bits: a cache key, not a defence against crafted collisions.
class Hash {
public:
    Hash& add(std::string_view bytes) noexcept;
    Hash& add(std::uint64_t value) noexcept;
    std::uint64_t value() const noexcept { return m_state; }
    std::string hex() const;

private:
    std::uint64_t m_state = 14695981039346656037ull;
};

class NodeCache {
public:
    explicit NodeCache(std::filesystem::path directory) : m_directory(std::move(directory)) {}
    /// The cached result for `key`, or nothing (also for an unreadable or truncated entry).
    std::optional<Raster> find(const std::string& key) const;
    /// The size of the cached result for `key` from its header alone, or nothing.
    std::optional<cv::Size> sizeOf(const std::string& key) const;
    /// What an output node wrote last for `key`: the hash of the bytes and the image's size.
    struct Stamp {
        std::string bytesHash;
        cv::Size size;
    };
    std::optional<Stamp> findStamp(const std::string& key) const;
    /// \throws cw::Error naming the file.
    void storeStamp(const std::string& key, const Stamp& stamp) const;
    /// Stores `raster` for `key` atomically and returns it as stored (16 bits per channel), so a
    /// result computed now and one read back later are the same to the bit.
    /// \throws cw::Error naming the file.
    Raster store(const std::string& key, const Raster& raster) const;

private:
    std::filesystem::path pathOf(const std::string& key) const { return m_directory / (key + ".cwraster"); }
    std::filesystem::path m_directory;
};

}  // namespace cw::textures::detail
