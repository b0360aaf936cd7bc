#include "pmc/storage/stream_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace pmc::storage {

namespace {

constexpr std::string_view k_suffix = ".pmc";
constexpr std::string_view k_temporary_prefix = ".tmp-";
constexpr std::size_t k_hash_digits = 32;

Error errno_error(const std::filesystem::path& path, const char* what, int error_number) {
    return make_error(error_number == ENOENT ? ErrorCode::not_found : ErrorCode::io_error,
                      path.string() + ": " + what + ": " + std::strerror(error_number));
}

std::string location_for(std::span<const std::uint8_t> bytes) {
    const XXH128_hash_t hash = XXH3_128bits(bytes.data(), bytes.size());
    static constexpr char k_digits[] = "0123456789abcdef";
    std::string name(k_hash_digits, '0');
    std::uint64_t halves[2] = {hash.high64, hash.low64};
    for (std::size_t i = 0; i < k_hash_digits; ++i) {
        const std::uint64_t half = halves[i / 16];
        name[i] = k_digits[(half >> (60 - 4 * (i % 16))) & 0xf];
    }
    return name + std::string(k_suffix);
}

// Writes all of `bytes` (write() may write less than asked).
Status write_all(int fd, std::span<const std::uint8_t> bytes, const std::filesystem::path& path) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t wrote = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (wrote < 0 && errno == EINTR) {
            continue;
        }
        if (wrote < 0) {
            return errno_error(path, "cannot write", errno);
        }
        done += static_cast<std::size_t>(wrote);
    }
    return {};
}

// Reads exactly `count` bytes at `offset` with pread; truncated_stream if the file is shorter.
// The only reads this store ever issues.
Status read_exactly(int fd, std::uint8_t* out, std::uint64_t offset, std::uint64_t count,
                    const std::filesystem::path& path, std::uint64_t& done) {
    done = 0;
    while (done < count) {
        const ssize_t got =
            ::pread(fd, out + done, count - done, static_cast<off_t>(offset + done));
        if (got < 0 && errno == EINTR) {
            continue;
        }
        if (got < 0) {
            return errno_error(path, "cannot read", errno);
        }
        if (got == 0) {
            return make_error(ErrorCode::truncated_stream,
                              path.string() + ": holds " + std::to_string(offset + done) +
                                  " bytes, at least " + std::to_string(offset + count) +
                                  " were expected");
        }
        done += static_cast<std::uint64_t>(got);
    }
    return {};
}

Status fsync_directory(const std::filesystem::path& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        return errno_error(dir, "cannot open directory", errno);
    }
    const int rc = ::fsync(fd);
    const int error_number = errno;
    ::close(fd);
    if (rc != 0) {
        return errno_error(dir, "cannot fsync directory", error_number);
    }
    return {};
}

std::string temporary_name(const std::string& location) {
    static std::atomic<unsigned> counter{0};
    return std::string(k_temporary_prefix) + location + "-" + std::to_string(::getpid()) + "-" +
           std::to_string(counter.fetch_add(1));
}

Status unlink_file(const std::filesystem::path& path) {
    if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
        return errno_error(path, "cannot remove", errno);
    }
    return {};
}

}  // namespace

