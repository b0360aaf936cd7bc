#pragma once
// The pmc stream, version 7. All integers little-endian; varint = LEB128 (7 bits a byte).
//
//   stream      := header base_chunk table lod_chunk{lod_count - 1}
//   header      := magic:"PMC\x1a" version:u16 flags:u16 bits:u8
//                  min_x:f64 min_y:f64 min_z:f64 step:f64
//                  vertices:varint faces:varint             (full-resolution counts)
//                  lod_count:varint refinements:varint          (refinement LODs, < bits)
//                  base_entry table_bytes:varint
//                  [attributes]                             (flags bit 5 only)
//                  header_crc:u32                           (CRC-32 of every byte above)
//   attributes  := base_attribute_bytes:varint description_bytes:varint
//                  description[description_bytes]
//   description := attribute_count:varint attribute{attribute_count}
//                  metadata_count:varint (keyword:text text:text){metadata_count}
//   attribute   := name:text meaning:u8 scope:u8 type:u8 components:varint coding:u8 bits:u8
//                  attribute_flags:u8 component_names:texts labels:texts
//                  (min:f64 step:f64){components}            (quantized coding only)
//   attribute_flags := bit 0: progressive (every LOD carries it), bit 1: a presence channel
//   texts       := count:varint text{count};  text := length:varint byte{length}
//   (meaning, scope, type: mesh.hpp's AttributeMeaning, AttributeScope, ScalarType; coding:
//   codec.hpp's AttributeCoding; the channels each coding makes: attribute_plan.hpp)
//   base_entry  := lod_entry                                 (LOD 0, the base mesh)
//   table       := first_convex_lod:varint lod_entry{lod_count - 1} section* 0:varint
//                  table_crc:u32                            (CRC-32 of the table above)
//   lod_entry   := chunk_bytes:varint vertices:varint faces:varint lod_flags:u8 chunk_crc:u32
//   section     := tag:varint (> 0) length:varint payload[length]
//   lod_flags   := bit 0: every face of this LOD is convex
//                  bit 1: this LOD refines precision by one bit (adaptive quantization)
//                  bit 2: this LOD restores the input (the last LOD only; see below)
//   flags       := bit 0: connectivity prediction allowed, bit 1: curvature prediction,
//                  bit 2: lifting, bit 3: adaptive quantization, bit 4: exact positions (the
//                  restore LOD carries the input's coordinates bit for bit), bit 5: attributes,
//                  bit 6: the base mesh codes coincident vertices (base_mesh.hpp; set when
//                  the cut made copies)
//
// Layout: LOD 0 is the header and the base mesh alone, so the coarsest mesh costs no more than
// itself; the table that says where every finer LOD ends (and what it is) comes next, and is
// part of LOD 1's prefix. byte_end(0) = header size + base bytes; byte_end(k > 0) = that +
// table_bytes + chunk_bytes(1..k): a prefix of exactly byte_end(k) bytes decodes to LOD k. The
// last LOD ends with the stream: a stream of one LOD counts its table in LOD 0.
// Every chunk is one complete range-coder session; its CRC-32 is checked before it is decoded,
// so corruption is an error, never a wrong mesh. Bytes past the last LOD are an error.
//
// Sections extend the table: tags come in increasing order, each at most once. A tag whose bit
// 0 is set is required (a reader that does not know it must refuse the stream); an unknown
// tag with bit 0 clear is skipped. Later versions add sections (per-LOD parts of the chunks,
// data for the full mesh alone) rather than reshaping the table. Version 5 defines:
//   tag 2, distortion (optional): {rms:u16 hausdorff:u16}{lod_count}, LOD 0 first: each LOD's
//        symmetric surface distance to the input (distance.hpp; polygons triangulated as
//        Triangulation::surface), relative to the input's bounding-box diagonal, as a
//        distance code (encode_distance() below; rounded up, so a stored figure is never
//        below the measured one).
// Version 7 adds:
//   tag 3, attribute bytes (required; with flags bit 5 only): attribute_bytes:varint{lod_count -
//   1},
//        LOD 1 first: how many of each chunk's last bytes are its attributes' part.
//
// Attributes (flags bit 5; Mesh::attributes and Mesh::metadata): the header's description says
// what each attribute is and how it is coded (attribute_plan.hpp), and holds the metadata lines;
// every chunk then ends with its attributes' part (base_attribute_bytes for the base mesh, tag 3
// for the others; a refinement LOD's is empty), each one range-coder session but the restore LOD's:
//   base part:    the progressive attributes' rows of the base mesh's vertices in decoded order,
//                 each predicted by its neighbours decoded before it (lod_chunk.hpp's
//                 append_base_rings()); empty when no attribute is progressive;
//   LOD part:     the rows of the LOD's inserted vertices, predicted by their rings;
//   restore part: (length:varint sequence[length]) for each attribute that has rows there, in
//                 order: a last-LOD-only attribute's for every face, a progressive corner or face
//                 attribute's for the loose and repeated faces (attribute_layout.hpp).
// Sequences and ring predictions: attribute_chunk.hpp. A decoder that wants the geometry alone
// reads each chunk without its attributes' part. A stream without attributes is byte for byte what
// version 6 wrote, but for its version.
//
// LOD 0's chunk is the base mesh (base_mesh.hpp); chunk k > 0 turns LOD k-1 into LOD k
// (lod_chunk.hpp), but for a restore LOD's (restore_chunk.hpp).
//
// Restore LOD: an input that is not a 2-manifold surface (non-manifold edges or vertices,
// inconsistent orientation, faces of fewer than 3 vertices or with a vertex twice, lines,
// points) is cut into one (surface_cut.hpp); every LOD but the last is that surface, decimated
// and refined as any other, and the last LOD's chunk stitches the surface's copies of a
// vertex back together and adds the loose faces, lines and points: its mesh is the input,
// with the input's counts, the only LOD that may be non-manifold. It may have fewer vertices
// than the LOD before it (the copies). Its distortion is the surface's before it. With exact
// positions (flags bit 4) the restore LOD also gives every vertex its input coordinates
// (exact_positions.hpp), and every stream has one; otherwise a 2-manifold input has none. The
// decimation chunks share one set of adaptive models: each starts from the state the previous
// decimation chunk left (lod_models.hpp; refinement chunks have their own), so a chunk decodes
// given the LODs before it, which a decoder always has.
//
// Positions: the grid's nodes (quantize.hpp): cell index i on an axis is min + i * step.
//
// Vertex numbering: the decoder numbers vertices in creation order (base mesh vertices in
// base-chunk order, then every LOD's inserted vertices in face-conquest order).

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "attribute_plan.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/distance.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::codec {

