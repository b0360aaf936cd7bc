#include "pmc/storage/fetch.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

namespace pmc::storage {

namespace {

// A writer that replaces a model removes its old stream right after its commit, so a reader
// whose snapshot names the old stream finds no file and looks again. Several replacements in a
// row can beat a slow reader (seen on a loaded 2-core machine with 4 immediate attempts), so
// later attempts wait a little longer each time: 1, 2, 4, ... ms, at most 64 ms, about 0.4 s
// in all before the reader gives up.
constexpr int k_lookup_attempts = 12;
constexpr int k_max_backoff_ms = 64;

// `vanished` is set when the entry was found but its stream file was not: a concurrent writer
// replaced the entry and removed the old stream after our snapshot.
Result<FetchedPrefix> fetch_once(Catalog& catalog, const StreamStore& store, std::string_view model,
                                 const LodChooser& choose, bool& vanished) {
    vanished = false;
    FetchedPrefix fetched;
    PMC_TRY_ASSIGN(fetched.entry, catalog.find(model));
    const CatalogEntry& entry = fetched.entry;
    if (!entry.has_stream()) {
        return make_error(
            ErrorCode::invalid_argument,
            "model \"" + entry.name + "\" has no stream: archiving it failed: " + entry.error);
    }
    PMC_TRY_ASSIGN(fetched.lod, choose(entry));
    if (fetched.lod >= entry.lods.size()) {
        return make_error(ErrorCode::internal, "LOD chooser returned " +
                                                   std::to_string(fetched.lod) + " of " +
                                                   std::to_string(entry.lods.size()));
    }
    const std::uint64_t byte_end = entry.lods[fetched.lod].byte_end;
    auto prefix = store.read_prefix(entry.stream->location, byte_end, &fetched.bytes_read);
    if (!prefix.ok()) {
        vanished = prefix.error().code == ErrorCode::not_found;
        return prefix.error().with_context("stream of \"" + entry.name + "\"");
    }
    fetched.prefix = std::move(prefix).value();
    return fetched;
}

}  // namespace

codec::StreamInfo stream_info_of(const CatalogEntry& entry) {
    codec::StreamInfo info;
    info.vertices = entry.vertices;
    info.faces = entry.faces;
    for (const LodRow& row : entry.lods) {
        codec::LodInfo lod;
        lod.byte_end = row.byte_end;
        lod.vertices = row.vertices;
        lod.faces = row.faces;
        lod.distortion = row.distortion;
        info.lods.push_back(lod);
    }
    return info;
}

Result<FetchedPrefix> fetch_prefix(Catalog& catalog, const StreamStore& store,
                                   std::string_view model, const LodChooser& choose) {
    for (int attempt = 1;; ++attempt) {
        bool vanished = false;
        auto fetched = fetch_once(catalog, store, model, choose, vanished);
        if (!vanished || attempt == k_lookup_attempts) {
            return fetched;
        }
        if (attempt > 1) {
            const int ms = std::min(k_max_backoff_ms, 1 << std::min(attempt - 2, 6));
            std::this_thread::sleep_for(std::chrono::milliseconds(ms));
        }
    }
}

}  // namespace pmc::storage
