#pragma once
// The pmc stream, version 4. All integers little-endian; varint = LEB128 (7 bits a byte).
//
//   stream      := header base_chunk lod_chunk*            (lod_count - 1 LOD chunks)
//   header      := magic:"PMC\x1a" version:u16 flags:u16 bits:u8
//                  min_x:f64 min_y:f64 min_z:f64 step:f64
//                  vertices:varint faces:varint             (full-resolution counts)
//                  lod_count:varint first_convex_lod:varint
//                  lod_entry{lod_count}
//                  header_crc:u32                           (CRC-32 of every byte above)
//   lod_entry   := chunk_bytes:varint vertices:varint faces:varint lod_flags:u8 chunk_crc:u32
//   lod_flags   := bit 0: every face of this LOD is convex
//                  bit 1: this LOD refines precision by one bit (adaptive quantization)
//   flags       := bit 0: connectivity prediction allowed, bit 1: curvature prediction,
//                  bit 2: lifting, bit 3: adaptive quantization
//
// LOD 0's chunk is the base mesh (base_mesh.hpp); chunk k > 0 turns LOD k-1 into LOD k
// (lod_chunk.hpp). Every chunk is one complete range-coder session. The decimation chunks
// share one set of adaptive models: each starts from the state the previous decimation chunk
// left (lod_models.hpp; refinement chunks have their own), so a chunk decodes given the LODs
// before it, which a decoder always has. byte_end(k) = header size + chunk_bytes(0..k): a prefix of
// exactly byte_end(k) bytes decodes to LOD k. Each chunk's CRC-32 is checked before it is
// decoded, so corruption is an error, never a wrong mesh.
//
// Vertex numbering: the decoder numbers vertices in creation order (base mesh vertices in
// base-chunk order, then every LOD's inserted vertices in face-conquest order).

#include <cstdint>
#include <span>
#include <vector>

#include "pmc/codec/codec.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::codec {

inline constexpr std::uint8_t k_magic[4] = {'P', 'M', 'C', 0x1a};
// 2: models adapt with a shrinking step (range_coder.hpp) and chunks end with a short flush.
// 3: two-speed models, unary magnitude classes (models.hpp), chunk models carried over
// (lod_models.hpp) and edge contexts by patch degree.
// 4: edge symbols in the face conquest's order, without an edge conquest (lod_chunk.hpp).
// An older stream would decode to different symbols, so it is refused.
inline constexpr std::uint16_t k_format_version = 4;

inline constexpr std::uint16_t k_flag_connectivity_prediction = 1u << 0;
inline constexpr std::uint16_t k_flag_curvature_prediction = 1u << 1;
inline constexpr std::uint16_t k_flag_lifting = 1u << 2;
inline constexpr std::uint16_t k_flag_adaptive_quantization = 1u << 3;
inline constexpr std::uint16_t k_known_flags = 0x0f;

inline constexpr std::uint8_t k_lod_convex = 1u << 0;
inline constexpr std::uint8_t k_lod_refinement = 1u << 1;

struct ChunkEntry {
    std::uint64_t bytes = 0;
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    std::uint8_t flags = 0;
    std::uint32_t crc = 0;
};

struct Header {
    std::uint16_t flags = 0;
    int bits = 12;
    double min[3] = {0, 0, 0};
    double step = 1;
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    std::uint64_t first_convex_lod = 0;
    std::vector<ChunkEntry> chunks;
    std::uint64_t size = 0;  // bytes, when read
};

std::vector<std::uint8_t> write_header(const Header& header);

// Parses and checks the header (magic, version, CRC, plausibility of every count) without
// trusting any of it before it is checked.
Result<Header> read_header(std::span<const std::uint8_t> prefix);

StreamInfo stream_info(const Header& header);

}  // namespace pmc::codec
