#pragma once
// The stream store: one directory holding one file per stream, named by content
// (<XXH3-128 hex>.pmc), so identical streams are stored once. Writes go through the file layer
// (pmc/io/file.hpp): a temporary file, fsynced, renamed to the final name, and the directory
// fsynced, so after a crash a final name always holds a complete stream. A temporary file that
// is still there (io::is_temporary_name) is debris from an interrupted write. Reads open the
// stream without following a link and read only what the catalog says is there.
//
// Ordering with the catalog (who guarantees what): put() returns only once the stream is
// durable; the caller commits the catalog row pointing at it afterwards. The store itself never
// consults the catalog: remove_unreferenced() is handed the set of referenced locations.
// Callers that mutate the store (put, remove, remove_unreferenced) hold the catalog's write
// transaction meanwhile (Archiver does), so no writer can delete a file that another writer is
// about to reference. Readers need no lock: a file they opened stays readable after unlink, and
// a file removed before they opened it shows up as not_found, after which they look up the
// catalog row again (see pmc-get).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pmc/codec/status.hpp"
#include "pmc/io/file.hpp"

namespace pmc::storage {

enum class StoreAccess {
    write,  // open() creates the directory when missing (pmc add, pmcd)
    read,   // open() creates nothing; a missing directory holds no stream (pmc-get, pmc list)
};

struct StreamStoreOptions {
    StoreAccess access = StoreAccess::write;
    // Fault injection for tests: called after the temporary file is written and fsynced and
    // before the rename. An error returned here aborts put() with that error and leaves the
    // temporary file behind, exactly as a crash at that point would.
    std::function<Status(const std::filesystem::path& temporary)> before_rename;
};

struct StoredStream {
    std::string location;  // file name inside the store, what the catalog records
    std::uint64_t bytes = 0;
    bool reused = false;  // an identical stream was already stored
};

struct CleanupReport {
    std::vector<std::string> removed_streams;  // unreferenced final files
    std::vector<std::string> removed_temporaries;
    std::uint64_t bytes_freed = 0;
};

// One stored stream opened for reading at any offset: what `pmc serve` answers range requests
// from. size() is the file's size when it was opened; the open file stays readable after the
// store removes it (POSIX unlink semantics), so one request sees one consistent stream.
class StreamReader {
  public:
    std::uint64_t size() const { return m_file.info().size; }
    const std::filesystem::path& path() const { return m_file.path(); }

    // Fills `out` with the bytes at [offset, offset + out.size()): pread()s that ask for exactly
    // the bytes still missing, never more. `bytes_read` (when given) receives the sum of what
    // the reads returned. truncated_stream when the file ends first, io_error on a failed read.
    Status read(std::uint64_t offset, std::span<std::uint8_t> out,
                std::uint64_t* bytes_read = nullptr) const;

  private:
    friend class StreamStore;
    explicit StreamReader(io::InputFile file) : m_file(std::move(file)) {}

    io::InputFile m_file;  // opened through the file layer (pmc/io/file.hpp)
};

class StreamStore {
  public:
    // Opens the store; for write access, creates the directory (and parents) when missing
    // (io_error on failure).
    static Result<StreamStore> open(const std::filesystem::path& directory,
                                    StreamStoreOptions options = {});

    // Stores bytes atomically and durably (see above). An existing file of the same content is
    // reused after checking its bytes; a mismatch (hash collision or a damaged file) is
    // replaced atomically.
    Result<StoredStream> put(std::span<const std::uint8_t> bytes);

    // Reads exactly the first `count` bytes of a stored stream: one open and pread()s that ask
    // for exactly the bytes still missing, never more. `bytes_read` (when given) receives the
    // sum of what the reads returned, so tests can check that nothing past `count` was read.
    // not_found when the file is missing, truncated_stream when it is shorter than `count`
    // (found from its size, before any memory is taken), invalid_argument for a location that
    // is not a store file name, io_error for anything but a regular file.
    Result<std::vector<std::uint8_t>> read_prefix(std::string_view location, std::uint64_t count,
                                                  std::uint64_t* bytes_read = nullptr) const;

    // Opens a stored stream for reads at any offset (see StreamReader), through the file layer.
    // not_found when the file is missing, invalid_argument for a location that is not a store
    // file name, io_error for anything but a regular file.
    Result<StreamReader> open_reader(std::string_view location) const;

    // Size of a stored stream; not_found when missing.
    Result<std::uint64_t> size_of(std::string_view location) const;
    bool contains(std::string_view location) const;

    // Removes one stream file (absent is not an error).
    Status remove(std::string_view location);

    // Removes every final stream file not in `referenced` and every temporary file. Files that
    // are not the store's (other names) are left alone.
    Result<CleanupReport> remove_unreferenced(const std::set<std::string>& referenced);

    // Every final stream file's location, sorted.
    Result<std::vector<std::string>> locations() const;
    // Every temporary file's name, sorted.
    Result<std::vector<std::string>> temporaries() const;

    std::filesystem::path path_of(std::string_view location) const { return m_dir / location; }
    const std::filesystem::path& directory() const { return m_dir; }

    // True for names of the form <32 hex>.pmc (what put() produces).
    static bool is_location(std::string_view name);

  private:
    StreamStore(std::filesystem::path dir, StreamStoreOptions options)
        : m_dir(std::move(dir)), m_options(std::move(options)) {}
    Status write_atomically(std::span<const std::uint8_t> bytes, const std::string& location);

    std::filesystem::path m_dir;
    StreamStoreOptions m_options;
};

}  // namespace pmc::storage
