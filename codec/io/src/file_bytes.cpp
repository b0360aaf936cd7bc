// FileBytes (file.hpp): the buffer whole-file reads fill.
#include <sys/mman.h>

#include <cstdint>
#include <limits>
#include <utility>

#include "file_errors.hpp"
#include "pmc/io/file.hpp"

namespace pmc::io {

namespace {

constexpr std::size_t k_huge_page = std::size_t{2} << 20;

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
        return make_error(ErrorCode::limit_exceeded, detail::quoted(path) + " is too large");
    }
    const bool huge = size >= k_huge_page;
    const std::size_t mapping_size = size + (huge ? k_huge_page : 0);
    void* mapping =
        ::mmap(nullptr, mapping_size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapping == MAP_FAILED) {
        return make_error(ErrorCode::limit_exceeded,
                          detail::quoted(path) + " is too large to read into memory");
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

}  // namespace pmc::io
