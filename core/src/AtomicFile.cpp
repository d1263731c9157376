#include <cw/core/AtomicFile.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <random>
#include <string>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cw/core/Error.h>

namespace cw {
namespace {

constexpr std::string_view kTemporaryMarker = ".cwtmp-";
// Cut so that a legal target name never makes an illegal temporary one (NAME_MAX 255).
constexpr std::size_t kMaxNameInTemporary = 200;
constexpr std::size_t kBufferSize = 1 << 16;

std::string temporaryPrefixFor(const std::filesystem::path& path) {
    return "." + path.filename().string().substr(0, kMaxNameInTemporary) + std::string(kTemporaryMarker);
}

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
    // Random as well as the pid: two threads of one process may write the same target.
    std::random_device device;
    const std::uint64_t random = (std::uint64_t(device()) << 32) ^ device();
    char hex[17];
    const auto end = std::to_chars(hex, hex + 16, random, 16).ptr;
    std::string name = temporaryPrefixFor(path);
    name += std::to_string(::getpid());
    name += '-';
    name.append(hex, end);
    name += path.extension().string();
    return path.parent_path() / name;
}

std::filesystem::path folderOf(const std::filesystem::path& path) {
    return path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

[[noreturn]] void fail(const std::filesystem::path& path, std::string_view step, int error) {
    throw Error("cannot write " + path.string(), std::string(step) + ": " + std::strerror(error));
}

void writeAll(int fd, std::span<const std::byte> bytes, const std::filesystem::path& path) {
    std::size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail(path, "write", n < 0 ? errno : EIO);
        written += static_cast<std::size_t>(n);
    }
}

int openTemporary(const std::filesystem::path& temporary, const std::filesystem::path& path) {
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) fail(path, "open", errno);
    return fd;
}

// The temporary and whatever a library wrote beside it under the same name (SQLite journals).
void removeTemporary(const std::filesystem::path& temporary) noexcept {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    for (const char* sidecar : {"-journal", "-wal", "-shm"}) {
        std::filesystem::path side = temporary;
        side += sidecar;
        std::filesystem::remove(side, ignored);
    }
}

void syncFile(const std::filesystem::path& file, const std::filesystem::path& path) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(path, "flush", errno);
    const int synced = ::fsync(fd);
    const int error = errno;
    ::close(fd);
    if (synced != 0) fail(path, "flush", error);
}

// After a rename the folder entry must reach the disk too, or a power cut can undo the rename.
// Some file systems refuse fsync on a folder (EINVAL): the rename is then as durable as they make it.
void syncFolder(const std::filesystem::path& path) {
    const int fd = ::open(folderOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    const int synced = ::fsync(fd);
    const int error = errno;
    ::close(fd);
    if (synced != 0 && error != EINVAL && error != EROFS) fail(path, "flush folder", error);
}

void renameInto(const std::filesystem::path& temporary, const std::filesystem::path& path) {
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
        const int error = errno;
        removeTemporary(temporary);
        fail(path, "rename", error);
    }
}

bool processIsGone(std::string_view digits) noexcept {
    int pid = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
    if (ec != std::errc() || end != digits.data() + digits.size() || pid <= 0) return false;
    if (pid == ::getpid()) return false;  // ours: another thread may be writing it now
    return ::kill(pid, 0) != 0 && errno == ESRCH;
}

}  // namespace

bool isAtomicTemporaryName(std::string_view name) noexcept {
    return name.size() > kTemporaryMarker.size() + 1 && name.front() == '.' &&
           name.find(kTemporaryMarker) != std::string_view::npos;
}

std::size_t removeStaleTemporaries(const std::filesystem::path& path) noexcept {
    std::size_t removed = 0;
    try {
        const std::string prefix = temporaryPrefixFor(path);
        std::error_code error;
        for (const auto& entry : std::filesystem::directory_iterator(folderOf(path), error)) {
            const std::string name = entry.path().filename().string();
            if (!name.starts_with(prefix)) continue;
            const std::string_view rest = std::string_view(name).substr(prefix.size());
            if (!processIsGone(rest.substr(0, rest.find('-')))) continue;
            std::error_code ignored;
            if (std::filesystem::remove(entry.path(), ignored)) ++removed;
        }
    } catch (...) {
        // A folder that cannot be listed: the write itself will say what is wrong.
    }
    return removed;
}

