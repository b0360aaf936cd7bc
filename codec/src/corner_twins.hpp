#pragma once
// The encoder's entry to validate_mesh (validate.hpp): the same checks, and on success the
// twin of every corner that the validator found anyway, so HalfedgeMesh::build need not pair
// the corners a second time. Corner c is position c of face_indices (the directed edge from
// face_indices[c] to the next corner of its face); twins[c] is the corner running the other
// way along the same edge, or k_no_twin on a boundary edge.

#include <cstdint>
#include <limits>
#include <string>

#include "large_array.hpp"
#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc {

inline constexpr std::uint32_t k_no_twin = std::numeric_limits<std::uint32_t>::max();

Status validate_mesh_with_twins(const Mesh& mesh, codec::LargeVector<std::uint32_t>& twins);

}  // namespace pmc
