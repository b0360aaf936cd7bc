#pragma once
// The codec's facade: encode a mesh into a progressive stream, decode any prefix of a stream,
// inspect a stream's header and LOD table. Pure functions: no files, threads or logging
// (beyond the memory they keep for reuse; see release_cached_memory()); encode() runs work on
// a caller's threads only when given EncodeOptions::concurrency.
// Thread-safety: every function may be called concurrently on different data.
// Safety: decode() and inspect() treat their input as hostile. Any byte string yields either
// an error or a valid mesh; counts are validated before allocation (see DecodeLimits).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pmc/codec/concurrency.hpp"
#include "pmc/codec/distance.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::codec {

inline constexpr int k_min_bits = 4;
inline constexpr int k_max_bits = 24;
inline constexpr int k_default_bits = 12;
inline constexpr std::uint32_t k_default_distortion_samples = 2000;
// Attribute precision (Mesh::attributes): float texture coordinates, float colours and float
// scalar properties on a grid of 2^bits nodes over each component's range; unit normals in an
// octahedral map of 2^bits nodes per axis (10 bits: within 0.2 degrees). Integers are exact.
inline constexpr int k_min_attribute_bits = 4;
inline constexpr int k_max_attribute_bits = 24;
inline constexpr int k_default_attribute_bits = 12;
inline constexpr int k_default_normal_bits = 10;

struct EncodeOptions {
    int bits = k_default_bits;            // quantization bits per axis, k_min_bits..k_max_bits
    bool connectivity_prediction = true;  // Section 4.1 (the encoder still picks per LOD)
    bool curvature_prediction = true;     // Section 4.2
    bool lifting = true;                  // Section 5.1.1
    bool adaptive_quantization = false;   // Section 5.2 (Lee's quasi-optimal rule)
    // The decimation keeps the vertices whose removal would move the surface most (creases,
    // corners, curved spots) for coarser LODs (decimation.hpp). Encoder only: the stream does
    // not depend on it to decode, so it is not recorded.
    bool error_driven_decimation = true;
    // Each LOD's distance to the input (distance.hpp), measured at encode time and stored in
    // the LOD table; distortion_samples area samples per surface and LOD. Every LOD's samples
    // (and a quarter as many vertices) are kept until the encoder measures them all
    // together: about 45 bytes each, 3 MB for 27 LODs at the default.
    bool measure_distortion = true;
    std::uint32_t distortion_samples = k_default_distortion_samples;
    // Where the measurement may run beside the decimation (concurrency.hpp); none: on the
    // calling thread. Not owned; it must outlive encode(). The stream does not depend on it.
    Concurrency* concurrency = nullptr;
    // The full stream restores the input's coordinates bit for bit (exact_positions.hpp), at
    // the cost of a restore LOD that codes how far each lies from its grid position; every LOD
    // before it stays on the grid. Recorded in the stream.
    bool exact_positions = false;
    // Attributes (format.hpp, attribute_coding.hpp): float attributes on grids of these bits
    // (k_min_attribute_bits..k_max_attribute_bits), or bit for bit with exact_attributes.
    // Recorded in the stream, per attribute.
    int attribute_bits = k_default_attribute_bits;
    int normal_bits = k_default_normal_bits;
    bool exact_attributes = false;
};

// How a stream codes one attribute (recorded in the stream, so decoding needs no option).
enum class AttributeCoding : std::uint8_t {
    integer = 0,     // integer types: exact
    quantized = 1,   // floats on a grid of `bits` per component over its range
    octahedral = 2,  // unit normals, `bits` per octahedral axis
    exact = 3,       // floats bit for bit
};

struct AttributeInfo {
    std::string name;
    AttributeMeaning meaning = AttributeMeaning::scalar;
    AttributeScope scope = AttributeScope::vertex;
    ScalarType type = ScalarType::f32;
    std::uint32_t components = 1;
    AttributeCoding coding = AttributeCoding::integer;
    int bits = 0;  // quantized and octahedral codings
    // Whether every LOD carries it (coded with the vertices, its seams cut into the surface);
    // otherwise only the last LOD (per-face data that changes on most edges, say).
    bool progressive = true;
};

