#pragma once
// How the stream holds each of a mesh's attributes (Mesh::attributes): as a few unsigned 32-bit
// integer channels per row (its codes), which the attribute chunks code (attribute_chunk.hpp)
// and the decoder turns back into values. The plan is the attribute's description in the
// stream's header (format.hpp), so decoding needs no option.
//
// Channels of one row, in order:
//   presence  (corner scope with corners that have no row): 1 when the corner has a row;
//   integer   one per component: unsigned types as they are, signed ones plus 2^31, labels
//             plus 1 (so "no label" is 0); exact;
//   quantized one per component: round((value - min) / step) on 2^bits nodes over the
//             component's range (step 0 when the range is one value); within half a step;
//   octahedral two: the unit normal's octahedral map, 2^bits nodes per axis;
//   exact     f32: one per component, its bits in an order-preserving form; f64: two (the
//             high and low halves of that form). Bit for bit.
// Decoding uses integer arithmetic and IEEE +, -, *, /, sqrt only, so a stream decodes to the
// same values everywhere.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "byte_io.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::codec {

struct AttributePlan {
    AttributeInfo info;
    std::vector<std::string> component_names;
    std::vector<std::string> labels;
    bool presence = false;     // a presence channel comes first (see above)
    std::vector<double> min;   // quantized: per component
    std::vector<double> step;  // quantized: per component
    std::uint32_t channels() const;
};

// What check_mesh_elements() (validate.hpp) asks of the attributes: rows for every vertex, face
// or corner of their scope, corner rows in range, values finite and representable in their type
// (integers whole and in range; labels -1 or one of the labels), 1 to 64 components, names for
// all components or none. invalid_mesh naming the attribute and the first offender.
Status check_attributes(const Mesh& mesh, const std::string& name);

// Picks each attribute's coding from its type and meaning and the options (codec.hpp).
// `progressive` is left true; the caller decides it (attribute_layout.hpp). invalid_argument for
// attribute bits out of range.
Result<std::vector<AttributePlan>> plan_attributes(const Mesh& mesh, const EncodeOptions& options);

// The codes of one row of `attribute` (null row: a corner without one), appended to `codes`.
void row_codes(const AttributePlan& plan, std::span<const double> row, bool has_row,
               std::vector<std::uint32_t>& codes);
// The row back from its codes; false when the codes say "no row" (presence 0).
bool row_values(const AttributePlan& plan, std::span<const std::uint32_t> codes,
                std::vector<double>& row);

// Whether decoded codes name a row `plan` can hold (a hostile stream's may not): integers in
// their type's range, labels among the labels, grid nodes on the grid, exact floats finite.
bool codes_in_range(const AttributePlan& plan, std::span<const std::uint32_t> codes);

// The plans and metadata lines as the header holds them (format.hpp); reading checks every
// field and fails with corrupt_stream naming the problem.
void write_attribute_description(std::span<const AttributePlan> plans,
                                 std::span<const MetadataLine> metadata, ByteWriter& out);
Status read_attribute_description(ByteReader& in, std::vector<AttributePlan>& plans,
                                  std::vector<MetadataLine>& metadata);

// The octahedral map (octahedral coding): a grid node back to its unit vector (IEEE +, -, *, /,
// sqrt only, so every platform decodes the same), and the node closest to a direction (any
// length but 0).
void octahedral_normal(std::uint32_t qu, std::uint32_t qv, int bits, double n[3]);
void octahedral_codes(std::span<const double> row, int bits, std::uint32_t& qu, std::uint32_t& qv);

// The attribute as the mesh holds it, without values (for Mesh::attributes on decoding).
MeshAttribute empty_attribute(const AttributePlan& plan);

}  // namespace pmc::codec
