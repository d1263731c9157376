#pragma once
/// \file
/// Writing files so that a reader (or the next run after a crash, a full disk or `kill -9`) sees
/// the old content or the whole new content, never a part. The only place in citywall that
/// writes an output file.
///
///     cw::writeFileAtomically("out/report.json", json.dump(2));
///     cw::AtomicFileWriter recording("session.csv");    // streamed, committed at the end
///     recording.write(row); ...; recording.commit();
///
/// How: the bytes go to a temporary beside the target (same folder, so the rename is atomic),
/// named `.<target name>.cwtmp-<pid>-<random><extension>`; it is fsynced, renamed over the target
/// and the folder is fsynced, so the rename itself survives a power cut. A writer that dies before
/// the rename leaves its temporary behind: the next write of the same target removes every
/// temporary of that target whose process is gone.
///
/// Every failure throws cw::Error naming the target and the step ("open", "write", "flush",
/// "rename"); the temporary is removed and the target is left as it was.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

namespace cw {

void writeFileAtomically(const std::filesystem::path& path, std::span<const std::byte> bytes);
void writeFileAtomically(const std::filesystem::path& path, std::string_view text);

/// For writers that insist on a path of their own (cairo, tinygltf, GDAL, OpenImageIO):
/// `produce` writes the temporary it is given (same extension as `path`, so that writers that pick
/// the format by extension pick the right one); it is then fsynced and renamed over `path`. On an
/// exception from `produce` the temporary (and any sidecar such as a SQLite journal) is removed.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& temporary)>& produce);

/// Streams a file into place: bytes go to the temporary as they come; commit() makes it the
/// target. Destroyed without commit() (an exception, an aborted recording), it removes the
/// temporary and leaves the target untouched. Move-only; one thread at a time.
class AtomicFileWriter {
public:
    /// Opens the temporary for `path`. \throws cw::Error when it cannot.
    explicit AtomicFileWriter(std::filesystem::path path);
    AtomicFileWriter(AtomicFileWriter&& other) noexcept;
    AtomicFileWriter& operator=(AtomicFileWriter&& other) noexcept;
    AtomicFileWriter(const AtomicFileWriter&) = delete;
    AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
    ~AtomicFileWriter();

    /// Appends. \throws cw::Error naming the target (disk full, I/O error).
    void write(std::span<const std::byte> bytes);
    void write(std::string_view text);
    /// Hands what was written so far to the kernel (no fsync): a crash then loses at most what
    /// came after, but the target still appears only at commit().
    void flush();
    /// fsync, rename over the target, fsync the folder. \throws cw::Error; the writer is then
    /// closed either way.
    void commit();
    /// Drops the temporary; the target stays as it was. Idempotent.
    void abort() noexcept;

    bool isOpen() const noexcept { return m_fd >= 0; }
    const std::filesystem::path& path() const noexcept { return m_path; }
    std::size_t bytesWritten() const noexcept { return m_bytesWritten; }

private:
    void flushBuffer();

    std::filesystem::path m_path;
    std::filesystem::path m_temporary;
    int m_fd = -1;
    std::vector<std::byte> m_buffer;
    std::size_t m_bytesWritten = 0;
};

/// Writes several files so that each one is whole: all temporaries first, then the renames in the
/// order given (write the file others refer to last). A failure before the first rename leaves
/// every target untouched; one during the renames names which targets were already replaced.
struct FileContent {
    std::filesystem::path path;
    std::string_view bytes;
};
void writeFilesAtomically(std::span<const FileContent> files);

/// The temporaries a dead writer left for `path` (their process is gone), removed; returns how
/// many. Every write above calls it first; exposed for tests and for `--force` cleanups.
std::size_t removeStaleTemporaries(const std::filesystem::path& path) noexcept;

/// Whether `name` is the file name of one of our temporaries (for tools that list outputs).
bool isAtomicTemporaryName(std::string_view name) noexcept;

}  // namespace cw
