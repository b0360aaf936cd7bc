#pragma once
// The catalog: one database (a SQLite file or a PostgreSQL database: catalog_location.hpp)
// holding, per archived mesh, where its stream lives, what the source was and one row per LOD.
// This is the repository API; all SQL lives behind it, and behaves the same on both backends.
//
// Concurrency: any number of readers (pmc-get, pmc list, opened read-only: see database.hpp) run
// while one writer commits (SQLite: WAL mode; PostgreSQL: snapshots); a writer waits up to the
// busy timeout for another writer. A Catalog object is one connection: use it from one thread at
// a time (open one per thread).
//
// Failures and re-archives (the rule `pmc list` shows): an entry's status is that of the LAST
// attempt at archiving its source. A failed attempt records status `failed`, its error and the
// failed source's stamp, but KEEPS the previous good stream, counts and LOD table when there was
// one (`has_stream()` stays true and pmc-get still serves it; `pmc list` marks it "kept previous
// stream"). A failed entry that never had a good stream has no stream and no LODs.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pmc/codec/distance.hpp"
#include "pmc/codec/status.hpp"
#include "pmc/storage/catalog_location.hpp"
#include "pmc/storage/database.hpp"
#include "pmc/storage/source_stamp.hpp"
#include "pmc/storage/transaction.hpp"

namespace pmc::storage {

enum class EntryStatus { archived, failed };

const char* status_name(EntryStatus status);  // "archived", "failed"
Result<EntryStatus> status_from_name(std::string_view name);

// A catalog name is '/'-separated components, none empty, "." or "..", with no control
// character and no invalid UTF-8 (so names print as they are, and never climb out of a tree
// when used as paths). invalid_argument, the name shown escaped, otherwise. upsert() and
// record_failure() refuse entries whose name fails it.
Status check_archive_name(std::string_view name);

struct LodRow {
    std::uint32_t index = 0;     // 0 = the base mesh (coarsest)
    std::uint64_t byte_end = 0;  // a prefix of exactly this many bytes decodes to this LOD
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    // The LOD's distance to the input as the stream stores it (codec::LodInfo::distortion).
    std::optional<codec::SurfaceDistance> distortion;

    bool operator==(const LodRow&) const = default;
};

struct StreamRef {
    std::string location;  // file name inside the stream store (see StreamStore)
    std::uint64_t bytes = 0;
    // The size of the source file this stream was made from. Equal to the entry's stamp.size
    // except after a failed re-archive, where the stamp is the failed attempt's.
    std::uint64_t source_bytes = 0;

    bool operator==(const StreamRef&) const = default;
};

struct CatalogEntry {
    std::int64_t id = 0;                    // assigned by the catalog; ignored by upsert()
    std::string name;                       // unique, e.g. "statues/lion"
    std::string source_path;                // absolute path of the source file
    SourceStamp stamp;                      // of the last attempt (see the rule above)
    std::string input_format;               // "off", "obj", "ply"
    std::uint64_t vertices = 0, faces = 0;  // of the archived mesh (full resolution)
    std::string degree_histogram;           // "3:120;4:800" (see format_degree_histogram)
    std::string encoder_options;            // "bits=12 cp=1 curv=1 lift=1 aq=0 positions=quantized"
    EntryStatus status = EntryStatus::archived;
    std::string error;                // empty when archived
    std::optional<StreamRef> stream;  // empty only for a failed entry that never archived
    std::optional<std::uint64_t> draco_bytes;
    std::optional<double> draco_encode_seconds, draco_decode_seconds;
    double encode_seconds = 0, total_seconds = 0;
    std::int64_t updated_at = 0;  // unix seconds of the last attempt; set by the catalog
    std::vector<LodRow> lods;     // coarsest first; empty without a stream
    // What the source held that the stream does not keep (io::NotKept: "OBJ normals (vn, 8
    // lines)", ...), as the reader reported it for the stream's source; empty when nothing was
    // dropped (or, for entries of catalogs before schema version 4, when it is not known). A
    // failed re-archive keeps the previous stream's list, like its counts. Items hold no
    // newline (the reader escapes names).
    std::vector<std::string> not_kept;

