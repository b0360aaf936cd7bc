#pragma once
// The pmc stream, version 13. All integers little-endian; varint = LEB128 (7 bits a byte);
// zigzag = a signed value as a varint (0, -1, 1, -2, ... as 0, 1, 2, 3, ...).
//
//   stream      := header lod_record{lod_count}
//   header      := magic:"PMC\x1a" version:u16 flags:u16 bits:u8
//                  min_x:f64 min_y:f64 min_z:f64 step:f64
//                  vertices:varint faces:varint             (full-resolution counts)
//                  lod_count:varint refinements:varint          (refinement LODs, < bits)
//                  first_convex_lod:varint
//                  [description_bytes:varint description[description_bytes]]  (flags bit 5)
//                  section* 0:varint
//                  header_crc:u32                           (CRC-32 of every byte above)
//   lod_record  := lod_entry chunk[chunk_bytes] record_crc:u32  (CRC-32 of entry and chunk)
//   lod_entry   := chunk_bytes:varint vertex_change:zigzag face_change:zigzag lod_flags:u8
//                  [rms:u16 hausdorff:u16]                  (flags bit 7)
//                  [attribute_bytes:varint]                 (flags bit 5)
//                  [section* 0:varint]                      (lod_flags bit 7; before version
//                                                            11 always there)
//   section     := tag:varint (> 0) length:varint payload[length]
//   description := attribute_count:varint attribute{attribute_count}
//                  metadata_count:varint (keyword:text text:text){metadata_count}
//   attribute   := name:text meaning:u8 scope:u8 type:u8 components:varint coding:u8 bits:u8
//                  attribute_flags:u8 component_names:texts labels:texts
//                  (min:f64 step:f64){components}            (quantized coding only)
//   attribute_flags := bit 0: progressive (every LOD carries it), bit 1: a presence channel
//   texts       := count:varint text{count};  text := length:varint byte{length}
//   (meaning, scope, type: mesh.hpp's AttributeMeaning, AttributeScope, ScalarType; coding:
//   codec.hpp's AttributeCoding; the channels each coding makes: attribute_plan.hpp)
//   lod_flags   := bit 0: every face of this LOD is convex
//                  bit 1: this LOD refines precision by one bit (adaptive quantization)
//                  bit 2: this LOD restores the input (the last LOD only; see below)
//                  bit 3: this LOD's step was not lifted (version 11 on; flags bit 2 set,
//                         a decimation chunk only: lifting.hpp)
//                  bit 7: the entry has sections (version 11 on)
//   flags       := bit 0: connectivity prediction allowed, bit 1: curvature prediction,
//                  bit 2: lifting, bit 3: adaptive quantization, bit 4: exact positions (the
//                  restore LOD carries the input's coordinates bit for bit), bit 5: attributes,
//                  bit 6: the base mesh codes coincident vertices (base_mesh.hpp; set when
//                  the cut made copies), bit 7: every entry carries its LOD's distortion
//
// Layout: each LOD's entry (its chunk's size, its counts as changes from the LOD before, LOD
// 0's from nothing, its flags and figures) comes right before its chunk, so a LOD's prefix
// holds the entries of the LODs up to it and no other: byte_end(k) is the end of record k,
// and a prefix of exactly byte_end(k) bytes decodes to LOD k. The records follow each other
// with no gap; the last ends with the stream, and bytes past it are an error. A reader that
// fetches a stream piece by piece reads the header, then each entry at the end of the record
// before it (LodTableReader in codec.hpp), skipping the chunks.
// Every chunk is one complete range-coder session; its record's CRC-32 (over the entry and the
// chunk) is checked before it is decoded, so corruption is an error, never a wrong mesh.
//
// Sections extend the header and the entries: tags come in increasing order, each at most
// once. A tag whose bit 0 is set is required (a reader that does not know it must refuse the
// stream); an unknown tag with bit 0 clear is skipped. Later versions add sections (whole-
// stream data in the header's, per-LOD data in the entries') rather than reshaping the
// records. Versions 8 and 9 define none.
// The distortion fields (flags bit 7): the LOD's symmetric surface distance to the input
// (distance.hpp; polygons triangulated as Triangulation::surface), relative to the input's
// bounding-box diagonal, as distance codes (encode_distance() below; rounded up, so a stored
// figure is never below the measured one).
//
// Attributes (flags bit 5; Mesh::attributes and Mesh::metadata): the header's description says
// what each attribute is and how it is coded (attribute_plan.hpp), and holds the metadata lines;
// every chunk then ends with its attributes' part (its entry's attribute_bytes; a refinement
// LOD's is empty), each one range-coder session but the restore LOD's:
//   base part:    the progressive attributes' rows of the base mesh's vertices in decoded order,
//                 each predicted by its neighbours decoded before it (lod_chunk.hpp's
//                 append_base_rings()); empty when no attribute is progressive;
//   LOD part:     the rows of the LOD's inserted vertices, predicted by their rings;
//   restore part: (length:varint sequence[length]) for each attribute that has rows there, in
//                 order: a last-LOD-only attribute's for every face, a progressive corner or face
//                 attribute's for the loose and repeated faces (attribute_layout.hpp).
// Sequences and ring predictions: attribute_chunk.hpp. A decoder that wants the geometry alone
// reads each chunk without its attributes' part.
//
// LOD 0's chunk is the base mesh (base_mesh.hpp); chunk k > 0 turns LOD k-1 into LOD k
// (lod_chunk.hpp), but for a restore LOD's (restore_chunk.hpp). From version 10 a chunk may put
// vertices back on boundaries: a patch face with exactly one edge on a hole carries one more
// symbol (from version 11 one with any, and with several, which), and a boundary centre is
// predicted at that edge's midpoint and goes back into the hole's loop; a boundary centre whose
// hole edge repeats an earlier one's positions (a seam pair) may take that one's residual with one
// symbol (lod_chunk.hpp). Vertices on holes are not lifted (lifting.hpp), and the base mesh refers
// copies to each other by copy (base_mesh.hpp). From version 13 a patch face of a coarse LOD's
// chunk (chords_allowed()) may be a chord vertex's (a vertex with two edges, between two faces
// or in one face beside a hole): the chunk says which two of its corners the vertex joins, and
// the decoder splits the face there (lod_chunk.hpp, decimation.hpp).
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
// 8: each LOD's entry beside its chunk instead of a table after the base mesh (a coarse LOD's
// prefix holds no entry of a finer one), counts as changes, distortion flagged (bit 7).
// 9: the base mesh's faces entered by a gate leave their first two corners to the gate queue
// (base_mesh.hpp's BaseCoding::gates).
// 10: boundary vertices removed as centres, each patch face with one hole edge saying whether
// its centre was on it (lod_chunk.hpp, decimation.hpp); the base mesh's coincident vertices
// are exactly the cut's copies, and lifting never moves them (base_mesh.hpp, lifting.hpp).
// 11: a LOD's flags may say its step was not lifted (bit 3; the encoder lifts a step only
// where it brings the coarse vertices nearer the input), an entry has sections only when its
// flags say so (bit 7), so no terminator; the base mesh may predict a position by the mean
// of its neighbours decoded before it (base_mesh.hpp); a boundary centre's patch face may have
// other hole edges, and the chunk says which is its (lod_chunk.hpp).
// 12: an edge symbol's context has the angle the edge subtends at its patch's centre instead
// of the patch's degree, and the angles of the face across at the edge's ends (lod_chunk.hpp).
// 13: chord vertices (two edges) removed too: in a chunk of a coarse LOD (chords_allowed()),
// each patch face says whether its centre was one, and which corners it joins (lod_chunk.hpp,
// decimation.hpp).
// Versions before 8 would decode to different symbols, so they are refused.
inline constexpr std::uint16_t k_format_version = 13;
inline constexpr std::uint16_t k_boundary_centres_version = 10;
inline constexpr std::uint16_t k_unlifted_steps_version = 11;
inline constexpr std::uint16_t k_base_neighbour_mean_version = 11;
inline constexpr std::uint16_t k_several_hole_edges_version = 11;
inline constexpr std::uint16_t k_edge_angle_version = 12;
inline constexpr std::uint16_t k_chord_version = 13;
// Version 13 on: the chunk that makes a LOD of `lod_vertices` (its entry's count) has chord
// symbols when the stream has at least k_chord_stream_vertices (the header's count) and the LOD
// fewer than 1 / k_chord_divisor of them. Chords are what keeps a large mesh's coarse LODs from
// shrinking; in the fine steps their merged faces cost more in later steps than they save, and
// a small mesh's stream gains more by the LOD records they would add than by a smaller LOD 0.
inline constexpr std::uint64_t k_chord_divisor = 32;
inline constexpr std::uint64_t k_chord_stream_vertices = 4096;
inline bool chords_allowed(std::uint64_t lod_vertices, std::uint64_t stream_vertices) {
    return stream_vertices >= k_chord_stream_vertices &&
           lod_vertices <
               stream_vertices / k_chord_divisor + (stream_vertices % k_chord_divisor != 0 ? 1 : 0);
}
// Stability: version 8 is the first stable version. Every later build decodes every version
// from k_first_stable_version to k_format_version, byte for byte as the build that wrote it
// (tests/codec/golden/stable holds streams of each with what they decode to, and never
// changes): a later format adds a version, branches on Header::version wherever it differs,
// and keeps every stable version's decoding. Only the current version is written.
inline constexpr std::uint16_t k_first_stable_version = 8;

