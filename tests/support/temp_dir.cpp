#include "temp_dir.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace pmc::test {

namespace fs = std::filesystem;

TempDir::TempDir() {
    std::string pattern = (fs::temp_directory_path() / "pmc-test-XXXXXX").string();
    // mkdtemp creates the directory atomically with a unique name (mode 0700).
    if (::mkdtemp(pattern.data()) == nullptr) {
        throw fs::filesystem_error("cannot create a temporary directory", fs::path(pattern),
                                   std::error_code(errno, std::generic_category()));
    }
    m_path = pattern;
}

TempDir::~TempDir() {
    remove();
}

TempDir::TempDir(TempDir&& other) noexcept : m_path(std::exchange(other.m_path, {})) {}

TempDir& TempDir::operator=(TempDir&& other) noexcept {
    if (this != &other) {
        remove();
        m_path = std::exchange(other.m_path, {});
    }
    return *this;
}

void TempDir::remove() noexcept {
    if (m_path.empty())
        return;
    std::error_code ignored;
    fs::remove_all(m_path, ignored);
    m_path.clear();
}

fs::path TempDir::file(std::string_view name) const {
    return m_path / fs::path(name);
}

fs::path TempDir::write_file(std::string_view name, std::string_view contents) const {
    const fs::path path = file(name);
    std::FILE* out = std::fopen(path.c_str(), "wb");
    if (out == nullptr) {
        throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
    }
    const bool written = std::fwrite(contents.data(), 1, contents.size(), out) == contents.size();
    const bool closed = std::fclose(out) == 0;
    if (!written || !closed)
        throw std::runtime_error("cannot write " + path.string());
    return path;
}

std::string TempDir::read_file(std::string_view name) const {
    const fs::path path = file(name);
    std::FILE* in = std::fopen(path.c_str(), "rb");
    if (in == nullptr) {
        throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
    }
    std::string bytes;
    char buffer[65536];
    std::size_t got = 0;
    while ((got = std::fread(buffer, 1, sizeof buffer, in)) > 0)
        bytes.append(buffer, got);
    const bool failed = std::ferror(in) != 0;
    std::fclose(in);
    if (failed)
        throw std::runtime_error("cannot read " + path.string());
    return bytes;
}

}  // namespace pmc::test