    bool has_stream() const { return stream.has_value(); }
};

// "3:120;4:800" from histogram[d] = faces of degree d (zero counts left out), and back.
std::string format_degree_histogram(const std::vector<std::uint64_t>& histogram);
Result<std::vector<std::uint64_t>> parse_degree_histogram(std::string_view text);

enum class CatalogAccess {
    create,  // create the file and schema when missing (writers: pmc add, pmcd)
    read,    // never write (readers: pmc-get, pmc list, pmc show): work for a user who may only
             // read the catalog and on a read-only mount; not_found when the file is missing
             // (PostgreSQL: when no writer has created the catalog's tables yet)
};

struct CatalogOptions {
    CatalogAccess access = CatalogAccess::create;
    int busy_timeout_ms = 5000;
};

class Catalog {
  public:
    // Opens (and, to write, creates or migrates to the current schema) the catalog at
    // `location`. Errors: not_found (missing catalog with CatalogAccess::read), io_error (also
    // for a PostgreSQL server that cannot be reached, named in the message), or
    // unsupported_version for a catalog written by a newer pmc, or, to read, by an older one
    // that no writer has migrated yet.
    static Result<Catalog> open(const CatalogLocation& location,
                                const CatalogOptions& options = {});

    // A write transaction (waits for other writers up to the busy timeout: transaction.hpp).
    // The methods below that write open their own (nested: a savepoint) transaction, so they
    // can be grouped under one. The stream store's mutations run under it too (see
    // Archiver::commit), which is what makes store cleanup safe against concurrent writers.
    Result<Transaction> begin_write();
    // A read transaction: a consistent snapshot across several lookups.
    Result<Transaction> begin_read();

    // Inserts or replaces the entry named entry.name and all its LOD rows, in one transaction.
    // Returns the stream location the replaced entry pointed at (to be removed when no longer
    // referenced), if any and if different from the new one. Requires a stream for `archived`.
    Result<std::optional<std::string>> upsert(const CatalogEntry& entry);

    // Records a failed attempt (entry.status must be failed). When an entry with this name
    // exists and has a stream, only status, error, source path, stamp, timings and updated_at
    // change: the previous stream, counts and LODs stay. Otherwise inserts/replaces a failed
    // entry without stream.
    Status record_failure(const CatalogEntry& entry);

    // Exact name only; nullopt when absent. With LOD rows.
    Result<std::optional<CatalogEntry>> get(std::string_view name);

    // Exact name, else a unique suffix at a '/' boundary ("lion" finds "statues/lion").
    // Errors: not_found for an unknown name, invalid_argument for an ambiguous suffix; both
    // messages list close matches (see close_matches). With LOD rows.
    Result<CatalogEntry> find(std::string_view query);

    // Up to `limit` names nearest to `query` (suffix matches first, then by edit distance).
    Result<std::vector<std::string>> close_matches(std::string_view query, std::size_t limit = 5);

    // Every entry ordered by name, without LOD rows.
    Result<std::vector<CatalogEntry>> list();

    // The finest LOD whose byte end is <= max_bytes; nullopt when not even LOD 0 fits.
    Result<std::optional<LodRow>> lod_within_budget(std::int64_t mesh_id, std::uint64_t max_bytes);

    // Removes an entry and its LODs. Returns its stream location, if any. not_found if absent.
    Result<std::optional<std::string>> remove(std::string_view name);

    // Whether any entry points at this stream location.
    Result<bool> references(std::string_view location);
    // Every stream location that some entry points at.
    Result<std::vector<std::string>> referenced_locations();

    // The stream store directory recorded by the first writer (absolute), if any.
    Result<std::optional<std::filesystem::path>> recorded_store();
    Status record_store(const std::filesystem::path& store_dir);

    std::size_t entry_count_hint();  // rows in `meshes` (for logs and benches); 0 on error

    Database& database() { return m_db; }
    const CatalogLocation& location() const { return m_db.location(); }

  private:
    explicit Catalog(Database db) : m_db(std::move(db)) {}
    Result<std::vector<LodRow>> load_lods(std::int64_t mesh_id);
    Result<std::optional<CatalogEntry>> load_entry_where(std::string_view where,
                                                         std::string_view argument);

    Database m_db;
};

}  // namespace pmc::storage