inline constexpr std::uint8_t k_magic[4] = {'P', 'M', 'C', 0x1a};
// 2: models adapt with a shrinking step (range_coder.hpp) and chunks end with a short flush.
// 3: two-speed models, unary magnitude classes (models.hpp), chunk models carried over
// (lod_models.hpp) and edge contexts by patch degree.
// 4: edge symbols in the face conquest's order, without an edge conquest (lod_chunk.hpp).
// 5: the table after the base mesh, sections (per-LOD distortion), positions on grid nodes.
// 6: the restore LOD (non-manifold input, loose faces, lines and points, exact positions).
// 7: attributes and metadata lines (flags bit 5, the header's description, section 3); the
// base mesh's coincident vertices (flags bit 6).
// An older stream would decode to different symbols, so it is refused.
inline constexpr std::uint16_t k_format_version = 7;

inline constexpr std::uint16_t k_flag_connectivity_prediction = 1u << 0;
inline constexpr std::uint16_t k_flag_curvature_prediction = 1u << 1;
inline constexpr std::uint16_t k_flag_lifting = 1u << 2;
inline constexpr std::uint16_t k_flag_adaptive_quantization = 1u << 3;
inline constexpr std::uint16_t k_flag_exact_positions = 1u << 4;
inline constexpr std::uint16_t k_flag_attributes = 1u << 5;
inline constexpr std::uint16_t k_flag_base_coincidences = 1u << 6;
inline constexpr std::uint16_t k_known_flags = 0x7f;

inline constexpr std::uint8_t k_lod_convex = 1u << 0;
inline constexpr std::uint8_t k_lod_refinement = 1u << 1;
inline constexpr std::uint8_t k_lod_restore = 1u << 2;

inline constexpr std::uint64_t k_section_distortion = 2;
inline constexpr std::uint64_t k_section_attribute_bytes = 3;

// Distances as 16-bit codes: 0 is zero, 0xffff infinity (a LOD with no surface where the
// input has one), and c in 1..64512 is (1024 + m) * 2^(e - 60) with e * 1024 + m = c - 1:
// 10 bits of mantissa (0.1%) from about 1e-15 to 8000. Decoding is exact (ldexp).
std::uint16_t encode_distance(double distance);  // rounds up
double decode_distance(std::uint16_t code);

struct ChunkEntry {
    std::uint64_t bytes = 0;
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    std::uint8_t flags = 0;
    std::uint32_t crc = 0;
    std::optional<SurfaceDistance> distortion;  // from the distortion section
    std::uint64_t attribute_bytes = 0;          // the chunk's last bytes that are attributes
};

struct Header {
    std::uint16_t flags = 0;
    int bits = 12;
    double min[3] = {0, 0, 0};
    double step = 1;
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    std::uint64_t lod_count = 0;
    std::uint64_t refinements =
        0;  // adaptive-quantization LODs: the base is that many bits coarser
    std::uint64_t first_convex_lod = 0;
    // chunks[0] is the base mesh; the others are known once the table is read (has_table).
    std::vector<ChunkEntry> chunks;
    bool has_table = false;
    std::uint64_t size = 0;         // header bytes, when read
    std::uint64_t table_bytes = 0;  // the table's size, checksum included
    // With flags bit 5: what each attribute is, and the metadata lines.
    std::vector<AttributePlan> attributes;
    std::vector<MetadataLine> metadata;

    // Where LOD k's chunk starts and where its prefix ends (k > 0 needs the table's offset only).
    std::uint64_t table_offset() const { return size + chunks[0].bytes; }
    std::uint64_t stream_bytes() const;  // needs the table
};

// The header and the table (with their checksums), for a complete list of LODs.
std::vector<std::uint8_t> write_header(const Header& header);
std::vector<std::uint8_t> write_table(const Header& header);

// Parses and checks the header (magic, version, CRC, plausibility of every count) without
// trusting any of it before it is checked, then the table when `prefix` holds it whole
// (has_table); a prefix that ends between the header and the table's end gives the base alone.
Result<Header> read_header(std::span<const std::uint8_t> prefix);

// The header as the public type; its lods are every LOD with the table, LOD 0 alone without.
StreamInfo stream_info(const Header& header);

}  // namespace pmc::codec
