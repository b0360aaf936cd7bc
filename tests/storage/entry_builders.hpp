#pragma once
// Catalog entries for tests that need no codec: a plausible LOD table and stream reference.

#include <cstdint>
#include <string>
#include <vector>

#include "pmc/storage/catalog.hpp"

namespace pmc::storage::test {

// An archived entry whose LODs end at `byte_ends` (the last one is the stream's size), with
// vertex counts 10, 20, ... and faces twice that.
inline CatalogEntry archived_entry(const std::string& name,
                                   const std::vector<std::uint64_t>& byte_ends,
                                   const std::string& location) {
    CatalogEntry entry;
    entry.name = name;
    entry.source_path = "/archive/" + name + ".off";
    entry.stamp = SourceStamp{1234, 1'700'000'000'123'456'789, 0xfedcba9876543210ull};
    entry.input_format = "off";
    entry.degree_histogram = "3:10;4:20";
    entry.encoder_options = "bits=12 cp=1 curv=1 lift=1 aq=0";
    entry.status = EntryStatus::archived;
    entry.stream = StreamRef{location, byte_ends.back(), entry.stamp.size};
    entry.draco_bytes = 777;
    entry.draco_encode_seconds = 0.25;
    entry.draco_decode_seconds = 0.125;
    entry.encode_seconds = 1.5;
    entry.total_seconds = 2.5;
    for (std::size_t i = 0; i < byte_ends.size(); ++i) {
        const std::uint64_t vertices = 10 * (i + 1);
        // Stored distortions on all but the first LOD, so both kinds of row are exercised.
        std::optional<codec::SurfaceDistance> distortion;
        if (i > 0)
            distortion = codec::SurfaceDistance{0.01 / static_cast<double>(i),
                                                0.05 / static_cast<double>(i)};
        entry.lods.push_back(LodRow{static_cast<std::uint32_t>(i), byte_ends[i], vertices,
                                    2 * vertices, distortion});
    }
    entry.vertices = entry.lods.back().vertices;
    entry.faces = entry.lods.back().faces;
    return entry;
}

// A location of the store's form (32 hex digits + ".pmc") made from a small number.
inline std::string fake_location(unsigned n) {
    std::string hex = std::to_string(n);
    return std::string(32 - hex.size(), '0') + hex + ".pmc";
}

}  // namespace pmc::storage::test

#include <filesystem>

#include "pmc/storage/archiver.hpp"

namespace pmc::storage::test {

// What prepare_archive() would hand over for a stream of `bytes` whose LODs end at
// `byte_ends` (the last must be bytes.size()), built by hand so commit() can be tested without
// the encoder.
inline PreparedArchive prepared_stream(const std::string& name, const std::filesystem::path& source,
                                       std::vector<std::uint8_t> bytes,
                                       const std::vector<std::uint64_t>& byte_ends) {
    PreparedArchive prepared;
    prepared.request.name = name;
    prepared.request.source = source;
    prepared.stamp = SourceStamp{bytes.size() * 3, 42, 0x1234};
    prepared.input_format = "off";
    prepared.degree_histogram = {0, 0, 0, 4};
    codec::Encoded encoded;
    encoded.bytes = std::move(bytes);
    for (std::size_t i = 0; i < byte_ends.size(); ++i) {
        codec::LodInfo lod;
        lod.byte_end = byte_ends[i];
        lod.vertices = 4 + i;
        lod.faces = 4 + 2 * i;
        encoded.info.lods.push_back(lod);
    }
    prepared.vertices = encoded.info.lods.back().vertices;
    prepared.faces = encoded.info.lods.back().faces;
    prepared.encoded = std::move(encoded);
    prepared.draco_bytes = 99;
    return prepared;
}

inline PreparedArchive prepared_failure(const std::string& name,
                                        const std::filesystem::path& source,
                                        const std::string& error) {
    PreparedArchive prepared;
    prepared.request.name = name;
    prepared.request.source = source;
    prepared.stamp = SourceStamp{7, 8, 9};
    prepared.input_format = "obj";
    prepared.error = make_error(ErrorCode::invalid_mesh, error);
    return prepared;
}

}  // namespace pmc::storage::test
