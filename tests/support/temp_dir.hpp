#pragma once
// Temporary directories for tests that touch files. A TempDir creates a fresh, uniquely named
// directory under the system temporary directory and removes it (with everything inside) when
// it goes out of scope. Tests derive from TempDirTest to get one per test.

#include <filesystem>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

namespace pmc::test {

class TempDir {
  public:
    // Creates <system temp>/pmc-test-XXXXXX. Throws std::filesystem::filesystem_error when the
    // directory cannot be created (a broken test environment, not a test failure).
    TempDir();
    ~TempDir();

    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    TempDir(TempDir&& other) noexcept;
    TempDir& operator=(TempDir&& other) noexcept;

    const std::filesystem::path& path() const { return m_path; }

    // path() / name; creates nothing.
    std::filesystem::path file(std::string_view name) const;

    // Writes `contents` (bytes, unchanged) to path() / name and returns that path. Throws
    // std::runtime_error when the file cannot be written.
    std::filesystem::path write_file(std::string_view name, std::string_view contents) const;

    // The bytes of path() / name; throws std::runtime_error when it cannot be read.
    std::string read_file(std::string_view name) const;

  private:
    void remove() noexcept;

    std::filesystem::path m_path;
};

// A GoogleTest fixture with one TempDir per test, removed when the test ends.
class TempDirTest : public ::testing::Test {
  protected:
    const std::filesystem::path& temp_path() const { return m_temp_dir.path(); }
    TempDir& temp_dir() { return m_temp_dir; }

  private:
    TempDir m_temp_dir;
};

}  // namespace pmc::test
