#include "HidRecording.h"

#include <cw/core/Error.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace cw::tracking::detail {
namespace {

// A recording is read whole; one this large is not a recording of a hand on a puck.
constexpr std::uintmax_t kMaxRecordingSize = 256u << 20;

std::uint64_t readLittleEndian(const std::uint8_t* bytes, std::size_t count) noexcept {
    std::uint64_t value = 0;
    for (std::size_t i = count; i-- > 0;) value = (value << 8) | bytes[i];
    return value;
}

void writeLittleEndian(std::uint8_t* bytes, std::uint64_t value, std::size_t count) noexcept {
    for (std::size_t i = 0; i < count; ++i, value >>= 8) bytes[i] = static_cast<std::uint8_t>(value & 0xff);
}

}  // namespace

std::vector<HidRecord> readHidRecording(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) throw Error(name, "cannot read: " + ec.message());
    if (size > kMaxRecordingSize) throw Error(name, std::to_string(size) + " bytes is too large for a HID recording");
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof()) throw Error(name, std::string("cannot read: ") + std::strerror(errno));
    return parseHidRecording(bytes, name);
}

std::vector<HidRecord> parseHidRecording(std::span<const std::uint8_t> bytes, std::string_view sourceName) {
    const std::string name(sourceName);
    const std::size_t magicSize = kHidRecordingMagic.size();
    if (bytes.size() < magicSize || std::memcmp(bytes.data(), kHidRecordingMagic.data(), magicSize) != 0)
        throw Error(name, "not a HID recording (the file does not start with \"CWHID1\\n\")");

    std::vector<HidRecord> records;
    std::size_t offset = magicSize;
    while (offset < bytes.size()) {
        const std::string where = name + ": record " + std::to_string(records.size()) + " at byte " +
                                  std::to_string(offset);
        const std::size_t left = bytes.size() - offset;
        if (left < kHidRecordHeaderSize)
            throw Error(where, "header cut off (" + std::to_string(left) + " of " +
                                   std::to_string(kHidRecordHeaderSize) + " bytes)");
        const std::uint64_t length = readLittleEndian(bytes.data() + offset, 4);
        const std::uint64_t time_us = readLittleEndian(bytes.data() + offset + 4, 8);
        if (length > kMaxHidReportSize)
            throw Error(where, "length " + std::to_string(length) + " exceeds " + std::to_string(kMaxHidReportSize));
        if (length > left - kHidRecordHeaderSize)
            throw Error(where, "length " + std::to_string(length) + " runs past the end of the file (" +
                                   std::to_string(bytes.size()) + " bytes)");
        if (!records.empty() && time_us < records.back().time_us)
            throw Error(where, "time " + std::to_string(time_us) + " us is before the previous record's " +
                                   std::to_string(records.back().time_us) + " us");
        const auto first = bytes.begin() + static_cast<std::ptrdiff_t>(offset + kHidRecordHeaderSize);
        records.push_back({time_us, std::vector<std::uint8_t>(first, first + static_cast<std::ptrdiff_t>(length))});
        offset += kHidRecordHeaderSize + length;
    }
    return records;
}

HidRecordingWriter HidRecordingWriter::create(const std::filesystem::path& path) {
    HidRecordingWriter writer{AtomicFileWriter(path)};
    writer.m_file.write(kHidRecordingMagic);
    return writer;
}

void HidRecordingWriter::append(std::uint64_t time_us, std::span<const std::uint8_t> report) {
    if (report.size() > kMaxHidReportSize) report = report.first(kMaxHidReportSize);
    std::array<std::uint8_t, kHidRecordHeaderSize> header{};
    writeLittleEndian(header.data(), report.size(), 4);
    writeLittleEndian(header.data() + 4, time_us, 8);
    m_file.write(std::as_bytes(std::span(header)));
    m_file.write(std::as_bytes(report));
}

void HidRecordingWriter::flush() { m_file.flush(); }

void HidRecordingWriter::commit() { m_file.commit(); }

}  // namespace cw::tracking::detail
