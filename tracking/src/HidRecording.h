#pragma once
// Recorded HID report streams: the file format documented in <cw/tracking/SpaceMouse.h>
// ("CWHID1\n", then [u32 LE length][u64 LE t_us][report bytes] per report).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>

#include <cw/core/AtomicFile.h>
#include <memory>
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

/// Parses a whole recording. Throws cw::Error naming the file (and the record and byte offset)
/// for a missing file, a wrong magic, a record cut off or longer than kMaxHidReportSize, or a
/// time that goes backwards.
std::vector<HidRecord> readHidRecording(const std::filesystem::path& path);

/// The same for a recording's bytes already in memory; `sourceName` (a path) starts every message.
std::vector<HidRecord> parseHidRecording(std::span<const std::uint8_t> bytes, std::string_view sourceName);

/// Appends records to a recording as they arrive. Not atomic on purpose: a capture that is cut
/// short (the program killed) keeps everything up to the last flush().
class HidRecordingWriter {
public:
    /// Starts a recording of `path` (written atomically: the file appears, whole, at commit()).
    /// Throws cw::Error naming the file when it cannot be created.
    static HidRecordingWriter create(const std::filesystem::path& path);

    /// Appends one record (a report longer than kMaxHidReportSize is cut to it). Throws cw::Error
    /// naming the file when the write fails.
    void append(std::uint64_t time_us, std::span<const std::uint8_t> report);
    /// Hands what was appended to the operating system; throws cw::Error when it cannot.
    void flush();
    /// Puts the recording into place; throws cw::Error when it cannot. A writer destroyed without
    /// commit() leaves no file.
    void commit();

    const std::filesystem::path& path() const noexcept { return m_file.path(); }

private:
    explicit HidRecordingWriter(AtomicFileWriter file) : m_file(std::move(file)) {}

    AtomicFileWriter m_file;
};

}  // namespace cw::tracking::detail