void writeFileAtomically(const std::filesystem::path& path, std::span<const std::byte> bytes) {
    AtomicFileWriter writer(path);
    writer.write(bytes);
    writer.commit();
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view text) {
    writeFileAtomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& produce) {
    removeStaleTemporaries(path);
    const std::filesystem::path temporary = temporaryPathFor(path);
    try {
        produce(temporary);
        std::error_code error;
        if (!std::filesystem::is_regular_file(temporary, error))
            throw Error("cannot write " + path.string(), "the writer produced no file");
        syncFile(temporary, path);
    } catch (...) {
        removeTemporary(temporary);
        throw;
    }
    renameInto(temporary, path);
    removeTemporary(temporary);  // sidecars a library may have left
    syncFolder(path);
}

void writeFilesAtomically(std::span<const FileContent> files) {
    std::vector<AtomicFileWriter> writers;
    writers.reserve(files.size());
    for (const FileContent& file : files) {
        writers.emplace_back(file.path);
        writers.back().write(file.bytes);
    }
    std::string replaced;
    for (AtomicFileWriter& writer : writers) {
        try {
            writer.commit();
        } catch (const Error& error) {
            if (replaced.empty()) throw;
            throw Error(std::string(error.what()) + " (already written: " + replaced + ")");
        }
        replaced += (replaced.empty() ? "" : ", ") + writer.path().string();
    }
}

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path) : m_path(std::move(path)) {
    removeStaleTemporaries(m_path);
    m_temporary = temporaryPathFor(m_path);
    m_fd = openTemporary(m_temporary, m_path);
    m_buffer.reserve(kBufferSize);
}

AtomicFileWriter::AtomicFileWriter(AtomicFileWriter&& other) noexcept
    : m_path(std::move(other.m_path)), m_temporary(std::move(other.m_temporary)), m_fd(std::exchange(other.m_fd, -1)),
      m_buffer(std::move(other.m_buffer)), m_bytesWritten(other.m_bytesWritten) {}

AtomicFileWriter& AtomicFileWriter::operator=(AtomicFileWriter&& other) noexcept {
    if (this != &other) {
        abort();
        m_path = std::move(other.m_path);
        m_temporary = std::move(other.m_temporary);
        m_fd = std::exchange(other.m_fd, -1);
        m_buffer = std::move(other.m_buffer);
        m_bytesWritten = other.m_bytesWritten;
    }
    return *this;
}

AtomicFileWriter::~AtomicFileWriter() { abort(); }

void AtomicFileWriter::write(std::span<const std::byte> bytes) {
    if (m_fd < 0) throw Error("cannot write " + m_path.string(), "the file was already committed or aborted");
    try {
        if (m_buffer.size() + bytes.size() > kBufferSize) flushBuffer();
        if (bytes.size() >= kBufferSize) writeAll(m_fd, bytes, m_path);
        else m_buffer.insert(m_buffer.end(), bytes.begin(), bytes.end());
    } catch (...) {
        abort();
        throw;
    }
    m_bytesWritten += bytes.size();
}

void AtomicFileWriter::write(std::string_view text) { write(std::as_bytes(std::span(text.data(), text.size()))); }

void AtomicFileWriter::flushBuffer() {
    writeAll(m_fd, m_buffer, m_path);
    m_buffer.clear();
}

void AtomicFileWriter::flush() {
    if (m_fd < 0) return;
    try {
        flushBuffer();
    } catch (...) {
        abort();
        throw;
    }
}

void AtomicFileWriter::commit() {
    if (m_fd < 0) throw Error("cannot write " + m_path.string(), "the file was already committed or aborted");
    try {
        flushBuffer();
        if (::fsync(m_fd) != 0) fail(m_path, "flush", errno);
        const int fd = std::exchange(m_fd, -1);
        if (::close(fd) != 0) fail(m_path, "close", errno);
    } catch (...) {
        abort();
        throw;
    }
    renameInto(m_temporary, m_path);
    m_temporary.clear();
    syncFolder(m_path);
}

void AtomicFileWriter::abort() noexcept {
    if (m_fd >= 0) ::close(std::exchange(m_fd, -1));
    if (!m_temporary.empty()) removeTemporary(std::exchange(m_temporary, {}));
    m_buffer.clear();
}

}  // namespace cw
