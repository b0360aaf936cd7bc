// Atomic, durable writes (file.hpp): temporary file, fsync, rename, fsync of the directory.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <string>

#include "file_errors.hpp"
#include "pmc/io/file.hpp"

namespace pmc::io {

namespace {

using detail::quoted;
using detail::system_error;

constexpr std::string_view k_temporary_marker = ".tmp-";
// Room for the marker, the pid and the counter within NAME_MAX (255).
constexpr std::size_t k_max_name_in_temporary = 200;

// ".<name>.tmp-<pid>-<n>" beside the target: hidden, and unique within and across processes.
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
    static std::atomic<unsigned> counter{0};
    std::string name = ".";
    name.append(path.filename().string().substr(0, k_max_name_in_temporary))
        .append(k_temporary_marker)
        .append(std::to_string(::getpid()))
        .append("-")
        .append(std::to_string(counter.fetch_add(1)));
    return path.parent_path() / name;
}

Status write_all(int fd, std::span<const std::uint8_t> bytes, const std::filesystem::path& path) {
    while (!bytes.empty()) {
        const ssize_t written = ::write(fd, bytes.data(), bytes.size());
        if (written < 0) {
            if (errno == EINTR)
                continue;
            return system_error("cannot write", path, errno);
        }
        bytes = bytes.subspan(static_cast<std::size_t>(written));
    }
    return {};
}

// Writes, flushes and closes the temporary file; fd is closed whatever happens. Errors name the
// target, `path`, which is the file the caller knows.
Status fill_temporary(int fd, std::span<const std::uint8_t> bytes,
                      const std::filesystem::path& path) {
    Status written = write_all(fd, bytes, path);
    if (written.ok() && ::fsync(fd) != 0)
        written = system_error("cannot flush to disk", path, errno);
    // close() can report a failed deferred write (NFS, quotas).
    if (::close(fd) != 0 && written.ok())
        written = system_error("cannot close", path, errno);
    return written;
}

}  // namespace

Status write_file_atomically(const std::filesystem::path& path, std::span<const std::uint8_t> bytes,
                             const AtomicWriteOptions& options) {
    const std::string name = path.filename().string();
    if (name.empty() || name == "." || name == "..")
        return make_error(ErrorCode::invalid_argument, quoted(path) + " is not a file name");
    const std::filesystem::path temporary = temporary_beside(path);
    // O_EXCL | O_NOFOLLOW: never through something already there under the temporary name.
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                          options.mode);
    if (fd < 0)
        return system_error("cannot create a temporary file beside", path, errno);
    if (Status filled = fill_temporary(fd, bytes, path); !filled.ok()) {
        (void)remove_file(temporary);
        return filled;
    }
    if (options.before_rename)
        PMC_TRY(options.before_rename(temporary));
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
        const int error_number = errno;
        (void)remove_file(temporary);
        return system_error("cannot rename the temporary file to", path, error_number);
    }
    // The rename is durable only once the directory entry is on disk.
    return sync_directory(path.has_parent_path() ? path.parent_path() : std::filesystem::path("."));
}

Status write_file_atomically(const std::filesystem::path& path, std::string_view bytes,
                             const AtomicWriteOptions& options) {
    return write_file_atomically(
        path,
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                      bytes.size()),
        options);
}

bool is_temporary_name(std::string_view file_name) {
    return file_name.starts_with('.') &&
           file_name.find(k_temporary_marker) != std::string_view::npos;
}

Status sync_directory(const std::filesystem::path& directory) {
    const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return system_error("cannot open the directory", directory, errno);
    const int rc = ::fsync(fd);
    const int error_number = errno;
    ::close(fd);
    if (rc != 0)
        return system_error("cannot flush the directory", directory, error_number);
    return {};
}

Status remove_file(const std::filesystem::path& path) {
    if (::unlink(path.c_str()) != 0 && errno != ENOENT)
        return system_error("cannot remove", path, errno);
    return {};
}

}  // namespace pmc::io
