#pragma once
// Geometry the encoder and the decoder both recompute (Sections 3.1.1, 4.1, 4.2): patch
// barycentres, average Laplacians for the curvature prediction, Newell normals, areas and
// convexity. Determinism rule: integer arithmetic, or IEEE double with only + - * / sqrt in a
// fixed order (this file is compiled with -ffp-contract=off), so every platform gets the same
// bits.

#include <array>
#include <cstdint>

#include <vector>

#include "halfedge_mesh.hpp"
#include "large_array.hpp"
#include "stamp_set.hpp"

namespace pmc::codec {

using DVec3 = std::array<double, 3>;

// round(a / b) for b > 0, halves rounded up, exact for all int64 inputs in range.
inline std::int64_t div_round(std::int64_t a, std::int64_t b) {
    const std::int64_t n = 2 * a + b, d = 2 * b;
    std::int64_t q = n / d;
    if ((n % d != 0) && ((n < 0) != (d < 0)))
        --q;
    return q;
}

// Nearest integer, halves up; exact (floor is an exact IEEE operation).
std::int64_t round_to_int(double x);

// Barycentre of face f's vertices, rounded to the grid.
IVec3 face_barycentre(const HalfedgeMesh& mesh, Index f);
// Midpoint of two grid points, rounded as face_barycentre() rounds; and of halfedge h's two
// vertices (a boundary centre's prediction, decimation.hpp).
IVec3 midpoint(const IVec3& a, const IVec3& b);
inline IVec3 edge_midpoint(const HalfedgeMesh& mesh, Index h) {
    return midpoint(mesh.position(mesh.from(h)), mesh.position(mesh.to(h)));
}

// Floating-point sums depend on their order, so everything the decoder recomputes in double
// walks the face from a halfedge both sides agree on (the conquest gate), never from
// face_halfedge(), whose choice depends on the history of the data structure.

// Newell normal of the face of halfedge `start` (not normalised), summed from `start`.
DVec3 newell_normal(const HalfedgeMesh& mesh, Index start);

// Per-vertex Laplacians of one unchanging mesh, computed once each: neighbouring patches
// share vertices, and each vertex's one-ring is walked only the first time. A vertex's value
// does not depend on which patch asked first, so the cache changes no result.
struct LaplacianCache {
    StampSet known;
    LargeVector<DVec3> value;
    // Forgets every value (the mesh changed) and makes room for the mesh's vertex slots.
    void reset(Index vertex_slots) {
        known.reset(vertex_slots);
        if (value.size() < vertex_slots)
            value.resize(vertex_slots + vertex_slots / 4);
    }
};

// Average of the Laplacians of the face's vertices (Section 4.2): for each vertex v,
// mean(neighbours of v) - p_v (an exact integer sum, one division), averaged from `start`.
DVec3 average_laplacian(const HalfedgeMesh& mesh, Index start, LaplacianCache& cache);

// Vector area magnitude (half the Newell normal's length).
double face_area(const HalfedgeMesh& mesh, Index start);
// The same from the face's Newell normal summed from the same halfedge (bit for bit).
double face_area(const DVec3& newell);

// Convex when every corner turns the same way as the Newell normal (Section 3.1.1).
// Triangles are convex by definition.
bool is_convex_face(const HalfedgeMesh& mesh, Index start);
// The same given newell_normal(mesh, start), for passes that need the normal anyway.
bool is_convex_face(const HalfedgeMesh& mesh, Index start, const DVec3& newell);

inline DVec3 to_double(const IVec3& p) {
    return {static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2])};
}

}  // namespace pmc::codec
