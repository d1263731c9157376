#include <cw/tracking/Replay.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <span>
#include <sstream>
#include <thread>
#include <type_traits>
#include <utility>

#include <unistd.h>

#include <cw/core/Clock.h>
#include <cw/core/Error.h>

#include "PlaybackClock.h"

namespace cw::tracking {
namespace {

constexpr std::array<std::string_view, 11> kCitywallColumns{"time_s", "target", "x_m", "y_m", "z_m", "qw",
                                                            "qx",     "qy",     "qz",  "buttons", "axes"};
constexpr std::array<std::string_view, 8> kMocapColumns{"timestamp [ns]", "x", "y", "z", "qx", "qy", "qz", "qw"};
/// How far a quaternion's norm may be from 1 and still be taken for a unit one (normalised), and
/// how close counts as already unit (kept bit-exact).
constexpr double kQuaternionTolerance = 1e-3;
constexpr double kExactlyUnit = 1e-12;
constexpr double kFlushInterval_s = 1.0;

/// 'text', quoted for a message. (Built by appending: GCC 12 misreports `"'" + std::string` as
/// an overlapping copy, -Wrestrict.)
std::string quoted(std::string_view text) {
    std::string result = "'";
    result += text;
    result += '\'';
    return result;
}

std::string_view trimmed(std::string_view text) {
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
    return text;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
    std::vector<std::string_view> parts;
    for (;;) {
        const std::size_t at = text.find(separator);
        parts.push_back(text.substr(0, at));
        if (at == std::string_view::npos) return parts;
        text.remove_prefix(at + 1);
    }
}

template <typename Number>
std::optional<Number> parseNumber(std::string_view text) {
    text = trimmed(text);
    Number value{};
    const char* end = text.data() + text.size();
    const auto [stop, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc{} || stop != end) return std::nullopt;
    if constexpr (std::is_floating_point_v<Number>) {
        if (!std::isfinite(value)) return std::nullopt;
    }
    return value;
}

/// Where a row is, for messages: "FILE:LINE: column 'NAME': ".
struct RowContext {
    const std::string& file;
    std::size_t line;
    std::span<const std::string_view> columns;

