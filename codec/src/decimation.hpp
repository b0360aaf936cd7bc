#pragma once
// The decimation step of Section 3.1.1 (encoder only): patch decimation around centre vertices
// with re-edging of the non-triangle faces around them. One call makes one LOD coarser.
//
// Centres are tried in a FIFO conquest of vertices from the departure vertices (the paper's
// seed-and-grow order, Figure 2): a popped vertex that can be a centre is removed and the
// vertices of its new patch face are locked for the rest of the step; either way its unvisited
// neighbours are queued. A vertex can be a centre when it is not locked, not held (a departure
// vertex, or a vertex the surface cut made or split), has degree >= 3, and removing it keeps
// the mesh a valid polygon mesh: no border vertex of the patch may gain an edge to another
// border vertex beyond its two neighbours on the patch (which also forbids duplicate edges).
//
// A vertex on a boundary (one of its faces a hole) is a centre too, when the step allows it
// (DecimationState::boundary_centres): its hole gives up the corner, the edge a-b between its
// two neighbours on the hole joins the patch face to the hole. Before format 11 the patch
// face's other edges also had to touch no hole, so that a decoder found the hole edge as the
// only one; from 11 the chunk says which of the face's hole edges it is (lod_chunk.hpp), and
// DecimationState::several_hole_edges lifts that rule.
// The hole must keep at least 3 corners, and neither neighbour on it may be a vertex of the
// cut: removing the corner between a seam's two sides would open a crack the restore LOD
// closes only at the end: the two sides of a seam go together instead, as a seam pair of
// boundary centres, each the copy of the other, removed in the same step where both may go
// and their neighbours on their holes lie where each other's do (remove_seam_pair()): copies
// of one vertex, of which there are two, or more where seams meet. (Beside a seam's tip both
// neighbour the tip itself, which their borders may not share.) So the seam stays closed in
// every LOD. Such a patch's residual is taken against the midpoint of a
// and b, where a boundary vertex nearly lies, instead of the barycentre of its border. In
// convex-only steps the new face must also be convex. With an error gate
// (DecimationState::quadrics), its removal must also cost at most the step's threshold
// (removal_cost.hpp): the conquest's order and locks stay, only the costly vertices (creases,
// corners, curved spots) wait for a later, coarser step.
//
// A vertex with only two edges, to a and b (a chord vertex, DecimationState::chords, format
// 13), cannot be a patch's centre: re-edging would cut the same corner off both its faces. It
// goes as a chord instead, in steps without the convex rule (the encoder allows chords in the
// coarse steps only, format.hpp's chords_allowed()): its two faces merge into one,
// with no re-edging, when that face repeats no vertex and keeps at least 3; the decoder puts
// it back on a chord of the face between a and b, its residual taken against their midpoint.
// On a boundary (an ear: one face and a hole) the hole gives up the corner as for a boundary
// centre, with the same rules, and the face must keep 3 corners. Polygon meshes leave such
// vertices behind (a border vertex of degree 3 loses its spoke), and without chords they stay
// down to the base mesh.
//
// The decoder never sees this order: it only needs the faces and edges the step marked.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "halfedge_mesh.hpp"
#include "large_array.hpp"
#include "lifting.hpp"
#include "removal_cost.hpp"
#include "stamp_set.hpp"

