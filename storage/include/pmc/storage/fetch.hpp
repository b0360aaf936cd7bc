#pragma once
// Reading one LOD of an archived model: what pmc-get does, as a library function so that tests
// can check its one promise, that it reads exactly the chosen LOD's prefix of the stream
// (lods[k].byte_end bytes from offset 0) and nothing more.
//
// Readers and a concurrent writer: the entry and its LOD table come from one snapshot. If the
// writer replaces the entry and removes the old stream between that snapshot and the open, the
// open fails with not_found; the model is then looked up again (a few times) and the new stream
// read. A stream opened before its removal stays readable (POSIX unlink semantics).

#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "pmc/codec/codec.hpp"
#include "pmc/codec/status.hpp"
#include "pmc/storage/catalog.hpp"
#include "pmc/storage/stream_store.hpp"

namespace pmc::storage {

// Picks the LOD index to read for an entry (e.g. pmc::cli::choose_lod on stream_info_of()).
using LodChooser = std::function<Result<std::uint32_t>(const CatalogEntry& entry)>;

struct FetchedPrefix {
    CatalogEntry entry;
    std::uint32_t lod = 0;
    std::vector<std::uint8_t> prefix;  // exactly entry.lods[lod].byte_end bytes
    std::uint64_t bytes_read = 0;      // what the reads returned; equals prefix.size()
};

// The entry's LOD table as the codec's StreamInfo (lods, vertices and faces filled; what
// pmc::cli::choose_lod needs).
codec::StreamInfo stream_info_of(const CatalogEntry& entry);

// Finds `model` (Catalog::find: exact or unique suffix), asks `choose` for the LOD and reads
// its prefix. Errors: those of find() (with close matches); invalid_argument for an entry
// without a stream (its failure message included); the chooser's error; not_found (after the
// retries), truncated_stream or io_error from the store.
Result<FetchedPrefix> fetch_prefix(Catalog& catalog, const StreamStore& store,
                                   std::string_view model, const LodChooser& choose);

// Whether a decode gives the stream's attributes and metadata lines, or the geometry alone
// (codec::DecodeLimits::attributes).
enum class FetchAttributes : std::uint8_t { yes, no };

// Decodes a fetched prefix (max_lod = the chosen LOD) and checks that it reached exactly that
// LOD with the counts the catalog records; corrupt_stream otherwise.
Result<codec::Decoded> decode_prefix(const FetchedPrefix& fetched,
                                     FetchAttributes attributes = FetchAttributes::yes);

}  // namespace pmc::storage