bool StreamStore::is_location(std::string_view name) {
    if (name.size() != k_hash_digits + k_suffix.size() || !name.ends_with(k_suffix)) {
        return false;
    }
    return std::all_of(name.begin(), name.begin() + k_hash_digits,
                       [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

Result<StreamStore> StreamStore::open(const std::filesystem::path& directory,
                                      StreamStoreOptions options) {
    std::error_code ec;
    std::filesystem::create_directories(directory, ec);
    if (ec || !std::filesystem::is_directory(directory, ec)) {
        return make_error(ErrorCode::io_error, directory.string() +
                                                   ": cannot create the stream store: " +
                                                   (ec ? ec.message() : "not a directory"));
    }
    return StreamStore(std::filesystem::absolute(directory, ec), std::move(options));
}

Result<StoredStream> StreamStore::put(std::span<const std::uint8_t> bytes) {
    StoredStream stored;
    stored.location = location_for(bytes);
    stored.bytes = bytes.size();
    // Reuse an identical file; compare the bytes, not just the name, so that a damaged file or
    // a (128-bit) hash collision never makes a row point at the wrong stream.
    auto existing = size_of(stored.location);
    if (existing.ok() && *existing == bytes.size()) {
        auto held = read_prefix(stored.location, bytes.size());
        if (held.ok() && std::equal(held->begin(), held->end(), bytes.begin(), bytes.end())) {
            stored.reused = true;
            return stored;
        }
    }
    PMC_TRY(write_atomically(bytes, stored.location));
    return stored;
}

Status StreamStore::write_atomically(std::span<const std::uint8_t> bytes,
                                     const std::string& location) {
    const std::filesystem::path temporary = m_dir / temporary_name(location);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
        return errno_error(temporary, "cannot create", errno);
    }
    Status written = write_all(fd, bytes, temporary);
    if (written.ok() && ::fsync(fd) != 0) {
        written = errno_error(temporary, "cannot fsync", errno);
    }
    if (::close(fd) != 0 && written.ok()) {
        written = errno_error(temporary, "cannot close", errno);
    }
    if (written.ok() && m_options.before_rename) {
        // Fault injection: return as a crash here would, temporary file left in place.
        PMC_TRY(m_options.before_rename(temporary));
    }
    if (!written.ok()) {
        (void)unlink_file(temporary);
        return written;
    }
    const std::filesystem::path final_path = m_dir / location;
    if (::rename(temporary.c_str(), final_path.c_str()) != 0) {
        const int error_number = errno;
        (void)unlink_file(temporary);
        return errno_error(final_path, "cannot rename into place", error_number);
    }
    // The rename is durable only once the directory entry is on disk.
    return fsync_directory(m_dir);
}

Result<std::vector<std::uint8_t>> StreamStore::read_prefix(std::string_view location,
                                                           std::uint64_t count,
                                                           std::uint64_t* bytes_read) const {
    if (bytes_read != nullptr) {
        *bytes_read = 0;
    }
    PMC_TRY_ASSIGN(const StreamReader reader, open_reader(location));
    std::vector<std::uint8_t> bytes(count);
    PMC_TRY(reader.read(0, bytes, bytes_read));
    return bytes;
}

Result<StreamReader> StreamStore::open_reader(std::string_view location) const {
    if (!is_location(location)) {
        return make_error(ErrorCode::invalid_argument,
                          "\"" + std::string(location) + "\" is not a stream store location");
    }
    std::filesystem::path path = path_of(location);
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        return errno_error(path, "cannot open stream", errno);
    }
    struct stat info {};
    if (::fstat(fd, &info) != 0) {
        const int error_number = errno;
        ::close(fd);
        return errno_error(path, "cannot stat stream", error_number);
    }
    return StreamReader(fd, static_cast<std::uint64_t>(info.st_size), std::move(path));
}

StreamReader::StreamReader(StreamReader&& other) noexcept
    : m_fd(std::exchange(other.m_fd, -1)), m_size(other.m_size), m_path(std::move(other.m_path)) {}

StreamReader& StreamReader::operator=(StreamReader&& other) noexcept {
    if (this != &other) {
        if (m_fd >= 0) {
            ::close(m_fd);
        }
        m_fd = std::exchange(other.m_fd, -1);
        m_size = other.m_size;
        m_path = std::move(other.m_path);
    }
    return *this;
}

StreamReader::~StreamReader() {
    if (m_fd >= 0) {
        ::close(m_fd);
    }
}

Status StreamReader::read(std::uint64_t offset, std::span<std::uint8_t> out,
                          std::uint64_t* bytes_read) const {
    std::uint64_t done = 0;
    const Status status = read_exactly(m_fd, out.data(), offset, out.size(), m_path, done);
    if (bytes_read != nullptr) {
        *bytes_read = done;
    }
    return status;
}

Result<std::uint64_t> StreamStore::size_of(std::string_view location) const {
    if (!is_location(location)) {
        return make_error(ErrorCode::invalid_argument,
                          "\"" + std::string(location) + "\" is not a stream store location");
    }
    struct stat info {};
    const std::filesystem::path path = path_of(location);
    if (::stat(path.c_str(), &info) != 0) {
        return errno_error(path, "cannot stat stream", errno);
    }
    return static_cast<std::uint64_t>(info.st_size);
}

bool StreamStore::contains(std::string_view location) const {
    return size_of(location).ok();
}

Status StreamStore::remove(std::string_view location) {
    if (!is_location(location)) {
        return make_error(ErrorCode::invalid_argument,
                          "\"" + std::string(location) + "\" is not a stream store location");
    }
    PMC_TRY(unlink_file(path_of(location)));
    return fsync_directory(m_dir);
}

Result<CleanupReport> StreamStore::remove_unreferenced(const std::set<std::string>& referenced) {
    CleanupReport report;
    PMC_TRY_ASSIGN(const std::vector<std::string> streams, locations());
    for (const std::string& location : streams) {
        if (referenced.contains(location)) {
            continue;
        }
        const std::uint64_t bytes = size_of(location).ok() ? *size_of(location) : 0;
        PMC_TRY(unlink_file(path_of(location)));
        report.removed_streams.push_back(location);
        report.bytes_freed += bytes;
    }
    PMC_TRY_ASSIGN(const std::vector<std::string> debris, temporaries());
    for (const std::string& name : debris) {
        std::error_code ec;
        const auto bytes = std::filesystem::file_size(m_dir / name, ec);
        PMC_TRY(unlink_file(m_dir / name));
        report.removed_temporaries.push_back(name);
        report.bytes_freed += ec ? 0 : bytes;
    }
    if (!report.removed_streams.empty() || !report.removed_temporaries.empty()) {
        PMC_TRY(fsync_directory(m_dir));
    }
    return report;
}

namespace {

Result<std::vector<std::string>> names_in(const std::filesystem::path& dir,
                                          bool (*keep)(std::string_view)) {
    std::vector<std::string> names;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        std::string name = it->path().filename().string();
        if (keep(name)) {
            names.push_back(std::move(name));
        }
    }
    if (ec) {
        return make_error(ErrorCode::io_error, dir.string() + ": cannot list: " + ec.message());
    }
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace

Result<std::vector<std::string>> StreamStore::locations() const {
    return names_in(m_dir, &StreamStore::is_location);
}

Result<std::vector<std::string>> StreamStore::temporaries() const {
    return names_in(m_dir,
                    [](std::string_view name) { return name.starts_with(k_temporary_prefix); });
}

}  // namespace pmc::storage
