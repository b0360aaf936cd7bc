#pragma once
// The size baseline: what Draco's mesh compression needs for the same mesh. Positions only,
// quantized to the same bits as pmc, polygons triangulated as fans (Draco stores triangles),
// default edgebreaker settings at the given compression level; or the same with the mesh's
// attributes (draco_attribute_size below). Thread-safe (no shared state).

#include "pmc/codec/codec.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pmc::storage {

inline constexpr int k_draco_default_level = 7;

struct DracoSize {
    std::uint64_t bytes = 0;
    double encode_seconds = 0;
    double decode_seconds = 0;  // decoding the bytes back (checks they decode, and times it)
};

// invalid_argument for quantization_bits outside 1..30 or compression_level outside 0..10 or
// a mesh without faces; internal when Draco itself fails (its message is kept).
Result<DracoSize> draco_compressed_size(const pmc::Mesh& mesh, int quantization_bits,
                                        int compression_level = k_draco_default_level);

// The same, and what a Draco user gets back: the decoded triangles (positions as Draco
// dequantizes them; Draco may renumber and drop vertices no face uses). `pmc bench --rd`
// measures that mesh's distance to the input.
struct DracoRoundTrip {
    DracoSize size;
    pmc::Mesh decoded;
};
Result<DracoRoundTrip> draco_round_trip(const pmc::Mesh& mesh, int quantization_bits,
                                        int compression_level = k_draco_default_level);

// --- With attributes ---------------------------------------------------------------------------
// What a Draco user gets for the mesh with its attributes (Mesh::attributes): the triangles (fans
// of the polygons) go through Draco's triangle-soup builder, every corner with its values, and
// the builder joins the corners that agree on everything into one Draco point (so two vertices
// at one position with equal values become one point). Each attribute becomes the Draco
// attribute that means the same:
//   normal (3 components, every row a unit vector within 1e-3)  NORMAL, octahedral at normal_bits
//   texcoord                                                    TEX_COORD
//   colour                                                      COLOR
//   label, scalar, and normals that are not unit vectors        GENERIC
// Integer types keep their type and go in unquantized (Draco codes integers losslessly); float
// types go in as float32 quantized at attribute_bits (normal_bits for NORMAL), or with
// FloatAttributes::exact as they are (float32, float64), which Draco stores raw. Vertex
// attributes give each corner its vertex's row, corner attributes the corner's row (the zero
// row for a corner without one: Draco has no "none"), face attributes go in per face
// (SetPerFaceAttributeValueForFace). Labels (materials, groups) are integer GENERIC per face
// or per vertex; their texts, every attribute's name and the mesh's metadata lines go in as
// Draco metadata, as pmc keeps them too. Lines and points are not in the baseline.

enum class FloatAttributes : std::uint8_t { quantized, exact };

struct DracoAttributeOptions {
    int position_bits = codec::k_default_bits;             // 1..30
    int attribute_bits = codec::k_default_attribute_bits;  // 1..30, texcoords, colours, scalars
    int normal_bits = codec::k_default_normal_bits;        // 1..30, octahedral normals
    FloatAttributes floats = FloatAttributes::quantized;
    int compression_level = 10;  // 0..10 (10 is what the issue compares with)
};

enum class InBaseline : std::uint8_t { yes, no };

// What became of one of the mesh's attributes, in Mesh::attributes order.
struct DracoAttributeUse {
    std::string name;
    AttributeMeaning meaning = AttributeMeaning::scalar;
    AttributeScope scope = AttributeScope::vertex;
    InBaseline in_baseline = InBaseline::yes;
    std::string draco_type;     // "NORMAL", "TEX_COORD", "COLOR", "GENERIC"; empty when not in
    int quantization_bits = 0;  // 0: unquantized (integers, exact floats)
    std::string reason;         // why it is not in the baseline
};

struct DracoAttributeSize {
    DracoSize size;
    std::vector<DracoAttributeUse> attributes;
    std::vector<char> bytes;  // the Draco stream (its size is size.bytes)
};

// invalid_argument for bits or level out of range, a mesh without triangles, or an attribute
// whose rows do not fit its scope (named, with the counts); internal when Draco fails or
// decodes its stream to a different number of attributes. An attribute Draco cannot hold (more
// than 127 components) is reported with InBaseline::no and the reason, not an error.
Result<DracoAttributeSize> draco_attribute_size(const pmc::Mesh& mesh,
                                                const DracoAttributeOptions& options);

}  // namespace pmc::storage
