#include "file_io.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>

namespace pmc::io::detail {

namespace {

constexpr std::size_t k_huge_page = std::size_t{2} << 20;

// "'path'" (built by appending: GCC 12 misreports `"'" + std::string&&` under -Wrestrict).
std::string quoted(const std::filesystem::path& path) {
    std::string text = "'";
    text += path.string();
    text += "'";
    return text;
}

Error io_error(const std::string& what, const std::filesystem::path& path, int error_number) {
    return make_error(ErrorCode::io_error,
                      what + " " + quoted(path) + ": " + std::strerror(error_number));
}

// Closes a descriptor on every path out of a function.
class FileDescriptor {
  public:
    explicit FileDescriptor(int fd) : m_fd(fd) {}
    ~FileDescriptor() { close(); }
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;

    int get() const { return m_fd; }
    // Returns 0 or the errno of a failed close (which can report a failed deferred write).
    int close() {
        if (m_fd < 0)
            return 0;
        const int result = ::close(m_fd);
        m_fd = -1;
        return result == 0 ? 0 : errno;
    }

  private:
    int m_fd;
};

std::filesystem::path temporary_path_for(const std::filesystem::path& path, int attempt) {
    static std::atomic<unsigned> counter{0};
    // A hidden name nobody else uses: pid, a per-process counter, the attempt.
    std::string name = ".";
    name.append(path.filename().string())
        .append(".tmp-")
        .append(std::to_string(::getpid()))
        .append("-")
        .append(std::to_string(counter.fetch_add(1)))
        .append("-")
        .append(std::to_string(attempt));
    return path.parent_path() / name;
}

Status write_all(int fd, std::string_view bytes, const std::filesystem::path& path) {
    while (!bytes.empty()) {
        const ssize_t written = ::write(fd, bytes.data(), bytes.size());
        if (written < 0) {
            if (errno == EINTR)
                continue;
            return io_error("cannot write", path, errno);
        }
        bytes.remove_prefix(static_cast<std::size_t>(written));
    }
    return {};
}

Status write_and_sync(FileDescriptor& file, std::string_view bytes,
                      const std::filesystem::path& temporary) {
    PMC_TRY(write_all(file.get(), bytes, temporary));
    if (::fsync(file.get()) != 0)
        return io_error("cannot flush", temporary, errno);
    if (const int error = file.close(); error != 0) {
        return io_error("cannot close", temporary, error);
    }
    return {};
}

}  // namespace

FileBytes::~FileBytes() {
    release();
}

FileBytes::FileBytes(FileBytes&& other) noexcept
    : m_mapping(std::exchange(other.m_mapping, nullptr)),
      m_mapping_size(std::exchange(other.m_mapping_size, 0)),
      m_data(std::exchange(other.m_data, nullptr)),
      m_size(std::exchange(other.m_size, 0)) {}

FileBytes& FileBytes::operator=(FileBytes&& other) noexcept {
    if (this != &other) {
        release();
        m_mapping = std::exchange(other.m_mapping, nullptr);
        m_mapping_size = std::exchange(other.m_mapping_size, 0);
        m_data = std::exchange(other.m_data, nullptr);
        m_size = std::exchange(other.m_size, 0);
    }
    return *this;
}

void FileBytes::release() noexcept {
    if (m_mapping != nullptr)
        ::munmap(m_mapping, m_mapping_size);
    m_mapping = nullptr;
    m_mapping_size = 0;
    m_data = nullptr;
    m_size = 0;
}

Result<FileBytes> FileBytes::allocate(std::size_t size, const std::filesystem::path& path) {
    FileBytes bytes;
    if (size == 0)
        return bytes;
    // One huge page of slack, so the buffer can start on a huge-page boundary.
    if (size > std::numeric_limits<std::size_t>::max() - 2 * k_huge_page) {
        return make_error(ErrorCode::limit_exceeded, quoted(path) + " is too large");
    }
    const bool huge = size >= k_huge_page;
    const std::size_t mapping_size = size + (huge ? k_huge_page : 0);
    void* mapping =
        ::mmap(nullptr, mapping_size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapping == MAP_FAILED) {
        return make_error(ErrorCode::limit_exceeded,
                          quoted(path) + " is too large to read into memory");
    }
    bytes.m_mapping = mapping;
    bytes.m_mapping_size = mapping_size;
    auto address = reinterpret_cast<std::uintptr_t>(mapping);
    if (huge) {
        address = (address + k_huge_page - 1) & ~(k_huge_page - 1);
        // Only advice: without huge pages the read is just slower.
        ::madvise(reinterpret_cast<void*>(address), size & ~(k_huge_page - 1), MADV_HUGEPAGE);
    }
    bytes.m_data = reinterpret_cast<char*>(address);
    bytes.m_size = size;
    return bytes;
}

Result<FileBytes> read_file_bytes(const std::filesystem::path& path) {
    FileDescriptor file(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (file.get() < 0)
        return io_error("cannot open", path, errno);
    struct stat info {};
    if (::fstat(file.get(), &info) != 0)
        return io_error("cannot stat", path, errno);
    if (!S_ISREG(info.st_mode)) {
        return make_error(ErrorCode::io_error, quoted(path) + " is not a regular file");
    }
    const auto size = static_cast<std::size_t>(info.st_size);
    PMC_TRY_ASSIGN(FileBytes bytes, FileBytes::allocate(size, path));
    std::size_t filled = 0;
    char extra = 0;
    for (;;) {
        // The last read asks for one byte beyond the size fstat gave, to notice a file that
        // grew; one that shrank ends early. Either way it changed under the reader.
        char* target = filled < size ? bytes.data() + filled : &extra;
        const std::size_t wanted = filled < size ? size - filled : 1;
        const ssize_t got = ::read(file.get(), target, wanted);
        if (got < 0) {
            if (errno == EINTR)
                continue;
            return io_error("cannot read", path, errno);
        }
        if (got == 0)
            break;
        filled += static_cast<std::size_t>(got);
        if (filled > size)
            break;
    }
    if (filled != size) {
        return make_error(ErrorCode::io_error,
                          quoted(path) + " changed size while it was being read");
    }
    return bytes;
}

Status write_file_atomically(const std::filesystem::path& path, std::string_view bytes) {
    constexpr int k_attempts = 8;
    for (int attempt = 0; attempt < k_attempts; ++attempt) {
        const std::filesystem::path temporary = temporary_path_for(path, attempt);
        FileDescriptor file(
            ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666));
        if (file.get() < 0) {
            if (errno == EEXIST)
                continue;
            return io_error("cannot create a temporary file beside", path, errno);
        }
        Status written = write_and_sync(file, bytes, temporary);
        if (written.ok() && ::rename(temporary.c_str(), path.c_str()) != 0) {
            written = io_error("cannot rename the temporary file to", path, errno);
        }
        if (!written.ok()) {
            file.close();
            ::unlink(temporary.c_str());
        }
        return written;
    }
    return make_error(ErrorCode::io_error,
                      "cannot find a free temporary name beside " + quoted(path));
}

}  // namespace pmc::io::detail
