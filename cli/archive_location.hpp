#pragma once
// The --db and --store flags of the commands that open the archive (add, list, show, serve),
// defined once so that they read and resolve alike (see pmc/storage/paths.hpp).

#include <string>

#include "pmc/storage/paths.hpp"

namespace CLI {
class App;
}

namespace pmc::cli {

struct LocationArgs {
    std::string db;
    std::string store;
};

void add_location_options(CLI::App* command, LocationArgs& args);

// Opens the archive the flags name; throws CommandError with the storage error on failure.
storage::Archive open_archive(const LocationArgs& args, storage::ArchiveAccess access);

}  // namespace pmc::cli
