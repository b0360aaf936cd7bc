#pragma once
// The base mesh (LOD 0) chunk: the coarsest mesh, hole faces included, compressed.
//
//   base_chunk := vertex_count:varint face_count:varint range_coded_payload
//   payload    := face{face_count} position{vertex_count}
//   face       := is_hole:bit (degree-3):uint corner{degree}
//   corner     := is_new:bit [back_reference:uint]   (new vertices are numbered in order)
//   position   := (delta x, y, z from the previous vertex):sint, or with coincidences
//                 (a surface cut with copies of vertices, format.hpp's flags bit 6):
//                 coincident:bit [back_reference:uint | delta x, y, z:sint]
// A coincident vertex has the position of the vertex back_reference + 1 before it that has
// that position last: a copy the cut made, at the cost of a reference instead of a residual
// (copies lie on the cut's boundaries, which decimation never removes, so all are base
// vertices).
//
// Faces come in face-conquest order from each component's departure halfedge, each face's
// corners starting at its gate, so corners are mostly known vertices and references are
// short. A face whose first corner is a new vertex starts a component, and its first edge is
// that component's departure halfedge: no extra data. Vertices no face uses come last.

#include <cstdint>
#include <span>
#include <vector>

#include "halfedge_mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc::codec {

struct EncodedBaseMesh {
    std::vector<std::uint8_t> bytes;
    std::vector<Index> vertex_order;  // base vertex i is mesh vertex vertex_order[i]
};

enum class Coincidences { none, coded };

// `isolated` lists the mesh's vertices that no face uses (kept, in that order).
EncodedBaseMesh encode_base_mesh(const HalfedgeMesh& mesh, std::span<const Index> departures,
                                 std::span<const Index> isolated, Coincidences coincidences);

struct DecodedBaseMesh {
    HalfedgeMesh mesh;
    std::vector<Index> departures;
};

// Decodes and validates (closed 2-manifold once holes are counted, counts as announced).
Result<DecodedBaseMesh> decode_base_mesh(std::span<const std::uint8_t> chunk,
                                         std::uint64_t expected_vertices,
                                         std::uint64_t expected_faces, Coincidences coincidences);

}  // namespace pmc::codec
