#pragma once
// A small tmpfs mounted for one test: a file system that can be filled (no space left) or made
// read-only, as a real disk or mount would be. Needs root (CAP_SYS_ADMIN); mount() says why it
// could not, for GTEST_SKIP.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace pmc::test {

class TmpfsMount {
  public:
    // Mounts a tmpfs of `bytes` at `directory` (created when missing). On failure returns null
    // and puts the reason in `why`.
    static std::unique_ptr<TmpfsMount> mount(const std::filesystem::path& directory,
                                             std::uint64_t bytes, std::string& why);
    ~TmpfsMount();  // unmounts (lazily, so an open descriptor cannot keep it busy)
    TmpfsMount(const TmpfsMount&) = delete;
    TmpfsMount& operator=(const TmpfsMount&) = delete;

    const std::filesystem::path& path() const { return m_path; }
    // Remounts read-only (true) or read-write (false); false when the remount failed.
    bool set_read_only(bool read_only);
    // Writes a file of zeros until the file system is full; returns its path.
    std::filesystem::path fill(const std::string& name) const;

  private:
    explicit TmpfsMount(std::filesystem::path path, std::uint64_t bytes)
        : m_path(std::move(path)), m_bytes(bytes) {}

    std::filesystem::path m_path;
    std::uint64_t m_bytes;
};

}  // namespace pmc::test