    /// Throws cw::Error "FILE:LINE: column 'NAME': what".
    [[noreturn]] void fail(std::size_t column, const std::string& what) const {
        throw Error(file + ":" + std::to_string(line) + ": column '" + std::string(columns[column]) + "'", what);
    }
    double number(std::size_t column, std::string_view text) const {
        const std::optional<double> parsed = parseNumber<double>(text);
        if (!parsed) fail(column, quoted(text) + " is not a finite number");
        return *parsed;
    }
};

/// Reads a position and quaternion (w, x, y, z order of `wxyz`'s fields) into `pose`.
void parsePose(const RowContext& row, const std::array<std::size_t, 3>& positionColumns,
               const std::array<std::size_t, 4>& wxyzColumns, std::span<const std::string_view> fields, Pose& pose) {
    for (int i = 0; i < 3; ++i) pose.position_m[i] = row.number(positionColumns[i], fields[positionColumns[i]]);
    double wxyz[4];
    for (int i = 0; i < 4; ++i) wxyz[i] = row.number(wxyzColumns[i], fields[wxyzColumns[i]]);
    const double norm2 = wxyz[0] * wxyz[0] + wxyz[1] * wxyz[1] + wxyz[2] * wxyz[2] + wxyz[3] * wxyz[3];
    const double norm = std::sqrt(norm2);
    if (!(std::abs(norm - 1.0) <= kQuaternionTolerance)) {
        std::ostringstream what;
        what << "quaternion (w x y z) " << wxyz[0] << ' ' << wxyz[1] << ' ' << wxyz[2] << ' ' << wxyz[3]
             << " has norm " << norm << ", not 1";
        row.fail(wxyzColumns[0], what.str());
    }
    const double scale = std::abs(norm2 - 1.0) <= kExactlyUnit ? 1.0 : 1.0 / norm;
    pose.orientation = glm::dquat(wxyz[0] * scale, wxyz[1] * scale, wxyz[2] * scale, wxyz[3] * scale);
}

void parseCitywallRow(const RowContext& row, std::span<const std::string_view> fields, ReplayRecord& record) {
    TrackerSample& sample = record.sample;
    sample.deviceTime_s = row.number(0, fields[0]);
    record.target = std::string(fields[1]);
    if (record.target.empty()) row.fail(1, "empty target name");

    const auto poseFields = fields.subspan(2, 7);
    const auto empty = std::count_if(poseFields.begin(), poseFields.end(), [](std::string_view f) { return trimmed(f).empty(); });
    if (empty == 7) {
        sample.hasPose = false;
    } else if (empty != 0) {
        const auto first = std::find_if(poseFields.begin(), poseFields.end(), [](std::string_view f) { return trimmed(f).empty(); });
        row.fail(2 + static_cast<std::size_t>(first - poseFields.begin()),
                 "empty, but the row has other pose fields (give all seven or none)");
    } else {
        parsePose(row, {2, 3, 4}, {5, 6, 7, 8}, fields, sample.pose);
        sample.hasPose = true;
    }

    if (!trimmed(fields[9]).empty()) {
        const std::optional<std::uint32_t> buttons = parseNumber<std::uint32_t>(fields[9]);
        if (!buttons) row.fail(9, quoted(fields[9]) + " is not an unsigned 32-bit bitmask");
        sample.buttons = *buttons;
    }

    std::size_t count = 0;
    for (const std::string_view token : split(trimmed(fields[10]), ' ')) {
        if (token.empty()) continue;
        if (count == kMaxAxes) row.fail(10, "more than " + std::to_string(kMaxAxes) + " axes");
        const std::optional<float> axis = parseNumber<float>(token);
        if (!axis) row.fail(10, quoted(token) + " is not a finite number");
        if (*axis < -1.0f || *axis > 1.0f) row.fail(10, "axis value " + std::string(token) + " is outside [-1, 1]");
        sample.axes[count++] = *axis;
    }
    sample.axisCount = static_cast<std::uint8_t>(count);
}

void parseMocapRow(const RowContext& row, std::span<const std::string_view> fields, ReplayRecord& record) {
    const std::optional<std::int64_t> time_ns = parseNumber<std::int64_t>(fields[0]);
    if (!time_ns) row.fail(0, quoted(fields[0]) + " is not an integer number of nanoseconds");
    // Whole seconds and the rest apart: 1.6e18 ns does not fit a double's 53 bits, its seconds do.
    constexpr std::int64_t kNanosecondsPerSecond = 1'000'000'000;
    record.sample.deviceTime_s = static_cast<double>(*time_ns / kNanosecondsPerSecond) +
                                 static_cast<double>(*time_ns % kNanosecondsPerSecond) * 1e-9;
    record.sample.hasPose = true;
    parsePose(row, {1, 2, 3}, {7, 4, 5, 6}, fields, record.sample.pose);
}

/// The format a header line announces; throws cw::Error "WHERE: unknown header ..." otherwise.
ReplayFormat formatOfHeader(std::string_view header, const std::string& where) {
    if (header == kReplayCsvHeader) return ReplayFormat::Citywall;
    if ((header.substr(0, 1) == "#" ? trimmed(header.substr(1)) : header) == kMocapCsvHeader) return ReplayFormat::Mocap;
    constexpr std::size_t kShown = 80;
    throw Error(where, "unknown header '" + std::string(header.substr(0, kShown)) + (header.size() > kShown ? "...'" : "'") +
                           " (expected '" + std::string(kReplayCsvHeader) + "' or '" + std::string(kMocapCsvHeader) + "')");
}

std::string readWholeFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string(), std::string("cannot read: ") + std::strerror(errno));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw Error(path.string(), std::string("cannot read: ") + std::strerror(errno));
    return text;
}

void appendNumber(std::string& out, double value) {
    char buffer[32];
    out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}

void appendNumber(std::string& out, float value) {
    char buffer[32];
    out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}


}  // namespace

// ---- reading ---------------------------------------------------------------------------------

ReplayReader ReplayReader::read(const std::filesystem::path& path, std::string_view mocapTarget) {
    return parse(readWholeFile(path), path.string(), mocapTarget);
}

