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
// when stitches are the rule, coincident but distinct input vertices about a bit each. A
// restore LOD with as many vertices as the LOD before it (a surface without copies) has no
// stitches: nothing is coded for them, and the decoder groups nothing.
//
// Output numbering: each input vertex is numbered where its first decoded vertex comes in
// decoded order, the others merged into it. The surface's faces come first, in decoded
// order, then the loose faces in input order; then the lines and the points as the input
// lists them. Faces, lines and points are coded over output numbers, each index as a
// difference from the previous one. The faces the cut flipped to orient the surface are
// reversed back, a bit per surface face in cycle order (below). A repeated face (the cycle of a
// surface face again, either way round) is coded by the face it repeats: the surface's faces in the
// order of their cycles (face_cycles.hpp, over output numbers, so both sides sort the same cycles),
// and for each its number of repeats and which way each runs, a fraction of a bit a face when every
// face of a two-sided sheet has its back.
//
// chunk := coded_bytes:varint coded[coded_bytes] exact[...]
//   coded: one range-coder session: the stitches, then counts and elements of the loose
//          faces, the lines and the points, then the flips (their count; with any, a bit
//          per surface face in cycle order), then the repeats (their count; with any, one
//          count per surface face in cycle order and a direction bit per repeat).
//   exact: with exact positions (the header's flag), the input's coordinates of every output
//          vertex, predicted by its grid position (exact_positions.hpp); otherwise empty.

#include <cstdint>
#include <span>
#include <utility>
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

struct RestoreInput {
    const Mesh& input;
    // The full-resolution surface's positions as the decoder outputs them, in decoded order,
    // and the input vertex each of them is (a copy: its vertex). Copies of one vertex must
    // share a position.
    std::span<const Vec3d> decoded_positions;
    std::span<const std::uint32_t> decoded_input;
    // Input faces: of every surface face (needed with repeats only), left out, and repeated
    // (repeat, first) as surface_cut.hpp gives them.
    std::span<const std::uint32_t> surface_faces;
    std::span<const std::uint32_t> flipped_faces;  // surface faces, as surface_cut.hpp gives
    std::span<const std::uint32_t> loose_faces;
    std::span<const std::pair<std::uint32_t, std::uint32_t>> repeated_faces;
    Coordinates coordinates = Coordinates::quantized;
};

Result<EncodedRestore> encode_restore(const RestoreInput& restore);

// What apply_restore() did to the decoded surface (restore_chunk.hpp): the output vertex of
// every decoded vertex, the decoded vertex of every corner of the surface's faces (the first
// surface_faces faces of the output, flipped back), and how many loose faces follow them.
struct RestoredSurface {
    std::vector<std::uint32_t> output_of_decoded;
    std::vector<std::uint32_t> decoded_corners;
    std::size_t surface_faces = 0;
    std::size_t loose_faces = 0;
};

// Turns `mesh`, the decoded surface, into the input: `vertices` and `faces` are the restore
// LOD's counts (the LOD table's), which the result must have. corrupt_stream on anything a
// valid chunk cannot hold (an index out of range, more elements than the chunk's size
// allows, bytes left over).
// With `restored`, also says what it did there (for the attributes).
Status apply_restore(std::span<const std::uint8_t> chunk, std::uint64_t vertices,
                     std::uint64_t faces, Coordinates coordinates, Mesh& mesh,
                     RestoredSurface* restored = nullptr);

}  // namespace pmc::codec
