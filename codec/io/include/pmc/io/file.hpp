#pragma once
// The file layer: every file pmc reads or writes goes through here (mesh files, streams, the
// daemon's configuration, command outputs), so these rules hold everywhere:
//
//   Opening never follows a symbolic link and never blocks. The file is looked at with
//   lstat-like semantics first (so a FIFO or a device is refused without being opened), then
//   opened with O_NOFOLLOW | O_NONBLOCK and checked again on the descriptor, which is what
//   counts: a symbolic link or a FIFO renamed over the file between the two looks is refused,
//   never followed and never waited on. Anything but a regular file is an error.
//
//   Opening beneath a root (OpenOptions::beneath) walks the path from the root one directory
//   at a time, refusing `.`, `..` and symbolic links at every level: a watched tree cannot lead
//   the reader out of itself, whatever is renamed inside it meanwhile.
//
//   Whole-file reads are bounded: a file over the caller's byte limit is refused before any of
//   it is read, and a head check sees the first bytes and the file's size before the rest is
//   read (so a header that claims more than the file holds costs no memory).
//
//   Writes are atomic and durable: a temporary file beside the target (same directory, so the
//   rename cannot cross file systems), fsync, rename over the target, fsync of the directory.
//   A failure leaves the target as it was and removes the temporary.
//
// Errors name the file (as it is; whatever shows them applies printable(), printable.hpp) and
// the system's reason: not_found (ENOENT), no_space (ENOSPC, EDQUOT), limit_exceeded (over the
// byte limit), io_error for everything else.
// Thread-safety: everything here may be called concurrently; an InputFile is one descriptor,
// used by one thread at a time.

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pmc/codec/status.hpp"

namespace pmc::io {

// What pmc add and pmcd read at most of one file unless configured otherwise (--max-file-bytes,
// max_file_bytes): 2 GiB. Every byte read is held while the file is parsed, and encoding takes
// several times more, per mesh in flight; a larger scan needs the limit raised knowingly.
inline constexpr std::uint64_t k_default_max_file_bytes = std::uint64_t{2} << 30;

enum class Links {
    refuse,  // the file itself must not be a symbolic link (the default)
    follow,  // its last component may be one: an administrator's configuration file (never
             // beneath a root, where no link is followed)
};

struct OpenOptions {
    Links links = Links::refuse;
    // When set, the path must lie below this directory and is opened through it, component by
    // component, refusing `.`, `..` and symbolic links (see above). Empty: opened as named.
    std::filesystem::path beneath;
};

struct FileInfo {
    std::uint64_t size = 0;
    std::int64_t mtime_ns = 0;  // nanoseconds since the epoch (st_mtim)
};

// A whole file's bytes in one private anonymous mapping. Large buffers ask for transparent
// huge pages: the parser touches every byte, and faulting in 4 KiB pages one by one costs more
// than the read on virtual machines. Pages are only faulted in as they are filled, so a buffer
// reserved for a file that is refused after its head costs the head's pages.
class FileBytes {
  public:
    FileBytes() = default;
    ~FileBytes();
    FileBytes(FileBytes&& other) noexcept;
    FileBytes& operator=(FileBytes&& other) noexcept;
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;

    // Maps room for `size` bytes; limit_exceeded naming `path` when the memory is not there.
    static Result<FileBytes> allocate(std::size_t size, const std::filesystem::path& path);

    std::string_view view() const { return {m_data, m_size}; }
    std::span<const std::uint8_t> bytes() const {
        return {reinterpret_cast<const std::uint8_t*>(m_data), m_size};
    }
    char* data() { return m_data; }
    std::size_t size() const { return m_size; }

  private:
    void release() noexcept;

