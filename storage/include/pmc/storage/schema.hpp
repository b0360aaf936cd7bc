#pragma once
// The catalog's tables, versioned through PRAGMA user_version (SQLite) or the one-row table
// pmc_schema (PostgreSQL). Version 0 is an empty database; every migration k -> k+1 is one step
// in schema.cpp, written once per backend, and migrate() runs the missing ones in a single
// write transaction (PostgreSQL: under the catalog's write lock), so a crash mid-migration
// leaves the old version intact.
//
// Version 1: meshes (one row per name) and lods (one row per LOD, cascading on delete).
// Version 2: Draco encode/decode timings and the stream's source size on meshes, an index on
//            meshes.stream_location, and the meta table (key/value; records the stream store
//            directory).
// Version 3: each LOD's stored distance to the input (rms, hausdorff) on lods.
// Version 4: meshes.not_kept, what the source held that the stream does not keep (#16).
// Version 5: claims (source_path, worker, expires_at): leases on source files (#20).
// Version 6: meshes_by_leaf, an index on each name's last component (k_leaf_expression), which
//            makes a suffix lookup an index lookup instead of a scan of every name.

#include "pmc/codec/status.hpp"

namespace pmc::storage {

class Database;

inline constexpr int k_schema_version = 6;

// A name's last '/' component in SQL that both backends evaluate alike, exactly as the index of
// version 6 is defined: a query that uses this text can use the index.
inline constexpr const char* k_leaf_expression =
    "substr(name, length(rtrim(name, replace(name, '/', ''))) + 1)";

Result<int> schema_version(Database& db);

// Brings the database up to `target` (creating it from empty). Fails with unsupported_version
// when the database is newer than this build knows, invalid_argument for a target outside
// 1..k_schema_version. Safe to race: the version is re-read under the write lock.
Status migrate(Database& db, int target = k_schema_version);

}  // namespace pmc::storage
