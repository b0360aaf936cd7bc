#pragma once
// One mesh file -> one stored stream + one catalog entry: the step that `pmc add` and the
// daemon share. Split in two so callers can run the heavy, pure part in parallel and keep a
// single writer to SQLite:
//   prepare_archive()  reads, validates, encodes (and measures the Draco baseline). Touches no
//                      database and no store; safe to call from many threads at once.
//   Archiver::commit() writes the stream to the store atomically, then commits the catalog
//                      row that points at it. Call it from one thread per catalog.
// A source file is only ever read, never modified or deleted.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pmc/codec/codec.hpp"
#include "pmc/codec/status.hpp"
#include "pmc/io/file.hpp"
#include "pmc/io/mesh_file.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/source_stamp.hpp"

namespace pmc::storage {

class StreamStore;
struct CleanupReport;

struct ArchiveRequest {
    std::filesystem::path source;  // the mesh file
    std::string name;              // catalog name, e.g. "statues/lion" (see archive_name())
    codec::EncodeOptions options;
    bool draco_baseline = true;  // also measure Draco's size (positions only, level 7)
    // How the source is opened and read (pmc/io/file.hpp): pmcd opens it beneath its watched
    // root; both pmcd and pmc add cap the bytes read (--max-file-bytes).
    io::OpenOptions open;
    std::uint64_t max_file_bytes = io::k_default_max_file_bytes;
};

// SourceStamp (size, mtime, XXH3-64), used to skip unchanged files: see source_stamp.hpp.

struct PreparedArchive {
    ArchiveRequest request;
    SourceStamp stamp;
    std::string input_format;  // "off", "obj", "ply"
    std::uint64_t vertices = 0, faces = 0;
    std::vector<std::uint64_t> degree_histogram;  // [d] = faces of degree d
    io::NotKept not_kept;                         // what the source holds that is not kept
    std::optional<codec::Encoded> encoded;        // empty when failed
    std::optional<std::uint64_t> draco_bytes;     // when measured
    double draco_encode_seconds = 0, draco_decode_seconds = 0;
    std::string draco_error;     // why the baseline is missing (not a failure)
    std::optional<Error> error;  // set when failed (its message names file + problem)
    double encode_seconds = 0, total_seconds = 0;
    bool failed() const { return error.has_value(); }
};

// Heavy, pure step. Never throws; a bad mesh gives a PreparedArchive with `error` set.
PreparedArchive prepare_archive(const ArchiveRequest& request);

// "statues/lion" for root "/archive" and source "/archive/statues/lion.obj"; the stem alone
// when root is empty. invalid_argument when the source is not below a non-empty root, or when
// the name would not pass check_archive_name() (catalog.hpp).
Result<std::string> archive_name(const std::filesystem::path& source,
                                 const std::filesystem::path& root);

struct ArchiveOutcome {
    std::string name;
    EntryStatus status = EntryStatus::failed;
    std::optional<Error> error;  // set when failed
    std::uint64_t source_bytes = 0;
    std::uint64_t stream_bytes = 0;
    std::optional<std::uint64_t> draco_bytes;
    double seconds = 0;
    bool kept_previous_stream = false;  // failed, but an older good stream is still served
    bool unchanged_stream = false;      // archived, identical stream bytes were already stored
    io::NotKept not_kept;  // what the source holds that the stream does not keep (read or not)
};

class Archiver {
  public:
    Archiver(Catalog& catalog, StreamStore& store) : m_catalog(catalog), m_store(store) {}

    // Stores a prepared archive: a failure is recorded as a `failed` entry (and the previous
    // good stream, if any, stays referenced). Errors only when the store or catalog fail.
    // Order: under the catalog's write lock, the stream is made durable in the store, then the
    // entry and its LODs are committed; the replaced stream (if no entry references it any
    // more) is removed afterwards, in a second write transaction.
    Result<ArchiveOutcome> commit(const PreparedArchive& prepared);

    // True when the catalog already holds this source with the same size, mtime and hash
    // (the hash is computed only when size and mtime match), and, when it has a stream, that
    // stream is in the store and of a format version this build decodes
    // (codec::is_decodable_format: the current one or an older stable one), so a stream this
    // build cannot read (a version before the first stable one, or a newer pmc's) is archived
    // again, and a stable one is kept as it is.
    // The source is looked at and read through the file layer with `open` (as prepare_archive
    // would read it): a source that is not a regular file is an error, not "unchanged".
    Result<bool> is_unchanged(const std::filesystem::path& source, const std::string& name,
                              const io::OpenOptions& open = {});

    // Removes store files that no catalog entry references, and debris of interrupted writes,
    // under the catalog's write lock (so no concurrent writer's new stream is taken).
    Result<CleanupReport> remove_unreferenced_streams();

  private:
    Catalog& m_catalog;
    StreamStore& m_store;
};

}  // namespace pmc::storage
