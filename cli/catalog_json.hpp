#pragma once
// The catalog as JSON: the one definition of the objects `pmc list --json` and `pmc show --json`
// print and `pmc serve` answers /api/models and /api/models/NAME with, so the command line and
// the HTTP API cannot drift apart. The write_* functions write fields only: the caller opens and
// closes the object, and may add fields of its own.

#include <optional>
#include <vector>

#include "json_writer.hpp"
#include "pmc/storage/catalog.hpp"

namespace pmc::cli {

// Source bytes per stream byte; nullopt without a stream.
std::optional<double> ratio_of(const storage::CatalogEntry& entry);

// pmc's stream size over Draco's (below 1: pmc is smaller); nullopt without both sizes.
std::optional<double> versus_draco(const storage::CatalogEntry& entry);

// The fields of one `pmc list --json` element; `not_kept` is an array of strings, what the
// source holds that the stream does not keep (storage::CatalogEntry::not_kept).
void write_entry_fields(JsonWriter& json, const storage::CatalogEntry& entry);

// The array `pmc list --json` prints, one object per entry.
void write_entry_array(JsonWriter& json, const std::vector<storage::CatalogEntry>& entries);

// The fields of `pmc show --json`: the list fields, the source's stamp, the stream and the LOD
// table (`lods`: index, bytes = byte end, vertices, faces, rms, hausdorff; coarsest first).
void write_show_fields(JsonWriter& json, const storage::CatalogEntry& entry);

}  // namespace pmc::cli
