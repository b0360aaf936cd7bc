#include "tmpfs_mount.hpp"

#include <fcntl.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace pmc::test {

namespace {

std::string options_for(std::uint64_t bytes, bool read_only) {
    return "size=" + std::to_string(bytes) + ",mode=0755" + (read_only ? ",ro" : "");
}

}  // namespace

std::unique_ptr<TmpfsMount> TmpfsMount::mount(const std::filesystem::path& directory,
                                              std::uint64_t bytes, std::string& why) {
    if (::geteuid() != 0) {
        why = "mounting a tmpfs needs root";
        return nullptr;
    }
    std::error_code ec;
    std::filesystem::create_directories(directory, ec);
    const std::string options = options_for(bytes, false);
    if (::mount("tmpfs", directory.c_str(), "tmpfs", 0, options.c_str()) != 0) {
        why = "cannot mount a tmpfs at " + directory.string() + ": " + std::strerror(errno);
        return nullptr;
    }
    return std::unique_ptr<TmpfsMount>(new TmpfsMount(directory, bytes));
}

TmpfsMount::~TmpfsMount() {
    ::umount2(m_path.c_str(), MNT_DETACH);
}

bool TmpfsMount::set_read_only(bool read_only) {
    const unsigned long flags = MS_REMOUNT | (read_only ? MS_RDONLY : 0);
    const std::string options = options_for(m_bytes, read_only);
    return ::mount("tmpfs", m_path.c_str(), "tmpfs", flags, options.c_str()) == 0;
}

std::filesystem::path TmpfsMount::fill(const std::string& name) const {
    const std::filesystem::path path = m_path / name;
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        return path;
    const std::vector<char> block(4096, 0);
    while (::write(fd, block.data(), block.size()) > 0) {
    }
    // The last partial block, byte by byte, so that not even a small write fits any more.
    while (::write(fd, block.data(), 1) > 0) {
    }
    ::close(fd);
    return path;
}

}  // namespace pmc::test