    void* m_mapping = nullptr;
    std::size_t m_mapping_size = 0;
    char* m_data = nullptr;
    std::size_t m_size = 0;
};

// Sees the first bytes of a file (up to k_head_bytes, all of a smaller file) and the file's
// size before the rest is read; an error stops the read.
using HeadCheck = std::function<Status(std::string_view head, std::uint64_t file_size)>;
inline constexpr std::size_t k_head_bytes = 64 * 1024;

// One regular file, open for reading (see the rules above).
class InputFile {
  public:
    static Result<InputFile> open(const std::filesystem::path& path,
                                  const OpenOptions& options = {});

    InputFile(InputFile&& other) noexcept;
    InputFile& operator=(InputFile&& other) noexcept;
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;
    ~InputFile();

    // Size and mtime from the descriptor at open: they describe the bytes this file reads.
    const FileInfo& info() const { return m_info; }
    const std::filesystem::path& path() const { return m_path; }

    // Reads into `out` from `offset` until it is full or the file ends; returns how many bytes
    // were read (fewer than asked only at the end of the file). Never reads past `out`.
    Result<std::uint64_t> read_at(std::uint64_t offset, std::span<std::uint8_t> out) const;

    // The whole file: limit_exceeded before reading anything when it is larger than
    // `max_bytes`; then the head, `check` (when given), the rest. io_error when the file
    // changes size while it is read (a reader must never see half a write).
    Result<FileBytes> read_all(std::uint64_t max_bytes, const HeadCheck& check = {}) const;

    // Hands the file's bytes to `visit` in blocks of at most 64 KiB, from the start to the end:
    // for hashing, in constant memory.
    Status for_each_block(const std::function<void(std::span<const std::uint8_t>)>& visit) const;

  private:
    InputFile(int fd, FileInfo info, std::filesystem::path path)
        : m_fd(fd), m_info(info), m_path(std::move(path)) {}

    int m_fd = -1;
    FileInfo m_info;
    std::filesystem::path m_path;
};

// InputFile::open(path).read_all(max_bytes): the whole file.
Result<FileBytes> read_file(const std::filesystem::path& path,
                            std::uint64_t max_bytes = k_default_max_file_bytes,
                            const OpenOptions& options = {});

// The first min(limit, size) bytes of a file (all of it with the default limit).
Result<std::vector<std::uint8_t>> read_leading_bytes(const std::filesystem::path& path,
                                                     std::uint64_t limit = UINT64_MAX,
                                                     const OpenOptions& options = {});

// lstat(): size and mtime of a regular file, without opening it or following a link.
// not_found when missing, io_error for anything that is not a regular file.
Result<FileInfo> regular_file_info(const std::filesystem::path& path);

struct AtomicWriteOptions {
    mode_t mode = 0666;  // of the new file, before the umask
    // Fault injection for tests: called once the temporary file is written and fsynced, before
    // the rename. An error returned here aborts the write with that error and leaves the
    // temporary file behind, exactly as a crash at that point would.
    std::function<Status(const std::filesystem::path& temporary)> before_rename;
};

// Writes `bytes` atomically and durably to `path` (see above).
Status write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes,
                             const AtomicWriteOptions& options = {});
Status write_file_atomically(const std::filesystem::path& path, std::string_view bytes,
                             const AtomicWriteOptions& options = {});

// Whether a file name is one of the temporary names write_file_atomically() gives: hidden,
// with ".tmp-" in it. A temporary still there was left by an interrupted write.
bool is_temporary_name(std::string_view file_name);

// fsync() of a directory: makes the renames and removals in it durable.
Status sync_directory(const std::filesystem::path& directory);

// Removes a file; one that is already gone is not an error.
Status remove_file(const std::filesystem::path& path);

// Whether `path` is `directory` or lies below it, comparing the normalized absolute forms
// lexically (no file system access; `..` cannot climb out). The one containment rule of pmc.
bool is_within(const std::filesystem::path& path, const std::filesystem::path& directory);

// `path` relative to `directory` ("a/b.obj") when is_within() and not the directory itself;
// nullopt otherwise.
std::optional<std::filesystem::path> relative_within(const std::filesystem::path& path,
                                                     const std::filesystem::path& directory);

}  // namespace pmc::io
