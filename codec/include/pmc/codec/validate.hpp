#pragma once
// The surface the codec decimates (see shared design notes): every face has >= 3 distinct vertex
// indices in range, every coordinate is finite, every edge is used by one or two faces, the two
// faces of an interior edge use it in opposite directions (consistent orientation), and the
// faces around every vertex form a single fan. Boundaries, several connected components and
// vertices no face uses are all valid.

#include <cstdint>
#include <string>

#include "pmc/codec/mesh.hpp"
#include "pmc/codec/status.hpp"

namespace pmc {

struct ManifoldReport {
    std::uint64_t boundary_edges = 0;
    std::uint64_t boundary_loops = 0;
    std::uint64_t components = 0;  // connected components of faces
    std::uint64_t unused_vertices = 0;
    std::uint64_t nonmanifold_edges = 0;     // edges in 3+ faces
    std::uint64_t misoriented_edges = 0;     // interior edges used twice in the same direction
    std::uint64_t nonmanifold_vertices = 0;  // vertices whose faces form 2+ fans
};

// What every mesh the codec archives must satisfy, surface or not: face and line offsets well
// formed, every face, line and point index in range, every coordinate finite, every attribute
// whole and representable (attribute_plan.hpp's check_attributes()). Faces of any
// degree, repeated vertices, non-manifold edges and vertices are fine here (the encoder cuts
// such a mesh into a surface and restores it, surface_cut.hpp). invalid_mesh otherwise, naming
// the first offender, prefixed by `name`.
Status check_mesh_elements(const Mesh& mesh, const std::string& name = {});

// Whether the faces form a surface the codec decimates as it is. Lines and points are not
// looked at. On failure the error (invalid_mesh or non_manifold) names the first offending
// face, edge or vertex and counts the rest of that kind. `name` (a file name, or empty) prefixes
// the message. Fills `report` when given: all counts on success; on failure the counts of
// faults found so far (boundary loops and components only on success).
Status validate_mesh(const Mesh& mesh, const std::string& name = {},
                     ManifoldReport* report = nullptr);

}  // namespace pmc
