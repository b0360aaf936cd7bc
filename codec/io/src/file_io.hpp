#pragma once
// Whole-file reads and atomic writes: the only place the mesh-file layer touches the file
// system. POSIX calls, so errors carry errno's words and nothing is buffered twice.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "pmc/codec/status.hpp"

namespace pmc::io::detail {

// A whole file's bytes, read in one go into one private anonymous mapping. Large buffers ask
// for transparent huge pages: faulting in 4 KiB pages one by one costs more than the read
// itself on virtual machines (measured here: 0.2 s of CPU for a 37 MB file, 0.02 s with huge
// pages), and the parser touches every byte anyway.
class FileBytes {
  public:
    FileBytes() = default;
    ~FileBytes();
    FileBytes(FileBytes&& other) noexcept;
    FileBytes& operator=(FileBytes&& other) noexcept;
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;

    std::string_view view() const { return {m_data, m_size}; }

    // Maps room for `size` bytes; limit_exceeded when the memory is not there.
    static Result<FileBytes> allocate(std::size_t size, const std::filesystem::path& path);
    char* data() { return m_data; }

  private:
    void release() noexcept;

    void* m_mapping = nullptr;
    std::size_t m_mapping_size = 0;
    char* m_data = nullptr;
    std::size_t m_size = 0;
};

// The file's bytes. io_error naming the path when it cannot be opened or read, is not a
// regular file, or changes size while it is read (a reader must never see half a write).
Result<FileBytes> read_file_bytes(const std::filesystem::path& path);

// Writes `bytes` to a new temporary file beside `path` (same directory, so the rename cannot
// cross file systems), flushes it to disk, then renames it over `path`. On any failure the
// temporary file is removed and `path` is left as it was.
Status write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace pmc::io::detail
