#pragma once
// The base mesh (LOD 0) chunk: the coarsest mesh, hole faces included, compressed.
//
//   base_chunk := vertex_count:varint face_count:varint range_coded_payload
//   payload    := face{face_count} position{vertex_count}
//   face       := is_hole:bit (degree-3):uint corner{degree}
//   corner     := is_new:bit [back_reference:uint]   (new vertices are numbered in order)
//   position   := (delta x, y, z from the previous vertex):sint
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

// `isolated` lists the mesh's vertices that no face uses (kept, in that order).
EncodedBaseMesh encode_base_mesh(const HalfedgeMesh& mesh, std::span<const Index> departures,
                                 std::span<const Index> isolated);

struct DecodedBaseMesh {
    HalfedgeMesh mesh;
    std::vector<Index> departures;
};

// Decodes and validates (closed 2-manifold once holes are counted, counts as announced).
Result<DecodedBaseMesh> decode_base_mesh(std::span<const std::uint8_t> chunk,
                                         std::uint64_t expected_vertices,
                                         std::uint64_t expected_faces);

}  // namespace pmc::codec