namespace pmc::codec {

struct Patch {
    Index face;      // the polygon left where the centre was
    Index centre;    // the removed vertex (encoder's vertex id)
    IVec3 residual;  // centre - prediction_point() of the patch (Equation 1)
};

enum class ConvexOnly { yes, no };

// What a step records per face slot for the chunk that codes it, in one record: the chunk's
// face conquest reads it for every face, in conquest order, which is not the order the step
// made the patches in, so whether a face is a patch and its residual come with one random
// read (before: a stamp array, an index array and the residual list, three).
struct PatchMark {
    std::uint32_t step = 0;    // == DecimationState::step: a patch face of that step
    Index index = k_none;      // its patch's index in DecimationResult::patches
    IVec3 residual{};          // that patch's residual
    bool boundary = false;     // its centre was a boundary vertex
    Index hole_edge = k_none;  // then: the edge (halfedge >> 1) its hole gave up the corner to
    bool chord = false;        // its centre was a chord vertex (two edges, to chord_ends)
    std::array<Index, 2> chord_ends{k_none, k_none};
};

// What DecimationState::fixed holds per vertex.
inline constexpr std::uint8_t k_vertex_free = 0;
inline constexpr std::uint8_t k_vertex_departure = 1;  // never removed
// A vertex of the cut (surface_cut.hpp): never removed, and no boundary centre beside it on
// its hole; k_vertex_copy marks a copy or a vertex with copies (the base mesh refers copies to
// each other, base_mesh.hpp), k_vertex_cut a seam's tip, which has none.
inline constexpr std::uint8_t k_vertex_cut = 2;
inline constexpr std::uint8_t k_vertex_copy = 3;
inline bool is_cut_vertex(std::uint8_t fixed) {
    return fixed >= k_vertex_cut;
}

struct DecimationResult {
    LargeVector<Patch> patches;
    std::uint64_t chords = 0;  // of them, chord vertices' (ears too)
    std::uint64_t ears = 0;    // of those, ears'
};

// State kept across steps; marks are stamped with the step number, so nothing is cleared.
struct DecimationState {
    std::uint32_t step = 0;
    LargeVector<std::uint8_t> fixed;  // k_vertex_* per vertex slot
    // Per vertex slot, or empty: a copy's one other copy (k_none: none, or more than one),
    // with which it may go as a seam pair.
    LargeVector<Index> partner;
    bool boundary_centres = false;             // boundary vertices may be centres (format 10)
    bool several_hole_edges = false;           // a boundary centre's patch face may have other
                                               // hole edges (format 11)
    bool chords = false;                       // chord vertices may be centres (format 13)
    LargeVector<std::uint32_t> vertex_mark;    // == step: visited or locked in this step
    LargeVector<PatchMark> face_patch;         // per face slot
    LargeVector<std::uint32_t> edge_inserted;  // == step: inserted by re-edging in this step
    LargeVector<std::uint32_t> tag;            // scratch for the manifold test
    std::uint32_t tag_value = 0;
    LargeVector<Index> queue;
    StampSet queued;          // in the queue this step: a vertex is queued once (see run())
    DecimationResult result;  // the last step's; kept so its buffer is reused step after step
    // When set, a step adds each patch's residual to the lifting sums of its border vertices
    // (the vertices of the patch face, add_lifting_sums() in lifting.hpp) as it removes the
    // centre, while their records are in cache; the caller applies and zeroes them.
    LiftSums* lift_sums = nullptr;
    // The error gate, when set: each vertex's quadric (removal_cost.hpp), handed on to its
    // patch as it is removed; its removal cost, measured by measure_removal_costs() before the
    // step; and the most a centre may cost in this step.
    Quadrics* quadrics = nullptr;
    LargeVector<float> cost;  // per vertex slot; infinite for a vertex that cannot be a centre
    float max_cost = 0;
    // The most a boundary centre may cost. A step the gate leaves open to every interior
    // centre may still hold back the costly boundary ones: a boundary vertex's fan is often a
    // wide one of slivers, whose removal moves the surface far even in the finest steps.
    float max_boundary_cost = 0;
};

// Measures what removing each vertex that could be a centre would cost (not held, off the
// boundary unless state.boundary_centres, degree >= 3) and sets state.max_cost to the given
// quantile of those costs (0 < share <= 1): the cheapest `share` may go in this step. Needs
// state.quadrics. Work: O(sum of valences).
void measure_removal_costs(const HalfedgeMesh& mesh, DecimationState& state, double share);

// Runs one decimation step. Positions are read (convexity, residuals), not changed. The result
// is state.result, valid until the next step.
// Work: O(sum of vertex valences) plus O(patch size * border valence) per patch.
const DecimationResult& decimation_step(HalfedgeMesh& mesh, std::span<const Index> departures,
                                        DecimationState& state, ConvexOnly convex_only);

// How many centres decimation_step would remove, without changing the mesh: the same FIFO and
// the same locks, every test made on the mesh as it is. Exact on a closed mesh of triangles (a
// removal there changes no face an unlocked vertex has); on polygons, where re-edging cuts
// faces beyond the patch, and on open meshes, whose boundary centres shorten a hole that
// unlocked vertices share, an estimate. Stops once `limit` are found, so it returns
// min(count, limit). Work: that of a step up to where it stops, less the removals. The encoder
// asks convex_step_pays() instead; this exact count is what the tests check the dry run by.
std::uint64_t count_centres(HalfedgeMesh& mesh, std::span<const Index> departures,
                            DecimationState& state, ConvexOnly convex_only, std::uint64_t limit);

// Whether a convex-only step would remove at least `needed` centres, by the dry run of
// count_centres(), which also gives up (false) once a quarter of the live vertices are visited
// or locked and the centres found among them, extrapolated to the whole mesh, fall short of
// 3/4 of `needed`. The conquest grows from the departures over the whole surface, so on a
// mesh of even character the first quarter foretells the rest; where it does not, the answer
// only changes which kind of step is made, and both decode. Changes nothing. Work: at most
// that of count_centres().
bool convex_step_pays(HalfedgeMesh& mesh, std::span<const Index> departures, DecimationState& state,
                      std::uint64_t needed);

// Sizes the per-element arrays of `state` for the mesh's current slot counts.
void fit_state(const HalfedgeMesh& mesh, DecimationState& state);

}  // namespace pmc::codec
