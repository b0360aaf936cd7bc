#include "pmc/storage/paths.hpp"

#include "pmc/storage/archiver.hpp"

#include <algorithm>
#include <cstdlib>
#include <system_error>

#include "pmc/io/file.hpp"
#include "pmc/io/printable.hpp"

namespace pmc::storage {

namespace {

std::filesystem::path environment_path(const char* variable) {
    const char* value = std::getenv(variable);
    return value != nullptr ? std::filesystem::path(value) : std::filesystem::path();
}

std::filesystem::path absolute_or_same(const std::filesystem::path& path) {
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(path, ec);
    return ec ? path : absolute.lexically_normal();
}

bool same_directory(const std::filesystem::path& a, const std::filesystem::path& b) {
    std::error_code ec;
    if (std::filesystem::equivalent(a, b, ec)) {
        return true;
    }
    return absolute_or_same(a) == absolute_or_same(b);
}

Result<std::filesystem::path> choose_store(Catalog& catalog, const ArchiveLocation& location,
                                           ArchiveAccess access) {
    const std::optional<std::filesystem::path> asked = explicit_store_dir(location.store);
    PMC_TRY_ASSIGN(const std::optional<std::filesystem::path> recorded, catalog.recorded_store());
    if (access == ArchiveAccess::write && asked && recorded && !same_directory(*asked, *recorded)) {
        return make_error(ErrorCode::invalid_argument,
                          catalog.location().display() + " keeps its streams in " +
                              recorded->string() + ", not " + asked->string() + "; pass --store " +
                              recorded->string() + " (or another --db)");
    }
    if (asked) {
        return absolute_or_same(*asked);
    }
    if (recorded) {
        return *recorded;
    }
    if (catalog.location().is_postgres()) {
        // Several machines may share a server; a directory is only ever one machine's choice.
        return make_error(ErrorCode::invalid_argument,
                          catalog.location().display() +
                              " records no stream store yet: pass --store or set $PMC_STORE");
    }
    // Beside the catalog: <data>/catalog.sqlite and <data>/streams for the defaults.
    return absolute_or_same(catalog.location().sqlite_path()).parent_path() / "streams";
}

}  // namespace

Result<std::filesystem::path> default_data_dir() {
    // The XDG spec ignores relative values.
    const std::filesystem::path xdg = environment_path("XDG_DATA_HOME");
    if (!xdg.empty() && xdg.is_absolute()) {
        return xdg / "pmc";
    }
    const std::filesystem::path home = environment_path("HOME");
    if (home.empty()) {
        return make_error(ErrorCode::invalid_argument,
                          "neither XDG_DATA_HOME nor HOME is set; pass --db and --store");
    }
    return home / ".local" / "share" / "pmc";
}

Result<CatalogLocation> resolve_db_path(const CatalogLocation& flag) {
    if (!flag.empty()) {
        return flag;
    }
    const char* from_environment = std::getenv("PMC_DB");
    if (from_environment != nullptr && *from_environment != '\0') {
        return CatalogLocation(from_environment);
    }
    PMC_TRY_ASSIGN(const std::filesystem::path data, default_data_dir());
    return CatalogLocation(data / "catalog.sqlite");
}

std::optional<std::filesystem::path> explicit_store_dir(const std::filesystem::path& flag) {
    if (!flag.empty()) {
        return flag;
    }
    const std::filesystem::path from_environment = environment_path("PMC_STORE");
    if (!from_environment.empty()) {
        return from_environment;
    }
    return std::nullopt;
}

Result<Archive> open_archive(const ArchiveLocation& location, ArchiveAccess access,
                             StreamStoreOptions store_options) {
    PMC_TRY_ASSIGN(const CatalogLocation db, resolve_db_path(location.db));
    CatalogOptions options;
    options.access = access == ArchiveAccess::write ? CatalogAccess::create : CatalogAccess::read;
    if (access == ArchiveAccess::write && !db.is_postgres() && db.sqlite_path().has_parent_path()) {
        const std::filesystem::path parent = db.sqlite_path().parent_path();
        std::error_code ec;
        std::filesystem::create_directories(parent, ec);
        if (ec) {
            return make_error(ErrorCode::io_error,
                              parent.string() + ": cannot create: " + ec.message());
        }
    }
    PMC_TRY_ASSIGN(Catalog catalog, Catalog::open(db, options));
    PMC_TRY_ASSIGN(const std::filesystem::path store_dir, choose_store(catalog, location, access));
    store_options.access = access == ArchiveAccess::write ? StoreAccess::write : StoreAccess::read;
    PMC_TRY_ASSIGN(StreamStore store, StreamStore::open(store_dir, std::move(store_options)));
    if (access == ArchiveAccess::write) {
        PMC_TRY_ASSIGN(const std::optional<std::filesystem::path> recorded,
                       catalog.recorded_store());
        if (!recorded) {
            PMC_TRY(catalog.record_store(store.directory()));
        }
    }
    return Archive{std::move(catalog), std::move(store)};
}

// Declared in archiver.hpp; defined here, with the other path rules, so that it links without
// the codec.
Result<std::string> archive_name(const std::filesystem::path& source,
                                 const std::filesystem::path& root) {
    std::string name = source.stem().string();
    if (!root.empty()) {
        const std::optional<std::filesystem::path> relative = io::relative_within(source, root);
        if (!relative) {
            return make_error(ErrorCode::invalid_argument,
                              io::quoted(source.string()) + " is not below the root " +
                                  io::quoted(root.string()) +
                                  ": names are paths relative to it (give another --root, or "
                                  "none to name the file by its stem)");
        }
        name = (relative->parent_path() / relative->stem()).generic_string();
    }
    if (Status checked = check_archive_name(name); !checked.ok())
        return checked.error().with_context(io::quoted(source.string()));
    return name;
}

}  // namespace pmc::storage
