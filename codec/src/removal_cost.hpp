#pragma once
// What removing a vertex costs the surface (encoder only: the decoder learns the removed
// vertices from the symbols, so this choice is free). Each vertex carries a quadric
// (Garland-Heckbert): the sum of the squared distances to the planes of the input faces it
// stands for, each plane weighted by its face's area shared among the face's corners. A
// removal hands the removed vertex's quadric to the vertices of its patch in equal shares, so
// the planes of every input face stay with the surviving vertices around it and the error a
// region has already taken counts against its next removal.
//
// The cost of removing v is v's quadric at the point where the patch face will stand: v
// projected onto the plane of its patch border (Newell normal through the border's
// barycentre). Flat regions cost nothing; curved regions, creases and corners cost in
// proportion to how far the patch face lies from the planes v stands for, weighted by their
// area, as the RMS distance the issue measures is.
//
// A boundary vertex also stands for the planes through its boundary edges at right angles to
// their faces (Garland and Heckbert's boundary constraints), weighted by the edge's squared
// length: without them a boundary could shrink along its own surface at no cost. Removing a
// boundary vertex leaves the edge between its neighbours on the hole, so its cost is its
// quadric at the nearest point of that edge.

#include <array>
#include <span>

#include "geometry.hpp"
#include "halfedge_mesh.hpp"
#include "large_array.hpp"

namespace pmc::codec {

// x^T A x + 2 b.x + c over the plane coefficients, stored as the 10 distinct entries.
struct Quadric {
    std::array<double, 10> q{};  // a00 a01 a02 a11 a12 a22 b0 b1 b2 c

    // The squared distance to the plane n.x + d = 0 (|n| = 1), times `weight`.
    static Quadric plane(const DVec3& unit_normal, double d, double weight);
    void add(const Quadric& other, double scale = 1.0);
    double evaluate(const DVec3& x) const;
};

using Quadrics = LargeVector<Quadric>;

// One quadric per vertex slot from the mesh's non-hole faces and boundary edges; vertices
// without faces get zero. Work: O(halfedges).
void initial_quadrics(const HalfedgeMesh& mesh, Quadrics& quadrics);

// The cost of removing v given its border (the `to` vertices of its outgoing halfedges, in
// rotation order), which the caller has walked. Does not check that v can be removed.
double removal_cost(const HalfedgeMesh& mesh, Index v, std::span<const Index> border,
                    const Quadrics& quadrics);

// The cost of removing boundary vertex v, whose neighbours on its hole are a and b.
double boundary_removal_cost(const HalfedgeMesh& mesh, Index v, Index a, Index b,
                             const Quadrics& quadrics);

// After v's removal: its quadric in equal shares to its border vertices, and zero for v.
void hand_on_quadric(Index v, std::span<const Index> border, Quadrics& quadrics);

}  // namespace pmc::codec
