#include "pmc/storage/fetch.hpp"

#include <string>

namespace pmc::storage {

namespace {

constexpr int k_lookup_attempts = 4;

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
    }
}

}  // namespace pmc::storage
