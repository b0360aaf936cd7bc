#pragma once
// The base mesh (LOD 0) chunk: the coarsest mesh, hole faces included, compressed.
//
//   base_chunk := vertex_count:varint face_count:varint range_coded_payload
//   payload    := [gates:bit] [mean:bit] face{face_count} position{vertex_count}
//                 (gates: version 9 on; mean: version 11 on)
//   face       := is_hole:bit (degree-3):uint corner{degree, or degree - 2: see below}
//   corner     := is_new:bit [back_reference:uint]   (new vertices are numbered in order)
//   position   := (delta x, y, z from the vertex's prediction):sint, or with coincidences
//                 (a surface cut with copies of vertices, format.hpp's flags bit 6):
//                 coincident:bit [back_reference:uint | delta x, y, z:sint]
// A coincident vertex has the position of the vertex back_reference + 1 before it that has
// that position last: a copy the cut made, at the cost of a reference instead of a residual
// (copies lie on the cut's boundaries, where decimation removes only seam pairs, so most are
// base vertices). From version 10 the encoder refers by copy, not by position: a coincident vertex
// is a copy of the vertex it refers to (copies keep their position: boundary vertices are not
// lifted, lifting.hpp); before, any vertex at an earlier vertex's position could be.
//
// A position's prediction (BasePositions): the position of the face's previous corner where the
// vertex first appears (of the vertex before it when it is the face's first, or uses no face;
// (0, 0, 0) for the first vertex); or, when the mean bit is 1 (version 11 on), the rounded mean
// (div_round) of its earlier neighbours, the vertices with a smaller number that follow it in
// a face (hole faces included), which the decoder knows since it has every face before the
// first position, and the previous corner's rule for a vertex with none. The encoder takes the
// cheaper: a coarse mesh's neighbours surround a vertex, so their mean lies nearer it than any
// one of them, while a fine mesh's earlier neighbours lie on one side of it.
//
// Faces come in face-conquest order from each component's departure halfedge, each face's
// corners starting at its gate, so corners are mostly known vertices and references are
// short. A face whose first corner is a new vertex starts a component, and its first edge is
// that component's departure halfedge: no extra data.
// Gate-implied corners (BaseCoding::gates, format version 9 on): the decoder runs the
// conquest's gate queue itself (face_conquest.hpp) on the faces it has read (a face's edges
// after its gate, in order, queue their reverse unless a face read already runs along it;
// a queued gate that a face read since runs along is skipped), so a face entered by a gate
// codes its corners from the third on: the gate gives the first two. A face read while no
// gate is left starts a component and codes all its corners. The queue knows edges by their
// vertices, so a mesh with two edges between the same vertices (a surface cut can leave them)
// lists every corner instead: from version 9 the payload starts with gates:bit, 1 when the
// faces leave their gates' corners implied. Before version 9 (BaseCoding::listed) there is no
// such bit and every face codes every corner. Vertices no face uses come last.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "halfedge_mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::codec {

struct EncodedBaseMesh {
    std::vector<std::uint8_t> bytes;
    std::vector<Index> vertex_order;  // base vertex i is mesh vertex vertex_order[i]
};

// `prediction` forces one rule (else the cheaper, see above); BaseCoding::listed (before version
// 9) has neither bit and takes the previous corner.
// With Coincidences::coded, `copy_key` (per mesh vertex slot, or empty) names the vertex each
// one is a copy of (k_none: none): a vertex is coded as coincident exactly when a vertex with
// its key came before it, and copies must share their position. Empty: by position alone.

enum class Coincidences { none, coded };
enum class BaseCoding { listed, gates };
enum class BasePositions { previous_corner, neighbour_mean };

// `isolated` lists the mesh's vertices that no face uses (kept, in that order).
EncodedBaseMesh encode_base_mesh(const HalfedgeMesh& mesh, std::span<const Index> departures,
                                 std::span<const Index> isolated, Coincidences coincidences,
                                 BaseCoding coding = BaseCoding::gates,
                                 std::span<const Index> copy_key = {},
                                 std::optional<BasePositions> prediction = std::nullopt);

struct DecodedBaseMesh {
    HalfedgeMesh mesh;
    std::vector<Index> departures;
};

// Decodes and validates (closed 2-manifold once holes are counted, counts as announced);
// `prediction_bit`: the payload has the mean bit (version 11 on).
Result<DecodedBaseMesh> decode_base_mesh(std::span<const std::uint8_t> chunk,
                                         std::uint64_t expected_vertices,
                                         std::uint64_t expected_faces, Coincidences coincidences,
                                         BaseCoding coding, bool prediction_bit);

}  // namespace pmc::codec