struct LodInfo {
    std::uint64_t byte_end = 0;  // a prefix of exactly this many bytes decodes to this LOD
    std::uint64_t vertices = 0;
    std::uint64_t faces = 0;
    bool all_convex = false;
    bool refinement = false;  // adaptive quantization: this LOD adds one bit of precision
    // The LOD's symmetric surface distance to the full-resolution input (distance.hpp),
    // relative to the input's bounding-box diagonal, with its polygons triangulated as
    // Triangulation::surface; stored rounded up to 0.1%. Absent when the stream was encoded
    // without measure_distortion.
    std::optional<SurfaceDistance> distortion;
    // The last LOD of an input that is not a 2-manifold surface: it stitches the surface every
    // other LOD is back into the input, with its loose faces, lines and points (format.hpp).
    bool restores_input = false;
    std::uint64_t attribute_bytes = 0;  // of this LOD's chunk, the attributes' share
};

struct StreamInfo {
    std::uint32_t format_version = 0;
    EncodeOptions options;       // as recorded in the stream
    Vec3d bbox_min{};            // quantization grid origin
    double step = 0;             // quantization cell size
    std::uint64_t vertices = 0;  // of the full-resolution mesh
    std::uint64_t faces = 0;
    std::uint32_t first_convex_lod = 0;  // coarsest LOD whose faces are all convex (else the last)
    std::uint64_t lod_count = 0;         // LODs in the whole stream
    std::uint64_t header_bytes = 0;      // where LOD 0's record starts
    // The LODs read (every LOD of a whole stream; of a prefix, those it holds), coarsest
    // (index 0, the base mesh) first.
    std::vector<LodInfo> lods;
    std::vector<AttributeInfo> attributes;  // in Mesh::attributes order
    std::size_t metadata_lines = 0;         // Mesh::metadata lines the stream keeps
    bool complete() const { return lods.size() == lod_count; }
    // The stream's size once complete(); else where the last LOD read ends.
    std::uint64_t total_bytes() const { return lods.empty() ? 0 : lods.back().byte_end; }
};

struct EncodeStats {
    std::uint64_t header_bytes = 0;
    std::uint64_t base_mesh_bytes = 0;
    // Over all LOD chunks: the information content (sum of -log2 p) of the face and edge
    // symbols, and the rest of the chunks' coded size (residuals, refinement bits, each
    // chunk's coder flush).
    std::uint64_t connectivity_bits = 0;
    std::uint64_t geometry_bits = 0;
    // An input that is not a 2-manifold surface (surface_cut.hpp, restore_chunk.hpp): the
    // edges cut, the faces detached from all their neighbours, the copies of vertices the cut
    // made (each stitched back by the restore LOD), the faces no surface holds, and the
    // restore LOD's size, of which the stitches take stitch_bytes and the exact coordinates
    // exact_bytes.
    std::uint64_t cut_edges = 0;
    std::uint64_t flipped_faces = 0;  // faces the cut reversed to orient the surface
    std::uint64_t detached_faces = 0;
    std::uint64_t stitched_vertices = 0;
    std::uint64_t loose_faces = 0;
    std::uint64_t restore_bytes = 0;
    std::uint64_t stitch_bytes = 0;
    std::uint64_t exact_bytes = 0;  // of the restore LOD, with exact_positions
    // Attributes: their share of all chunks, and the edges cut only because an attribute
    // changes across them (seams, material borders), which cut_edges includes.
    std::uint64_t attribute_bytes = 0;
    std::uint64_t seam_edges = 0;
    // Vertices the decimation removed as chords (vertices of two edges, format 13), of all the
    // LOD chunks' inserted vertices.
    std::uint64_t chord_vertices = 0;
    std::uint64_t ear_vertices = 0;  // of them, ears (on a boundary, in one face)
};

struct Encoded {
    std::vector<std::uint8_t> bytes;
    StreamInfo info;
    EncodeStats stats;
    // The decoder numbers vertices in the order it creates them (base mesh first, then each
    // LOD's inserted vertices in conquest order; a restore LOD numbers each input vertex where
    // its first copy comes). vertex_order[i] is the input index of the full-resolution decoded
    // vertex i. Not stored in the stream; tests use it to check
    // round-trips exactly, and callers may use it to restore the input numbering.
    std::vector<std::uint32_t> vertex_order;
};