inline constexpr std::uint16_t k_flag_connectivity_prediction = 1u << 0;
inline constexpr std::uint16_t k_flag_curvature_prediction = 1u << 1;
inline constexpr std::uint16_t k_flag_lifting = 1u << 2;
inline constexpr std::uint16_t k_flag_adaptive_quantization = 1u << 3;
inline constexpr std::uint16_t k_flag_exact_positions = 1u << 4;
inline constexpr std::uint16_t k_flag_attributes = 1u << 5;
inline constexpr std::uint16_t k_flag_base_coincidences = 1u << 6;
inline constexpr std::uint16_t k_flag_distortion = 1u << 7;
inline constexpr std::uint16_t k_known_flags = 0xff;

inline constexpr std::uint8_t k_lod_convex = 1u << 0;
inline constexpr std::uint8_t k_lod_refinement = 1u << 1;
inline constexpr std::uint8_t k_lod_restore = 1u << 2;
// Version 11 on: the chunk's step was not lifted (only in a stream with lifting, on a
// decimation chunk), and the entry's sections follow its fixed fields (else it has none).
inline constexpr std::uint8_t k_lod_unlifted = 1u << 3;
inline constexpr std::uint8_t k_lod_sections = 1u << 7;

// Distances as 16-bit codes: 0 is zero, 0xffff infinity (a LOD with no surface where the
// input has one), and c in 1..64512 is (1024 + m) * 2^(e - 60) with e * 1024 + m = c - 1:
// 10 bits of mantissa (0.1%) from about 1e-15 to 8000. Decoding is exact (ldexp).
std::uint16_t encode_distance(double distance);  // rounds up
double decode_distance(std::uint16_t code);

