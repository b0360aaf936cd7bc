#include "fuzz_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "checksum.hpp"
#include "format.hpp"
#include "pmc/codec/validate.hpp"

namespace pmc::fuzz {

namespace {

constexpr std::size_t k_max_header_search = std::size_t{1} << 20;

bool truncated(std::span<const std::uint8_t> prefix) {
    const Result<codec::Header> header = codec::read_header(prefix);
    return !header.ok() && header.error().code == ErrorCode::truncated_stream;
}

// The header reader reads from the front, so "the prefix is too short" holds for every prefix
// shorter than the end of the header's CRC (or of its first corrupt field) and for none longer:
// a binary search finds that end. Then the four bytes before it are the CRC if writing the
// CRC of what precedes them makes the header read.
void rewrite_header_checksum(std::vector<std::uint8_t>& stream) {
    std::size_t low = 0, high = std::min(stream.size(), k_max_header_search);
    if (high < 4 || truncated(std::span(stream).first(high)))
        return;
    while (low < high) {
        const std::size_t middle = low + (high - low) / 2;
        if (truncated(std::span(stream).first(middle)))
            low = middle + 1;
        else
            high = middle;
    }
    if (low < 4)
        return;
    const std::size_t crc_at = low - 4;
    std::uint8_t saved[4];
    std::copy_n(stream.begin() + static_cast<std::ptrdiff_t>(crc_at), 4, saved);
    const std::uint32_t crc = codec::crc32(std::span(stream).first(crc_at));
    for (int i = 0; i < 4; ++i)
        stream[crc_at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
    if (!codec::read_header(std::span(stream).first(low)).ok())
        std::copy_n(saved, 4, stream.begin() + static_cast<std::ptrdiff_t>(crc_at));
}

// Canonical form of an oriented cycle: rotated to start at its smallest vertex.
std::vector<std::uint32_t> canonical(std::vector<std::uint32_t> cycle) {
    std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
    return cycle;
}

}  // namespace

void check(bool condition, const char* what) {
    if (condition)
        return;
    std::fprintf(stderr, "pmc fuzz check failed: %s\n", what);
    std::abort();
}

void rewrite_checksums(std::vector<std::uint8_t>& stream) {
    rewrite_header_checksum(stream);
    Result<codec::Header> header = codec::read_header_alone(stream);
    if (!header.ok())
        return;
    // Each record's CRC covers its entry and chunk and follows them (format.hpp).
    std::uint64_t offset = header->size;
    codec::ChunkEntry previous;
    for (std::size_t k = 0; k < header->lod_count && offset < stream.size(); ++k) {
        codec::ChunkEntry entry;
        std::size_t entry_size = 0;
        if (!codec::read_entry(header->version, header->flags, std::span(stream).subspan(offset),
                               k == 0 ? nullptr : &previous, k, entry, entry_size)
                 .ok())
            break;
        const std::uint64_t crc_at = offset + entry_size + entry.bytes;
        if (crc_at + 4 > stream.size())
            break;
        const std::uint32_t crc = codec::crc32(std::span(stream).subspan(offset, crc_at - offset));
        for (int i = 0; i < 4; ++i)
            stream[crc_at + static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(crc >> (8 * i));
        previous = entry;
        offset = crc_at + 4;
    }
    // The codec's writer: a header with non-minimal varints comes back shorter; the records
    // follow it as before.
    std::vector<std::uint8_t> rewritten = codec::write_header(*header);
    rewritten.insert(rewritten.end(), stream.begin() + static_cast<std::ptrdiff_t>(header->size),
                     stream.end());
    stream = std::move(rewritten);
}

void check_decoded(const codec::Decoded& decoded) {
    check(decoded.lod < decoded.info.lods.size(), "decoded LOD within the LOD table");
    const codec::LodInfo& lod = decoded.info.lods[decoded.lod];
    check(decoded.mesh.vertex_count() == lod.vertices, "decoded vertex count = LOD table's");
    check(decoded.mesh.face_count() == lod.faces, "decoded face count = LOD table's");
    if (lod.restores_input) {
        check(check_mesh_elements(decoded.mesh).ok(), "a restored mesh's indices are in range");
    } else {
        check(validate_mesh(decoded.mesh).ok(), "a decoded mesh is a valid 2-manifold");
    }
}

void check_round_trip(const Mesh& original, const codec::Encoded& encoded, const Mesh& decoded) {
    const std::vector<std::uint32_t>& order = encoded.vertex_order;
    check(decoded.vertex_count() == original.vertex_count(), "round trip keeps the vertex count");
    check(order.size() == decoded.vertex_count(), "vertex_order covers every vertex");
    check(decoded.face_count() == original.face_count(), "round trip keeps the face count");
    const double step = encoded.info.step;
    for (std::size_t v = 0; v < decoded.vertex_count(); ++v) {
        check(order[v] < original.vertex_count(), "vertex_order in range");
        for (int a = 0; a < 3; ++a) {
            const double in = original.positions[order[v]][a];
            const double out = decoded.positions[v][a];
            // Half a cell, plus rounding: a cell is only a few ulps wide at 24 bits.
            const double slack = 1e-9 * step + 8 * std::fabs(std::nextafter(in, INFINITY) - in);
            check(std::fabs(out - in) <= step / 2 + slack, "every vertex within half a cell");
            if (encoded.info.options.exact_positions) {
                check(std::memcmp(&in, &out, sizeof in) == 0,
                      "exact positions restore every coordinate bit for bit");
            }
        }
    }
    std::vector<std::vector<std::uint32_t>> want, got;
    for (std::size_t f = 0; f < original.face_count(); ++f) {
        const auto face = original.face(f);
        want.push_back(canonical({face.begin(), face.end()}));
    }
    for (std::size_t f = 0; f < decoded.face_count(); ++f) {
        std::vector<std::uint32_t> cycle;
        for (const std::uint32_t v : decoded.face(f))
            cycle.push_back(order[v]);
        got.push_back(canonical(std::move(cycle)));
    }
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    check(want == got, "round trip keeps every polygon as an oriented cycle");
    check(decoded.line_offsets == original.line_offsets, "round trip keeps the lines' lengths");
    for (std::size_t i = 0; i < original.line_indices.size(); ++i)
        check(order[decoded.line_indices[i]] == original.line_indices[i], "lines kept");
    check(decoded.point_indices.size() == original.point_indices.size(), "points kept");
    for (std::size_t i = 0; i < original.point_indices.size(); ++i)
        check(order[decoded.point_indices[i]] == original.point_indices[i], "points kept");
}

}  // namespace pmc::fuzz
