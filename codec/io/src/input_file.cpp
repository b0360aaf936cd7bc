// InputFile and the reads of file.hpp: opening without following links or blocking, beneath a
// root when asked, and bounded reads from the open descriptor.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <string>
#include <utility>
#include <vector>

#include "file_errors.hpp"
#include "pmc/io/file.hpp"

namespace pmc::io {

namespace {

using detail::quoted;
using detail::system_error;

// Closes a descriptor on every path out of a function, unless released.
class Descriptor {
  public:
    explicit Descriptor(int fd = -1) : m_fd(fd) {}
    ~Descriptor() {
        if (m_fd >= 0)
            ::close(m_fd);
    }
    Descriptor(Descriptor&& other) noexcept : m_fd(std::exchange(other.m_fd, -1)) {}
    Descriptor& operator=(Descriptor&& other) noexcept {
        std::swap(m_fd, other.m_fd);
        return *this;
    }
    int get() const { return m_fd; }
    int release() { return std::exchange(m_fd, -1); }

  private:
    int m_fd;
};

const char* kind_of(mode_t mode) {
    if (S_ISREG(mode))
        return "a regular file";
    if (S_ISLNK(mode))
        return "a symbolic link (pmc does not follow links)";
    if (S_ISDIR(mode))
        return "a directory";
    if (S_ISFIFO(mode))
        return "a FIFO";
    if (S_ISSOCK(mode))
        return "a socket";
    if (S_ISCHR(mode) || S_ISBLK(mode))
        return "a device";
    return "of an unknown type";
}

// "'path' is not a regular file: it is a FIFO"
Error not_a(const char* wanted, const std::filesystem::path& path, mode_t mode) {
    return make_error(ErrorCode::io_error,
                      quoted(path) + " is not " + wanted + ": it is " + kind_of(mode));
}

Error not_regular(const std::filesystem::path& path, mode_t mode) {
    return not_a("a regular file", path, mode);
}

// One step of the walk beneath a root: directory `name` inside `dir`, never through a link.
Result<Descriptor> open_directory_step(const Descriptor& dir, const std::string& name,
                                       const std::filesystem::path& shown) {
    if (name.empty() || name == "." || name == "..") {
        return make_error(ErrorCode::io_error,
                          quoted(shown) + ": a path below the root may not use '.' or '..'");
    }
    Descriptor next(
        ::openat(dir.get(), name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (next.get() >= 0)
        return next;
    const int error_number = errno;
    struct stat info {};
    if ((error_number == ELOOP || error_number == ENOTDIR) &&
        ::fstatat(dir.get(), name.c_str(), &info, AT_SYMLINK_NOFOLLOW) == 0) {
        return not_a("a directory", shown, info.st_mode);
    }
    return system_error("cannot open the directory", shown, error_number);
}

struct Parent {
    Descriptor dir;
    std::string name;  // of the file inside dir
};

// The directory holding the file, open, and the file's name in it. Beneath a root the walk
// starts at the root and takes one component at a time.
Result<Parent> open_parent(const std::filesystem::path& path, const OpenOptions& options) {
    if (options.beneath.empty()) {
        const std::filesystem::path parent =
            path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
        Descriptor dir(::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
        if (dir.get() < 0)
            return system_error("cannot open", path, errno);
        return Parent{std::move(dir), path.filename().string()};
    }
    const std::optional<std::filesystem::path> relative = relative_within(path, options.beneath);
    if (!relative) {
        return make_error(ErrorCode::io_error,
                          quoted(path) + " is not below " + quoted(options.beneath));
    }
    Descriptor dir(
        ::open(options.beneath.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (dir.get() < 0)
        return system_error("cannot open the directory", options.beneath, errno);
    std::filesystem::path walked = options.beneath;
    std::string name;
    for (const std::filesystem::path& component : *relative) {
        if (!name.empty()) {
            walked /= name;
            PMC_TRY_ASSIGN(dir, open_directory_step(dir, name, walked));
        }
        name = component.string();
    }
    if (name == "." || name == "..") {
        return make_error(ErrorCode::io_error,
                          quoted(path) + ": a path below the root may not use '.' or '..'");
    }
    return Parent{std::move(dir), std::move(name)};
}

std::int64_t mtime_ns_of(const struct stat& info) {
    return static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1'000'000'000 + info.st_mtim.tv_nsec;
}

}  // namespace

Result<InputFile> InputFile::open(const std::filesystem::path& path, const OpenOptions& options) {
    const std::string file_name = path.filename().string();
    if (file_name.empty() || file_name == "." || file_name == "..") {
        return make_error(ErrorCode::invalid_argument, quoted(path) + " is not a file name");
    }
    PMC_TRY_ASSIGN(Parent parent, open_parent(path, options));
    // A look before opening, so a FIFO or a device is never opened at all; the look at the
    // descriptor below is the one that counts.
    struct stat info {};
    if (::fstatat(parent.dir.get(), parent.name.c_str(), &info, AT_SYMLINK_NOFOLLOW) != 0)
        return system_error("cannot open", path, errno);
    const bool link_allowed = options.links == Links::follow && options.beneath.empty();
    if (!S_ISREG(info.st_mode) && !(S_ISLNK(info.st_mode) && link_allowed))
        return not_regular(path, info.st_mode);
    const int flags = O_RDONLY | O_NONBLOCK | O_CLOEXEC | (link_allowed ? 0 : O_NOFOLLOW);
    Descriptor file(::openat(parent.dir.get(), parent.name.c_str(), flags));
    if (file.get() < 0) {
        return errno == ELOOP ? not_regular(path, S_IFLNK)
                              : system_error("cannot open", path, errno);
    }
    if (::fstat(file.get(), &info) != 0)
        return system_error("cannot stat", path, errno);
    if (!S_ISREG(info.st_mode))
        return not_regular(path, info.st_mode);
    const FileInfo file_info{static_cast<std::uint64_t>(info.st_size), mtime_ns_of(info)};
    return InputFile(file.release(), file_info, path);
}

InputFile::InputFile(InputFile&& other) noexcept
    : m_fd(std::exchange(other.m_fd, -1)), m_info(other.m_info), m_path(std::move(other.m_path)) {}

InputFile& InputFile::operator=(InputFile&& other) noexcept {
    std::swap(m_fd, other.m_fd);
    std::swap(m_info, other.m_info);
    std::swap(m_path, other.m_path);
    return *this;
}

InputFile::~InputFile() {
    if (m_fd >= 0)
        ::close(m_fd);
}

Result<std::uint64_t> InputFile::read_at(std::uint64_t offset, std::span<std::uint8_t> out) const {
    std::uint64_t done = 0;
    while (done < out.size()) {
        const ssize_t got =
            ::pread(m_fd, out.data() + done, out.size() - done, static_cast<off_t>(offset + done));
        if (got < 0) {
            if (errno == EINTR)
                continue;
            return system_error("cannot read", m_path, errno);
        }
        if (got == 0)
            break;
        done += static_cast<std::uint64_t>(got);
    }
    return done;
}

Result<FileBytes> InputFile::read_all(std::uint64_t max_bytes, const HeadCheck& check) const {
    const std::uint64_t size = m_info.size;
    if (size > max_bytes) {
        return make_error(ErrorCode::limit_exceeded,
                          quoted(m_path) + " is " + std::to_string(size) +
                              " bytes, over the limit of " + std::to_string(max_bytes) +
                              " bytes on a file read (--max-file-bytes)");
    }
    PMC_TRY_ASSIGN(FileBytes bytes, FileBytes::allocate(static_cast<std::size_t>(size), m_path));
    const auto changed = [&] {
        return make_error(ErrorCode::io_error,
                          quoted(m_path) + " changed size while it was being read");
    };
    const auto fill = [&](std::size_t from, std::size_t to) -> Status {
        const std::span<std::uint8_t> target(reinterpret_cast<std::uint8_t*>(bytes.data()) + from,
                                             to - from);
        PMC_TRY_ASSIGN(const std::uint64_t got, read_at(from, target));
        return got == target.size() ? Status{} : Status{changed()};
    };
    const std::size_t head = static_cast<std::size_t>(std::min<std::uint64_t>(size, k_head_bytes));
    PMC_TRY(fill(0, head));
    if (check)
        PMC_TRY(check(bytes.view().substr(0, head), size));
    PMC_TRY(fill(head, bytes.size()));
    // One byte beyond the size fstat gave notices a file that grew meanwhile.
    std::uint8_t extra = 0;
    PMC_TRY_ASSIGN(const std::uint64_t beyond, read_at(size, std::span<std::uint8_t>(&extra, 1)));
    if (beyond != 0)
        return changed();
    return bytes;
}

Status InputFile::for_each_block(
    const std::function<void(std::span<const std::uint8_t>)>& visit) const {
    std::vector<std::uint8_t> block(64 * 1024);
    for (std::uint64_t offset = 0;;) {
        PMC_TRY_ASSIGN(const std::uint64_t got, read_at(offset, block));
        if (got == 0)
            return {};
        visit(std::span<const std::uint8_t>(block.data(), static_cast<std::size_t>(got)));
        offset += got;
    }
}

Result<FileBytes> read_file(const std::filesystem::path& path, std::uint64_t max_bytes,
                            const OpenOptions& options) {
    PMC_TRY_ASSIGN(const InputFile file, InputFile::open(path, options));
    return file.read_all(max_bytes);
}

Result<std::vector<std::uint8_t>> read_leading_bytes(const std::filesystem::path& path,
                                                     std::uint64_t limit,
                                                     const OpenOptions& options) {
    PMC_TRY_ASSIGN(const InputFile file, InputFile::open(path, options));
    // The size at open bounds the buffer; a file that grew since is read up to that size.
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(std::min(limit, file.info().size)));
    PMC_TRY_ASSIGN(const std::uint64_t got, file.read_at(0, bytes));
    bytes.resize(static_cast<std::size_t>(got));
    return bytes;
}

Result<FileInfo> regular_file_info(const std::filesystem::path& path) {
    struct stat info {};
    if (::lstat(path.c_str(), &info) != 0)
        return system_error("cannot stat", path, errno);
    if (!S_ISREG(info.st_mode))
        return not_regular(path, info.st_mode);
    return FileInfo{static_cast<std::uint64_t>(info.st_size), mtime_ns_of(info)};
}

}  // namespace pmc::io