ReplayReader ReplayReader::parse(std::string_view text, std::string_view sourceName, std::string_view mocapTarget) {
    const std::filesystem::path path(sourceName);
    const std::string file(sourceName);
    std::string_view rest = text;
    if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // a UTF-8 byte order mark

    ReplayReader reader;
    reader.m_path = path;
    std::size_t lineNumber = 0;
    bool haveHeader = false;
    while (!rest.empty()) {
        const std::size_t end = rest.find('\n');
        std::string_view line = rest.substr(0, end);
        rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
        ++lineNumber;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

        if (!haveHeader) {
            reader.m_format = formatOfHeader(trimmed(line), file + ":" + std::to_string(lineNumber));
            haveHeader = true;
            continue;
        }
        if (trimmed(line).empty()) continue;

        const bool mocap = reader.m_format == ReplayFormat::Mocap;
        const std::span<const std::string_view> columns =
            mocap ? std::span<const std::string_view>(kMocapColumns) : std::span<const std::string_view>(kCitywallColumns);
        const std::vector<std::string_view> fields = split(line, ',');
        if (fields.size() != columns.size())
            throw Error(file + ":" + std::to_string(lineNumber),
                        std::to_string(fields.size()) + " columns, expected " + std::to_string(columns.size()));
        const RowContext row{file, lineNumber, columns};
        ReplayRecord record;
        record.sample.time_s = 0.0;
        record.sample.frame = reader.m_records.size();
        if (mocap) parseMocapRow(row, fields, record);
        else parseCitywallRow(row, fields, record);
        if (mocap) record.target = mocapTarget.empty() ? path.stem().string() : std::string(mocapTarget);
        reader.m_records.push_back(std::move(record));
    }
    if (!haveHeader) throw Error(file, "empty file (expected the header '" + std::string(kReplayCsvHeader) + "')");
    return reader;
}

// ---- writing ---------------------------------------------------------------------------------

ReplayWriter ReplayWriter::create(const std::filesystem::path& destination, const Clock& clock) {
    ReplayWriter writer{AtomicFileWriter(destination), clock};
    writer.m_file.write(std::string(kReplayCsvHeader) + "\n");
    writer.m_lastFlush_s = clock.now_s();
    return writer;
}

void ReplayWriter::fail(std::string message) {
    if (m_error.empty()) m_error = "cannot write " + destination().string() + ": " + std::move(message);
}

bool ReplayWriter::write(std::string_view target, const TrackerSample& sample, double time_s) {
    if (!m_file.isOpen() || !m_error.empty()) return false;
    if (target.empty() || target.find_first_of(",\r\n") != std::string_view::npos) {
        fail("target '" + std::string(target) + "' is empty or holds a comma or line break");
        return false;
    }
    if (!std::isfinite(time_s)) {
        fail("row " + std::to_string(m_rows) + " has a non-finite time");
        return false;
    }
    std::string& line = m_line;
    line.clear();
    appendNumber(line, time_s);
    line += ',';
    line += target;
    if (sample.hasPose) {
        const glm::dvec3& p = sample.pose.position_m;
        const glm::dquat& q = sample.pose.orientation;
        for (const double value : {p.x, p.y, p.z, q.w, q.x, q.y, q.z}) {
            line += ',';
            appendNumber(line, value);
        }
    } else {
        line += ",,,,,,,";
    }
    line += ',';
    line += std::to_string(sample.buttons);
    line += ',';
    const std::size_t axisCount = std::min<std::size_t>(sample.axisCount, kMaxAxes);
    for (std::size_t i = 0; i < axisCount; ++i) {
        if (i > 0) line += ' ';
        appendNumber(line, sample.axes[i]);
    }
    line += '\n';
    // Per sample, so a write error does not throw here: it fails the writer, and commit() says why.
    try {
        m_file.write(line);
        ++m_rows;
        // Handed to the kernel about once a second, so that a crash loses little of a long session.
        const double now_s = m_clock->now_s();
        if (now_s - m_lastFlush_s >= kFlushInterval_s) {
            m_lastFlush_s = now_s;
            m_file.flush();
        }
    } catch (const Error& failure) {
        m_error = failure.what();
        return false;
    }
    return true;
}

void ReplayWriter::commit() {
    if (!m_file.isOpen() && m_error.empty()) fail("the recording was already committed or aborted");
    if (m_error.empty()) {
        try {
            m_file.commit();
            return;
        } catch (const Error& failure) {
            m_error = failure.what();
        }
    }
    abort();
    throw Error(m_error);
}

void ReplayWriter::abort() noexcept { m_file.abort(); }

// ---- playing back ----------------------------------------------------------------------------

