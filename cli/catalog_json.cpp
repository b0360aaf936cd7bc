#include "catalog_json.hpp"

#include "distortion_format.hpp"

#include <string_view>

#include "pmc/storage/source_stamp.hpp"

namespace pmc::cli {

using storage::CatalogEntry;

namespace {

template <typename T>
void optional_field(JsonWriter& json, std::string_view name, const std::optional<T>& value) {
    json.key(name);
    if (value) {
        json.value(*value);
    } else {
        json.null();
    }
}

}  // namespace

std::optional<double> ratio_of(const CatalogEntry& entry) {
    if (!entry.stream || entry.stream->bytes == 0) {
        return std::nullopt;
    }
    return static_cast<double>(entry.stream->source_bytes) /
           static_cast<double>(entry.stream->bytes);
}

std::optional<double> versus_draco(const CatalogEntry& entry) {
    if (!entry.stream || !entry.draco_bytes || *entry.draco_bytes == 0) {
        return std::nullopt;
    }
    return static_cast<double>(entry.stream->bytes) / static_cast<double>(*entry.draco_bytes);
}

void write_entry_fields(JsonWriter& json, const CatalogEntry& entry) {
    json.field("name", entry.name);
    json.field("status", storage::status_name(entry.status));
    json.field("error", entry.error);
    json.field("kept_previous_stream",
               entry.status == storage::EntryStatus::failed && entry.has_stream());
    json.field("source", entry.source_path);
    // Of the source the served stream was made from (the failed attempt's is in `pmc show`).
    json.field("source_bytes", entry.stream ? entry.stream->source_bytes : entry.stamp.size);
    json.field("input_format", entry.input_format);
    json.field("vertices", entry.vertices);
    json.field("faces", entry.faces);
    optional_field(json, "bytes", entry.stream ? std::optional(entry.stream->bytes) : std::nullopt);
    optional_field(json, "draco_bytes", entry.draco_bytes);
    optional_field(json, "ratio", ratio_of(entry));
    optional_field(json, "vs_draco", versus_draco(entry));
    json.key("not_kept");
    json.begin_array();
    for (const std::string& item : entry.not_kept)
        json.value(item);
    json.end_array();
}

void write_entry_array(JsonWriter& json, const std::vector<CatalogEntry>& entries) {
    json.begin_array();
    for (const CatalogEntry& entry : entries) {
        json.begin_object();
        write_entry_fields(json, entry);
        json.end_object();
    }
    json.end_array();
}

void write_show_fields(JsonWriter& json, const CatalogEntry& entry) {
    write_entry_fields(json, entry);
    json.field("content_hash", storage::hash_to_hex(entry.stamp.content_hash));
    json.field("source_mtime_ns", entry.stamp.mtime_ns);
    json.field("degree_histogram", entry.degree_histogram);
    json.field("encoder_options", entry.encoder_options);
    optional_field(json, "stream",
                   entry.stream ? std::optional(entry.stream->location) : std::nullopt);
    json.field("encode_seconds", entry.encode_seconds);
    json.field("total_seconds", entry.total_seconds);
    optional_field(json, "draco_encode_seconds", entry.draco_encode_seconds);
    optional_field(json, "draco_decode_seconds", entry.draco_decode_seconds);
    json.field("updated_at", entry.updated_at);
    json.key("lods");
    json.begin_array();
    for (const storage::LodRow& lod : entry.lods) {
        json.begin_object();
        json.field("index", lod.index);
        json.field("bytes", lod.byte_end);
        json.field("vertices", lod.vertices);
        json.field("faces", lod.faces);
        write_distortion_fields(json, lod.distortion);
        json.end_object();
    }
    json.end_array();
}

}  // namespace pmc::cli
