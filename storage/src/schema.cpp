#include "pmc/storage/schema.hpp"

#include <array>
#include <string>

#include "pmc/storage/database.hpp"
#include "pmc/storage/transaction.hpp"

namespace pmc::storage {

namespace {

// Migration k (index k - 1) takes a database from version k - 1 to version k. Never edit a
// released step: add a new one, so that every existing catalog follows the same path.
constexpr std::array<const char*, k_schema_version> k_migrations = {
    // 1: the initial tables. Counts and sizes are INTEGER (they fit in int64); the content
    // hash is 16 hex digits so it reads the same in the sqlite3 shell as in `pmc show`.
    R"sql(
CREATE TABLE meshes (
    id               INTEGER PRIMARY KEY,
    name             TEXT NOT NULL UNIQUE,
    source_path      TEXT NOT NULL,
    source_size      INTEGER NOT NULL,
    source_mtime_ns  INTEGER NOT NULL,
    content_hash     TEXT NOT NULL,
    input_format     TEXT NOT NULL,
    vertices         INTEGER NOT NULL,
    faces            INTEGER NOT NULL,
    degree_histogram TEXT NOT NULL,
    encoder_options  TEXT NOT NULL,
    status           TEXT NOT NULL CHECK (status IN ('archived', 'failed')),
    error            TEXT NOT NULL DEFAULT '',
    stream_location  TEXT,
    stream_bytes     INTEGER,
    draco_bytes      INTEGER,
    encode_seconds   REAL NOT NULL DEFAULT 0,
    total_seconds    REAL NOT NULL DEFAULT 0,
    updated_at       INTEGER NOT NULL,
    CHECK (status = 'failed' OR stream_location IS NOT NULL),
    CHECK ((stream_location IS NULL) = (stream_bytes IS NULL))
);
CREATE TABLE lods (
    mesh_id   INTEGER NOT NULL REFERENCES meshes(id) ON DELETE CASCADE,
    lod_index INTEGER NOT NULL CHECK (lod_index >= 0),
    byte_end  INTEGER NOT NULL CHECK (byte_end > 0),
    vertices  INTEGER NOT NULL,
    faces     INTEGER NOT NULL,
    PRIMARY KEY (mesh_id, lod_index)
) WITHOUT ROWID;
)sql",
    // 2: Draco timings, the source size the stream was made from (a failed re-archive replaces
    // the stamp, not the stream), the lookup of entries by stream (cleanup, shared streams) and
    // the meta table, which records the stream store directory the locations are relative to.
    R"sql(
ALTER TABLE meshes ADD COLUMN draco_encode_seconds REAL;
ALTER TABLE meshes ADD COLUMN draco_decode_seconds REAL;
ALTER TABLE meshes ADD COLUMN stream_source_size INTEGER;
CREATE INDEX meshes_by_stream ON meshes(stream_location);
CREATE TABLE meta (
    key   TEXT PRIMARY KEY,
    value TEXT NOT NULL
) WITHOUT ROWID;
)sql",
    // 3: each LOD's stored distance to the input (relative RMS and maximum, the stream's LOD
    // table), NULL where the stream was encoded without measuring it.
    R"sql(
ALTER TABLE lods ADD COLUMN rms REAL;
ALTER TABLE lods ADD COLUMN hausdorff REAL;
)sql",
    // 4: what the source held that the stream does not keep (CatalogEntry::not_kept), one item
    // per line; '' for entries archived before it was recorded, which is "not known", not
    // "nothing".
    R"sql(
ALTER TABLE meshes ADD COLUMN not_kept TEXT NOT NULL DEFAULT '';
)sql",
    // 5: which worker is archiving which source (claims.hpp).
    R"sql(
CREATE TABLE claims (
    source_path TEXT PRIMARY KEY,
    worker      TEXT NOT NULL,
    expires_at  INTEGER NOT NULL
);
)sql",
};

Error newer_than_known(const Database& db, std::int64_t version) {
    return make_error(ErrorCode::unsupported_version,
                      db.path().string() + ": catalog schema version " + std::to_string(version) +
                          " is newer than this pmc knows (" + std::to_string(k_schema_version) +
                          "); upgrade pmc");
}

}  // namespace

Result<int> schema_version(Database& db) {
    PMC_TRY_ASSIGN(const std::int64_t version, db.query_int("PRAGMA user_version"));
    return static_cast<int>(version);
}

Status migrate(Database& db, int target) {
    if (target < 1 || target > k_schema_version) {
        return make_error(ErrorCode::invalid_argument, "schema version " + std::to_string(target) +
                                                           " is not 1.." +
                                                           std::to_string(k_schema_version));
    }
    // Fast path without the write lock: readers open up-to-date catalogs all the time.
    PMC_TRY_ASSIGN(const int seen, schema_version(db));
    if (seen > k_schema_version) {
        return newer_than_known(db, seen);
    }
    if (seen >= target) {
        return {};
    }
    PMC_TRY_ASSIGN(Transaction transaction, Transaction::begin(db, TransactionKind::write));
    // Re-read under the lock: another process may have migrated meanwhile.
    PMC_TRY_ASSIGN(const int current, schema_version(db));
    if (current > k_schema_version) {
        return newer_than_known(db, current);
    }
    for (int version = current + 1; version <= target; ++version) {
        Status step = db.execute(k_migrations[static_cast<std::size_t>(version - 1)]);
        if (!step.ok()) {
            return step.error().with_context("migration to schema version " +
                                             std::to_string(version));
        }
    }
    if (current < target) {
        PMC_TRY(db.execute("PRAGMA user_version = " + std::to_string(target)));
    }
    return transaction.commit();
}

}  // namespace pmc::storage