// Encodes any mesh that check_mesh_elements() accepts (validate.hpp): a 2-manifold surface as
// it is, anything else cut into one and restored by a last LOD (format.hpp). Fails with
// invalid_mesh (its message) for indices out of range or non-finite coordinates,
// invalid_argument for bad options. Deterministic: the same mesh and
// options give the same bytes.
Result<Encoded> encode(const Mesh& mesh, const EncodeOptions& options = {});

struct DecodeLimits {
    std::uint32_t max_lod = UINT32_MAX;       // stop after this LOD index
    std::uint64_t max_vertices = 1ull << 31;  // refuse streams that claim more
    std::uint64_t max_faces = 1ull << 31;
    // Whether the decoded mesh gets the stream's attributes and metadata lines; false decodes
    // the geometry alone (the attributes' bytes are still part of every LOD's prefix).
    bool attributes = true;
};

struct Decoded {
    Mesh mesh;  // positions on the quantization grid (the input's own at an exact restore LOD)
    std::uint32_t lod = 0;        // index of the LOD reached
    std::uint32_t lod_count = 0;  // LODs the header announces
    bool complete = false;        // true when lod is the last LOD
    StreamInfo info;
};

// Decodes the finest LOD that `prefix` holds completely (and that max_lod allows). A prefix
// that ends inside a chunk decodes to the last complete LOD. Fails with truncated_stream if
// not even the base mesh is complete, corrupt_stream on checksum or consistency failures,
// unsupported_version for unknown formats.
Result<Decoded> decode(std::span<const std::uint8_t> prefix, const DecodeLimits& limits = {});

// Reads the header and the LOD entries of every LOD that `prefix` holds whole, checking each
// record's CRC (each LOD's entry lies beside its chunk, so a prefix tells of its own LODs
// only; LodTableReader reads the whole table without the chunks). Fails with truncated_stream
// when `prefix` does not hold the header.
Result<StreamInfo> inspect(std::span<const std::uint8_t> prefix);

// How many leading bytes of a stream hold its header (LOD 0's record starts there). Returns
// truncated_stream when `prefix` is too short to tell.
Result<std::uint64_t> header_size(std::span<const std::uint8_t> prefix);

// Reads a stream's LOD table piece by piece, as a reader of a file or of HTTP ranges does
// without fetching the chunks: the header first, then each LOD's entry at the end of the LOD
// before it. An entry is a few bytes (at most about 30 without sections). The entries are
// checked for plausibility, not against their records' CRCs, which cover the chunks too
// (decode() checks those).
class LodTableReader {
  public:
    // `prefix` must hold the header (header_size()).
    static Result<LodTableReader> start(std::span<const std::uint8_t> prefix);
    bool done() const { return m_info.lods.size() == m_info.lod_count; }
    // Where the next LOD's entry starts: the end of the last LOD read.
    std::uint64_t next_offset() const { return m_next; }
    // Parses the next LOD's entry from `bytes`, the stream's bytes from next_offset() on (they
    // may run on past the entry); truncated_stream when they end inside it.
    Status read_next(std::span<const std::uint8_t> bytes);
    // The header's figures and the LODs read so far.
    const StreamInfo& info() const { return m_info; }

  private:
    LodTableReader() = default;
    StreamInfo m_info;
    std::uint16_t m_flags = 0;
    std::uint16_t m_version = 0;
    std::uint64_t m_next = 0;
    std::uint64_t m_header_refinements = 0, m_refinements = 0;
};

// The stream format's versions: this build writes the current one and decodes every stable
// version up to it, byte for byte as the build that wrote it decoded it (format.hpp: version 8
// is the first stable one). Checked from the first k_format_tag_bytes bytes (the magic and the
// version), nothing else.
inline constexpr std::size_t k_format_tag_bytes = 6;
bool is_decodable_version(std::uint32_t version);
// The version this build writes: a stream of an older stable version decodes, but is not what
// an encode by this build would give.
bool is_current_format(std::span<const std::uint8_t> prefix);
// A stream this build decodes (the current version or an older stable one).
bool is_decodable_format(std::span<const std::uint8_t> prefix);

// encode() and decode() keep the large arrays they free (up to 512 MiB, process-wide) for the
// next call, which then need not fault that memory in again. A process about to sit idle
// calls this to hand it back to the system. Safe to call at any time, from any thread.
void release_cached_memory() noexcept;

}  // namespace pmc::codec
