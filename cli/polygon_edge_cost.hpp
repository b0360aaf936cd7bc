#pragma once
// What a triangle-only coder (Draco) must add to restore a polygon mesh, measured as the paper
// does for its Table 1 (Section 6.1, with Section 2.6): triangulate every polygon as a fan
// around its first vertex, then send one Boolean per interior edge of the triangulated mesh
// ("was this edge added by the triangulation?"). The cost is the Shannon entropy of that
// Boolean sequence under its own empirical frequency, i.e. the size an ideal order-0
// arithmetic coder reaches. A triangle mesh adds no edge and costs nothing.
//
// Thread-safety: pure functions.

#include "pmc/codec/mesh.hpp"

#include <cstdint>

namespace pmc::cli {

struct AddedEdgeFlags {
    std::uint64_t interior_edges = 0;  // of the fan-triangulated mesh: the Booleans sent
    std::uint64_t added_edges = 0;     // those set: diagonals the fans added
};

// Counts the flags for `mesh`. An interior edge of the input is an undirected edge used by
// exactly two faces; every fan diagonal is interior (both triangles beside it come from the same
// polygon), a face of degree d adds d - 3 of them. Meant for valid meshes (validate.hpp); on
// others the counts are still defined (an edge used by 3+ faces counts as not interior).
AddedEdgeFlags fan_triangulation_edge_flags(const Mesh& mesh);

// n * H(k / n): the Shannon entropy in bits of `total` Booleans of which `ones` are set.
// 0 when total is 0 or all the Booleans are equal. Asserts ones <= total.
double boolean_sequence_entropy_bits(std::uint64_t ones, std::uint64_t total);

// The entropy of the flags of `flags`, in whole bytes (rounded up).
std::uint64_t added_edge_flag_bytes(const AddedEdgeFlags& flags);

}  // namespace pmc::cli
