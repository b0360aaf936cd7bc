#include "output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

namespace pmc::cli {

namespace {

Error system_error(const std::string& what, const std::filesystem::path& path, int error) {
    return make_error(ErrorCode::io_error,
                      path.string() + ": " + what + ": " + std::strerror(error));
}

// ".<name>.tmp-<pid>-<n>" beside the target: hidden, and unique within and across processes.
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
    static std::atomic<unsigned> counter{0};
    const std::string name = "." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                             "-" + std::to_string(counter++);
    return path.parent_path() / name;
}

Status write_all(int fd, std::span<const std::uint8_t> bytes, const std::filesystem::path& path) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t written = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (written < 0) {
            if (errno == EINTR)
                continue;
            return system_error("cannot write", path, errno);
        }
        done += static_cast<std::size_t>(written);
    }
    return {};
}

// Writes, flushes and closes the temporary file; fd is closed whatever happens. Errors name the
// target, `path`.
Status fill_temporary(int fd, std::span<const std::uint8_t> bytes,
                      const std::filesystem::path& path) {
    Status written = write_all(fd, bytes, path);
    if (written.ok() && ::fsync(fd) != 0)
        written = system_error("cannot flush to disk", path, errno);
    if (::close(fd) != 0 && written.ok())
        written = system_error("cannot close", path, errno);
    return written;
}

}  // namespace

Status write_file_atomically(const std::filesystem::path& path,
                             std::span<const std::uint8_t> bytes) {
    if (path.filename().empty()) {
        return make_error(ErrorCode::invalid_argument, path.string() + ": not a file name");
    }
    const std::filesystem::path temporary = temporary_beside(path);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0)
        return system_error("cannot create the temporary file " + temporary.filename().string(),
                            path, errno);
    if (Status filled = fill_temporary(fd, bytes, path); !filled.ok()) {
        ::unlink(temporary.c_str());
        return filled;
    }
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
        const int error = errno;
        ::unlink(temporary.c_str());
        return system_error("cannot rename the temporary file into place", path, error);
    }
    return {};
}

Status write_file_atomically(const std::filesystem::path& path, std::string_view text) {
    return write_file_atomically(
        path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                            text.size()));
}

}  // namespace pmc::cli
