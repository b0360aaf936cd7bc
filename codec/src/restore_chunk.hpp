#pragma once
// The restore LOD's chunk (format.hpp): it turns the full-resolution surface that the cut
// (surface_cut.hpp) made into the input again: the stitches (which decoded vertices are one
// input vertex), then the loose faces, the lines and the points.
//
// Stitches are coded through coincidence. The copies of a vertex have its position, so they
// decode to the same grid position; the decoder groups the decoded vertices whose positions
// are bit-identical, and for each group of two or more (in the order of the positions' bits,
// members by decoded number) the chunk says, for every member after the first, whether it is
// an input vertex of its own or one of the group's earlier ones (which, when there are
// several). A vertex alone at its position costs nothing; a stitch costs a fraction of a bit
// when stitches are the rule, coincident but distinct input vertices about a bit each.
//
// Output numbering: each input vertex is numbered where its first decoded vertex comes in
// decoded order, the others merged into it. The surface's faces come first, in decoded
// order, then the loose faces in input order; then the lines and the points as the input
// lists them. Faces, lines and points are coded over output numbers, each index as a
// difference from the previous one.
//
// chunk := coded_bytes:varint coded[coded_bytes] exact[...]
//   coded: one range-coder session: the stitches, then counts and elements of the loose
//          faces, the lines and the points.
//   exact: with exact positions (the header's flag), the input's coordinates of every output
//          vertex, predicted by its grid position (exact_positions.hpp); otherwise empty.

#include <cstdint>
#include <span>
#include <vector>

#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::codec {

struct EncodedRestore {
    std::vector<std::uint8_t> bytes;
    std::vector<std::uint32_t> output_order;  // input vertex of every output vertex
    std::uint64_t stitched_vertices = 0;      // decoded vertices merged into an earlier one
    std::uint64_t stitch_bytes = 0;           // the stitches' share of the chunk (estimated)
    std::uint64_t exact_bytes = 0;            // the exact coordinates' share
};

enum class Coordinates { quantized, exact };

// `decoded_positions`: the full-resolution surface's positions as the decoder outputs them, in
// decoded order; `decoded_input`: the input vertex each of them is (a copy: its vertex). Copies
// of one vertex must share a position. `loose_faces` index the input's faces.
Result<EncodedRestore> encode_restore(const Mesh& input, std::span<const Vec3d> decoded_positions,
                                      std::span<const std::uint32_t> decoded_input,
                                      std::span<const std::uint32_t> loose_faces,
                                      Coordinates coordinates);

// Turns `mesh`, the decoded surface, into the input: `vertices` and `faces` are the restore
// LOD's counts (the LOD table's), which the result must have. corrupt_stream on anything a
// valid chunk cannot hold (an index out of range, more elements than the chunk's size
// allows, bytes left over).
Status apply_restore(std::span<const std::uint8_t> chunk, std::uint64_t vertices,
                     std::uint64_t faces, Coordinates coordinates, Mesh& mesh);

}  // namespace pmc::codec
