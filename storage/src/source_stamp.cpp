#include "pmc/storage/source_stamp.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <memory>

namespace pmc::storage {

namespace {

Error file_error(const std::filesystem::path& path, const char* what, int error_number) {
    return make_error(error_number == ENOENT ? ErrorCode::not_found : ErrorCode::io_error,
                      path.string() + ": " + what + ": " + std::strerror(error_number));
}

struct HashStateDeleter {
    void operator()(XXH3_state_t* state) const { XXH3_freeState(state); }
};

}  // namespace

Result<FileTimes> stat_file(const std::filesystem::path& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) {
        return file_error(path, "cannot stat", errno);
    }
    if (!S_ISREG(info.st_mode)) {
        return make_error(ErrorCode::io_error, path.string() + ": not a regular file");
    }
    FileTimes times;
    times.size = static_cast<std::uint64_t>(info.st_size);
    times.mtime_ns =
        static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1'000'000'000 + info.st_mtim.tv_nsec;
    return times;
}

Result<SourceStamp> stamp_file(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        return file_error(path, "cannot open", errno);
    }
    // Stat the open descriptor, so size and mtime describe the bytes we hash.
    struct stat info {};
    if (::fstat(fd, &info) != 0) {
        const int error_number = errno;
        ::close(fd);
        return file_error(path, "cannot stat", error_number);
    }
    std::unique_ptr<XXH3_state_t, HashStateDeleter> state(XXH3_createState());
    XXH3_64bits_reset(state.get());
    std::array<char, 1 << 16> buffer{};
    while (true) {
        const ssize_t got = ::read(fd, buffer.data(), buffer.size());
        if (got < 0 && errno == EINTR) {
            continue;
        }
        if (got < 0) {
            const int error_number = errno;
            ::close(fd);
            return file_error(path, "cannot read", error_number);
        }
        if (got == 0) {
            break;
        }
        XXH3_64bits_update(state.get(), buffer.data(), static_cast<std::size_t>(got));
    }
    ::close(fd);
    SourceStamp stamp;
    stamp.size = static_cast<std::uint64_t>(info.st_size);
    stamp.mtime_ns =
        static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1'000'000'000 + info.st_mtim.tv_nsec;
    stamp.content_hash = XXH3_64bits_digest(state.get());
    return stamp;
}

std::uint64_t content_hash(std::string_view bytes) {
    return XXH3_64bits(bytes.data(), bytes.size());
}

std::string hash_to_hex(std::uint64_t hash) {
    static constexpr char k_digits[] = "0123456789abcdef";
    std::string hex(16, '0');
    for (int i = 15; i >= 0; --i) {
        hex[static_cast<std::size_t>(i)] = k_digits[hash & 0xf];
        hash >>= 4;
    }
    return hex;
}

Result<std::uint64_t> hash_from_hex(std::string_view hex) {
    if (hex.size() != 16) {
        return make_error(ErrorCode::invalid_argument,
                          "content hash \"" + std::string(hex) + "\" is not 16 hex digits");
    }
    std::uint64_t hash = 0;
    for (const char c : hex) {
        int digit = -1;
        if (c >= '0' && c <= '9') {
            digit = c - '0';
        } else if (c >= 'a' && c <= 'f') {
            digit = c - 'a' + 10;
        }
        if (digit < 0) {
            return make_error(ErrorCode::invalid_argument,
                              "content hash \"" + std::string(hex) + "\" is not lowercase hex");
        }
        hash = (hash << 4) | static_cast<std::uint64_t>(digit);
    }
    return hash;
}

}  // namespace pmc::storage
