#include "archive_location.hpp"

#include <CLI/CLI.hpp>

#include "commands.hpp"

namespace pmc::cli {

void add_location_options(CLI::App* command, LocationArgs& args) {
    command->add_option("--db", args.db,
                        "Catalog: a SQLite file or a postgresql:// URI "
                        "(default: $PMC_DB, else the per-user data dir)");
    command->add_option("--store", args.store,
                        "Stream store (default: $PMC_STORE, else the one the catalog records)");
}

storage::Archive open_archive(const LocationArgs& args, storage::ArchiveAccess access) {
    auto archive = storage::open_archive({args.db, args.store}, access);
    if (!archive.ok()) {
        throw CommandError(archive.error());
    }
    return std::move(*archive);
}

}  // namespace pmc::cli
