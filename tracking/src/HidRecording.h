#pragma once
// Recorded HID report streams: the file format documented in <cw/tracking/SpaceMouse.h>
// ("CWHID1\n", then [u32 LE length][u64 LE t_us][report bytes] per report).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>

#include <cw/core/AtomicFile.h>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cw::tracking::detail {

inline constexpr std::string_view kHidRecordingMagic = "CWHID1\n";
/// Bytes of a record's header (length and time) and the longest report a record may hold.
inline constexpr std::size_t kHidRecordHeaderSize = 12;
inline constexpr std::size_t kMaxHidReportSize = 4096;

struct HidRecord {
    std::uint64_t time_us = 0;          ///< microseconds since the recording started
    std::vector<std::uint8_t> report;   ///< the report as hid_read() gave it (report id first)
};

/// Parses a whole recording. std::nullopt and a one-line `error` naming the file (and the record
/// and byte offset) for a missing file, a wrong magic, a record cut off or longer than
/// kMaxHidReportSize, or a time that goes backwards.
std::optional<std::vector<HidRecord>> readHidRecording(const std::filesystem::path& path, std::string& error);

/// The same for a recording's bytes already in memory; `sourceName` (a path) starts every message.
std::optional<std::vector<HidRecord>> parseHidRecording(std::span<const std::uint8_t> bytes, std::string_view sourceName,
                                                        std::string& error);

/// Appends records to a recording as they arrive. Not atomic on purpose: a capture that is cut
/// short (the program killed) keeps everything up to the last flush().
class HidRecordingWriter {
public:
    /// Starts a recording of `path` (written atomically: the file appears, whole, at commit());
    /// std::nullopt and a one-line `error`.
    static std::optional<HidRecordingWriter> create(const std::filesystem::path& path, std::string& error);

    /// Appends one record (a report longer than kMaxHidReportSize is cut to it). false and a
    /// one-line `error` when the write fails.
    bool append(std::uint64_t time_us, std::span<const std::uint8_t> report, std::string& error);
    /// Hands what was appended to the operating system.
    bool flush(std::string& error);
    /// Puts the recording into place. false and a one-line `error` when it cannot; a writer
    /// destroyed without commit() leaves no file.
    bool commit(std::string& error);

    const std::filesystem::path& path() const noexcept { return m_file.path(); }

private:
    explicit HidRecordingWriter(AtomicFileWriter file) : m_file(std::move(file)) {}

    AtomicFileWriter m_file;
};

}  // namespace cw::tracking::detail
