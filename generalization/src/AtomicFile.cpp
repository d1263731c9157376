#include <cw/generalization/AtomicFile.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <unistd.h>

namespace cw::generalization {
namespace {

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
    // Beside the target so the rename stays on one file system; random so concurrent writers don't collide.
    // The name is cut so that a legal target name never makes an illegal temporary one (NAME_MAX 255).
    constexpr std::size_t kMaxStem = 200;
    std::random_device device;
    std::string name = ".";
    name += path.filename().string().substr(0, kMaxStem);
    name += ".tmp";
    name += std::to_string(::getpid());
    name += '-';
    name += std::to_string(device());
    return path.parent_path() / name;
}

[[noreturn]] void fail(const std::filesystem::path& path, const char* step, int error) {
    throw std::runtime_error("cannot write " + path.string() + ": " + step + ": " + std::strerror(error));
}

void commit(const std::filesystem::path& temporary, const std::filesystem::path& path) {
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) {
        std::filesystem::remove(temporary, error);
        throw std::runtime_error("cannot write " + path.string() + ": rename: " + error.message());
    }
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& path, std::span<const std::byte> bytes) {
    const std::filesystem::path temporary = temporaryPathFor(path);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(path, "open", errno);
    std::size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int error = n < 0 ? errno : EIO;
            ::close(fd);
            ::unlink(temporary.c_str());
            fail(path, "write", error);
        }
        written += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
        const int error = errno;
        ::unlink(temporary.c_str());
        fail(path, "flush", error);
    }
    commit(temporary, path);
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view text) {
    writeFileAtomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& produce) {
    const std::filesystem::path temporary = temporaryPathFor(path);
    try {
        produce(temporary);
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw;
    }
    if (!std::filesystem::exists(temporary)) {
        throw std::runtime_error("cannot write " + path.string() + ": the writer produced no file");
    }
    commit(temporary, path);
}

}  // namespace cw::generalization