// One LOD's entry, and where its chunk lies.
struct ChunkEntry {
    std::uint64_t bytes = 0;  // the chunk's
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    std::uint8_t flags = 0;
    std::optional<SurfaceDistance> distortion;  // with flags bit 7
    std::uint64_t attribute_bytes = 0;          // the chunk's last bytes that are attributes
    std::uint64_t chunk_offset = 0;             // in the stream (known once read)
    std::uint64_t end = 0;                      // of its record: the LOD's byte_end
};

struct Header {
    std::uint16_t version = k_format_version;  // as read: a stable version this build decodes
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
    // The LODs whose records are complete (and checked) in the prefix read, coarsest first.
    std::vector<ChunkEntry> chunks;
    std::uint64_t size = 0;  // header bytes, when read
    // Where the first LOD that the prefix cuts ends, when the prefix holds its entry (else 0).
    std::uint64_t cut_lod_end = 0;
    // With flags bit 5: what each attribute is, and the metadata lines.
    std::vector<AttributePlan> attributes;
    std::vector<MetadataLine> metadata;

    bool complete() const { return chunks.size() == lod_count; }
};

// The header; then each LOD's record, by append_record().
std::vector<std::uint8_t> write_header(const Header& header);
// LOD k's entry (`previous` is LOD k - 1's, null for LOD 0), without sections (its flags
// must not have k_lod_sections).
std::vector<std::uint8_t> write_entry(std::uint16_t flags, const ChunkEntry& entry,
                                      const ChunkEntry* previous);
// Appends LOD k's record (its entry, `chunk` and their CRC) to `stream`, and sets the entry's
// bytes, chunk_offset and end; returns the entry's and the CRC's bytes.
std::size_t append_record(std::vector<std::uint8_t>& stream, std::uint16_t flags, ChunkEntry& entry,
                          const ChunkEntry* previous, std::span<const std::uint8_t> chunk);

// Parses and checks the header (magic, version, CRC, plausibility of every count) without
// trusting any of it before it is checked, then every LOD record that `prefix` holds whole,
// each checked against its CRC and the LOD before it. A prefix that ends inside a record stops
// there; a record that is there but wrong, or bytes past the last LOD, are an error.
Result<Header> read_header(std::span<const std::uint8_t> prefix);
// The header alone, without any record (its chunks list is empty).
Result<Header> read_header_alone(std::span<const std::uint8_t> prefix);

// Parses the entry at the start of `bytes` (which may run on into its chunk), checked against
// the LOD before it (`previous`, null for LOD 0). truncated_stream when `bytes` ends inside it;
// *entry_size is the entry's length.
Status read_entry(std::uint16_t version, std::uint16_t flags, std::span<const std::uint8_t> bytes,
                  const ChunkEntry* previous, std::size_t k, ChunkEntry& entry,
                  std::size_t& entry_size);

// The error for a prefix that holds no whole LOD, naming where LOD 0 ends when it can.
Error base_mesh_cut(const Header& header, std::uint64_t prefix_bytes);

// The header as the public type; its lods are the LODs in `header.chunks`.
StreamInfo stream_info(const Header& header);
LodInfo lod_info(const ChunkEntry& entry);

}  // namespace pmc::codec
