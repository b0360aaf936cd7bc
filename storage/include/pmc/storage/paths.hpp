#pragma once
// Where the catalog and the stream store live. Defaults work without flags for a user:
//   catalog: --db flag, else $PMC_DB, else <data>/catalog.sqlite
//   store:   --store flag, else $PMC_STORE, else the store the catalog recorded when it was
//            first written, else streams/ beside the catalog (so <data>/streams by default)
// where <data> is $XDG_DATA_HOME/pmc, else $HOME/.local/share/pmc. pmcd and the commands all
// resolve paths here so that they agree. A catalog given as a PostgreSQL URI (--db or $PMC_DB,
// catalog_location.hpp) has nothing beside it: its first writer needs --store or $PMC_STORE.

#include <filesystem>
#include <optional>

#include "pmc/codec/status.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/catalog_location.hpp"
#include "pmc/storage/stream_store.hpp"

namespace pmc::storage {

// <data> above; invalid_argument when neither XDG_DATA_HOME nor HOME is set.
Result<std::filesystem::path> default_data_dir();

// The catalog location from an optional flag (empty = no flag); a URI is returned untouched.
Result<CatalogLocation> resolve_db_path(const CatalogLocation& flag = {});

// The store directory asked for explicitly: the flag, else $PMC_STORE; nullopt when neither.
std::optional<std::filesystem::path> explicit_store_dir(const std::filesystem::path& flag = {});

enum class ArchiveAccess {
    write,  // create catalog and store when missing; record the store in the catalog
    read,   // the catalog must exist; nothing is created or written (CatalogAccess::read,
            // StoreAccess::read)
};

struct Archive {
    Catalog catalog;
    StreamStore store;
};

struct ArchiveLocation {
    CatalogLocation db;           // flag value or empty
    std::filesystem::path store;  // flag value or empty
};

// Resolves both paths as above and opens them. For write access, a store given explicitly
// that differs from the one the catalog recorded is an invalid_argument error (the catalog's
// locations are relative to its store); a catalog with no recorded store records this one.
Result<Archive> open_archive(const ArchiveLocation& location, ArchiveAccess access,
                             StreamStoreOptions store_options = {});

}  // namespace pmc::storage