namespace {

class ReplayDevice final : public TrackerDevice {
public:
    ReplayDevice(std::vector<ReplayRecord> records, std::uint64_t rowsPerPass, double speed, bool loop)
        : m_records(std::move(records)), m_rowsPerPass(rowsPerPass), m_clock(speed), m_loop(loop) {}

    void open() override {
        m_next = 0;
        m_pass = 0;
        m_clock.reset();  // started by the first poll, on the tracker's clock
    }

    PollStatus poll(std::chrono::milliseconds timeout, SampleSink& sink) override {
        const Clock& clock = sink.clock();
        const auto realDeadline = std::chrono::steady_clock::now() + timeout;
        const double deadline_s = clock.now_s() + std::chrono::duration<double>(timeout).count();
        if (!m_clock.started()) m_clock.start(m_records.front().sample.deviceTime_s, clock.now_s());
        bool published = false;
        for (;;) {
            if (m_next == m_records.size()) {
                if (!m_loop) return PollStatus::Finished;
                m_next = 0;
                ++m_pass;
                m_clock.start(m_records.front().sample.deviceTime_s, clock.now_s());
            }
            const ReplayRecord& record = m_records[m_next];
            const double due_s = m_clock.dueAt(record.sample.deviceTime_s);
            const double now_s = clock.now_s();
            if (due_s > now_s) {
                sink.playedUpTo(now_s);
                // Not due yet: wait for it within this poll, or come back in the next one.
                if (!detail::waitForDue(clock, std::min(due_s, deadline_s), realDeadline) || clock.now_s() < due_s)
                    return PollStatus::Ok;
            } else if (published && (now_s >= deadline_s || std::chrono::steady_clock::now() >= realDeadline)) {
                return PollStatus::Ok;  // behind (or at speed=max): the rest next poll, keeping the timeout
            }
            TrackerSample sample = record.sample;
            sample.time_s = clock.now_s();
            sample.frame = m_pass * m_rowsPerPass + record.sample.frame;
            sink.countPacket();
            sink.publish(record.target, sample);
            published = true;
            ++m_next;
        }
    }

    void close() noexcept override {}
    bool playsRecording() const noexcept override { return true; }

private:
    std::vector<ReplayRecord> m_records;
    std::uint64_t m_rowsPerPass;
    detail::PlaybackClock m_clock;
    bool m_loop;
    std::size_t m_next = 0;
    std::uint64_t m_pass = 0;
};

}  // namespace

namespace {

/// The names of `records`' targets, for a message: "a, b, c".
std::string targetList(const std::vector<ReplayRecord>& records) {
    std::set<std::string> targets;
    for (const ReplayRecord& record : records) targets.insert(record.target);
    std::string list;
    for (const std::string& name : targets) {
        if (!list.empty()) list += ", ";
        list += name;
    }
    return list;
}

}  // namespace

std::unique_ptr<TrackerDevice> makeReplayDevice(const TrackerSpec& spec) {
    if (spec.location.empty()) throw Error("replay needs a file: replay:FILE.csv");
    detail::checkKnownOptions(spec, {"speed", "loop", "target"});
    const double speed = detail::parsePlaybackSpeed(spec);
    const bool loop = detail::parseBoolOption(spec, "loop", false);
    const std::optional<std::string> target = spec.option("target");
    if (target && target->empty()) throw Error("target is empty");

    const ReplayReader reader = ReplayReader::read(spec.location, target.value_or(""));
    std::vector<ReplayRecord> records = reader.records();
    const std::uint64_t rowsPerPass = records.size();
    if (target && reader.format() == ReplayFormat::Citywall) {
        std::erase_if(records, [&](const ReplayRecord& record) { return record.target != *target; });
        if (records.empty() && !reader.records().empty())
            throw Error(spec.location + " has no rows of target '" + *target + "' (it has " +
                        targetList(reader.records()) + ")");
    }
    if (records.empty()) throw Error(spec.location + " has no rows");
    // A pass that takes no time would replay at once, forever, and spin the device thread.
    if (loop && !(records.back().sample.deviceTime_s > records.front().sample.deviceTime_s))
        throw Error(spec.location, "loop=1 needs rows that span some time (all of them are at " +
                                       std::to_string(records.front().sample.deviceTime_s) + " s)");
    return std::make_unique<ReplayDevice>(std::move(records), rowsPerPass, speed, loop);
}

}  // namespace cw::tracking
