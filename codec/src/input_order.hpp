#pragma once
// The encoder's first conquest, run on the validated input itself (its faces, corners and
// corner twins, corner_twins.hpp) rather than on a halfedge mesh built in the file's order:
// HalfedgeMesh::build then lays the mesh out in this order at once, so the encoder's passes
// walk memory mostly forwards from the first LOD on, without building the mesh and
// renumbering it afterwards.
//
// Components come in the order of their lowest-numbered face; each is conquered from that
// face's first corner (its departure, the corner that face_halfedge() gives once built) with
// a FIFO of gates: a face is entered by a corner of its own, and queues, from the corner after
// that gate, the twin of every corner whose neighbour is not conquered yet. Boundary edges
// have no twin, so the walk stays on the input's faces (holes do not exist yet). Only memory
// layout depends on this order, never the stream: the departures are the same corners
// whatever order the faces of a component are met in.

#include <cstdint>
#include <span>
#include <vector>

#include "halfedge_mesh.hpp"
#include "large_array.hpp"

namespace pmc::codec {

struct InputOrder {
    LargeVector<Index> faces;  // every input face once, in conquest order
    LargeVector<Index> gates;  // the corner each face was entered by (a corner of that face)
    std::vector<Index> component_starts;  // position in `faces` where each component begins
};

// `face_offsets` and `twins` (one per corner, k_no_twin on a boundary) of a mesh that
// validate_mesh_with_twins() accepted. Work: O(corners); memory: one index per corner.
InputOrder conquer_input_corners(std::span<const std::uint32_t> face_offsets,
                                 std::span<const std::uint32_t> twins);

}  // namespace pmc::codec
