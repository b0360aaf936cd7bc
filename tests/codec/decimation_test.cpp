// The decimation dry run the encoder uses to decide whether a convex-only step pays: on a
// mesh of triangles it must count exactly the centres the real step then removes, stop at its
// limit, and never change the mesh.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "decimation.hpp"
#include "geometry.hpp"
#include "halfedge_fixture.hpp"
#include "halfedge_mesh.hpp"
#include "lifting.hpp"
#include "pmc/codec/triangulate.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

using test::build_from;

// Every halfedge record and position, to compare a mesh before and after.
struct Snapshot {
    std::vector<Index> links;
    std::vector<IVec3> positions;
    bool operator==(const Snapshot&) const = default;
};

Snapshot snapshot(const HalfedgeMesh& mesh) {
    Snapshot s;
    for (Index h = 0; h < mesh.halfedge_slots(); ++h) {
        s.links.insert(s.links.end(), {mesh.to(h), mesh.next(h), mesh.face(h)});
    }
    for (Index v = 0; v < mesh.vertex_slots(); ++v) {
        s.links.push_back(mesh.vertex_halfedge(v));
        s.positions.push_back(mesh.position(v));
    }
    return s;
}

// A mesh ready for a decimation step, as the encoder prepares it: one departure, whose two
// vertices are fixed.
struct StepSetup {
    explicit StepSetup(const Mesh& input)
        : mesh(build_from(input)), departures{mesh.face_halfedge(0)} {
        fit_state(mesh, state);
        state.fixed[mesh.from(departures[0])] = 1;
        state.fixed[mesh.to(departures[0])] = 1;
    }
    HalfedgeMesh mesh;
    std::vector<Index> departures;
    DecimationState state;
};

TEST(Decimation, DryRunCountsExactlyTheCentresOfATriangleMeshStep) {
    // A smooth sphere (convex rule passes often) and a noisy one (it fails often).
    for (const Mesh& input :
         {io::synthetic::triangle_sphere(3), io::synthetic::bumpy_sphere(3, 7)}) {
        for (const ConvexOnly convex : {ConvexOnly::yes, ConvexOnly::no}) {
            StepSetup setup(input);
            auto& [mesh, departures, state] = setup;
            const Snapshot before = snapshot(mesh);
            const std::uint64_t counted =
                count_centres(mesh, departures, state, convex, ~std::uint64_t{0});
            EXPECT_TRUE(snapshot(mesh) == before) << "the dry run changed the mesh";
            // With a limit below the count it stops there, and still changes nothing.
            EXPECT_EQ(count_centres(mesh, departures, state, convex, counted / 2), counted / 2);
            EXPECT_TRUE(snapshot(mesh) == before);
            const DecimationResult step = decimation_step(mesh, departures, state, convex);
            EXPECT_GT(counted, 0u);
            EXPECT_EQ(counted, step.patches.size());
        }
    }
}

TEST(Decimation, ConvexStepPaysAnswersFromTheDryRunAndChangesNothing) {
    for (const Mesh& input :
         {io::synthetic::triangle_sphere(3), io::synthetic::bumpy_sphere(3, 7)}) {
        StepSetup setup(input);
        auto& [mesh, departures, state] = setup;
        const Snapshot before = snapshot(mesh);
        const std::uint64_t counted =
            count_centres(mesh, departures, state, ConvexOnly::yes, ~std::uint64_t{0});
        ASSERT_GT(counted, 1u);
        // Well within what the step removes: yes. Twice as many: no, whether the dry run
        // gives up early or counts to the end.
        EXPECT_TRUE(convex_step_pays(mesh, departures, state, counted / 2));
        EXPECT_TRUE(convex_step_pays(mesh, departures, state, counted));
        EXPECT_FALSE(convex_step_pays(mesh, departures, state, 2 * counted));
        EXPECT_TRUE(snapshot(mesh) == before) << "the dry run changed the mesh";
    }
}

TEST(Decimation, StepAddsTheLiftingSumsOfItsPatchFaces) {
    // The encoder lifts from the sums the step adds while it removes each centre; they must be
    // what add_lifting_sums() makes from the finished patch faces, polygons (re-edging) too.
    for (const Mesh& input : {io::synthetic::bumpy_sphere(3, 7), io::synthetic::quad_torus(12, 9),
                              io::synthetic::mixed_degree_surface(6)}) {
        for (const ConvexOnly convex : {ConvexOnly::yes, ConvexOnly::no}) {
            StepSetup setup(input);
            auto& [mesh, departures, state] = setup;
            LiftSums during;
            state.lift_sums = &during;
            const DecimationResult step = decimation_step(mesh, departures, state, convex);
            ASSERT_GT(step.patches.size(), 0u);
            std::vector<PatchResidual> patches;
            for (const Patch& p : step.patches)
                patches.push_back({p.face, p.residual});
            LiftSums after;
            add_lifting_sums(mesh, patches, after);
            ASSERT_EQ(during.size(), after.size());
            std::size_t moved = 0;
            for (std::size_t v = 0; v < during.size(); ++v) {
                EXPECT_EQ(during[v], after[v]) << "vertex " << v;
                moved += during[v] != std::array<std::int64_t, 3>{0, 0, 0};
            }
            EXPECT_GT(moved, 0u);
            // A dry run adds nothing.
            LiftSums dry;
            state.lift_sums = &dry;
            (void)count_centres(mesh, departures, state, convex, ~std::uint64_t{0});
            for (const auto& sum : dry)
                EXPECT_EQ(sum, (std::array<std::int64_t, 3>{0, 0, 0}));
        }
    }
}

// The corners of every hole face, and the number of boundary vertices.
std::size_t hole_corners(const HalfedgeMesh& mesh) {
    std::size_t corners = 0;
    for (Index f = 0; f < mesh.face_slots(); ++f) {
        if (!mesh.face_alive(f) || !mesh.is_hole(f))
            continue;
        const Index h0 = mesh.face_halfedge(f);
        Index h = h0;
        do {
            ++corners;
            h = mesh.next(h);
        } while (h != h0);
    }
    return corners;
}

// How many edges of face f lie on a hole.
int hole_edges(const HalfedgeMesh& mesh, Index f) {
    int count = 0;
    const Index h0 = mesh.face_halfedge(f);
    Index h = h0;
    do {
        count += mesh.is_hole(mesh.face(mesh.twin(h))) ? 1 : 0;
        h = mesh.next(h);
    } while (h != h0);
    return count;
}

// Whether halfedge h's edge is `edge` (PatchMark::hole_edge: halfedge >> 1) and lies between
// face f and a hole.
bool is_hole_edge_of(const HalfedgeMesh& mesh, Index f, Index edge) {
    const Index h0 = mesh.face_halfedge(f);
    Index h = h0;
    do {
        if ((h >> 1) == edge && mesh.is_hole(mesh.face(mesh.twin(h))))
            return true;
        h = mesh.next(h);
    } while (h != h0);
    return false;
}

// Before format 11 a boundary centre's patch face has exactly one hole edge; from 11
// (several_hole_edges) it may have more, and its mark names the one its hole gave up the
// corner to. Either way the holes lose exactly one corner per boundary centre.
TEST(Decimation, BoundaryCentresGiveTheirCornerToOneHoleEdgeAndShortenTheHole) {
    const std::pair<const char*, Mesh> inputs[] = {
        {"quad grid", io::synthetic::quad_grid(12, 9)},
        {"hexagon patch", io::synthetic::hexagon_patch(4)},
        {"grid with holes", io::synthetic::grid_with_holes(14, 3)},
        // Two rows of triangles: a border vertex's far edges lie on the border too.
        {"triangle strip", triangulate(io::synthetic::quad_grid(12, 2), Triangulation::fan)}};
    for (const bool several : {false, true}) {
        SCOPED_TRACE(several ? "several hole edges" : "one hole edge");
        std::size_t with_several = 0;
        for (const auto& [name, input] : inputs) {
            SCOPED_TRACE(name);
            for (const ConvexOnly convex : {ConvexOnly::yes, ConvexOnly::no}) {
                StepSetup setup(input);
                auto& [mesh, departures, state] = setup;
                state.boundary_centres = true;
                state.several_hole_edges = several;
                const std::size_t corners_before = hole_corners(mesh);
                std::vector<std::uint8_t> was_boundary(mesh.vertex_slots());
                for (Index v = 0; v < mesh.vertex_slots(); ++v)
                    was_boundary[v] = mesh.is_boundary_vertex(v) ? 1 : 0;
                const DecimationResult step = decimation_step(mesh, departures, state, convex);
                std::size_t boundary_centres = 0;
                for (const Patch& p : step.patches) {
                    const PatchMark& mark = state.face_patch[p.face];
                    EXPECT_EQ(mark.boundary, was_boundary[p.centre] != 0);
                    if (mark.boundary) {
                        ++boundary_centres;
                        const int count = hole_edges(mesh, p.face);
                        if (several) {
                            EXPECT_GE(count, 1) << "centre " << p.centre;
                        } else {
                            EXPECT_EQ(count, 1) << "centre " << p.centre;
                        }
                        with_several += count > 1 ? 1 : 0;
                        EXPECT_TRUE(is_hole_edge_of(mesh, p.face, mark.hole_edge))
                            << "centre " << p.centre;
                    }
                    EXPECT_EQ(mesh.vertex_halfedge(p.centre), k_none);
                }
                // Along the hexagon patch's border every face has several hole edges: with one
                // hole edge allowed, none goes.
                if (convex == ConvexOnly::no && (several || std::string(name) != "hexagon patch")) {
                    EXPECT_GT(boundary_centres, 0u);
                }
                EXPECT_EQ(hole_corners(mesh), corners_before - boundary_centres);
            }
        }
        if (several) {
            EXPECT_GT(with_several, 0u);
        }
    }
}

// The vertices of face f.
std::vector<Index> face_vertices(const HalfedgeMesh& mesh, Index f) {
    std::vector<Index> vertices;
    const Index h0 = mesh.face_halfedge(f);
    Index h = h0;
    do {
        vertices.push_back(mesh.to(h));
        h = mesh.next(h);
    } while (h != h0);
    return vertices;
}

// A grid and a sphere whose edges are split leave a vertex with two edges on every old edge:
// inside, between two faces; on the grid's border, an ear (one face and the hole). Such a
// vertex can only go as a chord (decimation.hpp): its faces merge into one without re-edging,
// and it lies between the two corners its mark names.
TEST(Decimation, ChordVerticesMergeTheirFacesWhenTheStepAllowsThem) {
    const std::pair<const char*, Mesh> inputs[] = {
        {"split quad grid", io::synthetic::split_edges(io::synthetic::quad_grid(8, 6))},
        {"split bumpy sphere", io::synthetic::split_edges(io::synthetic::bumpy_sphere(2, 3))}};
    for (const auto& [name, input] : inputs) {
        SCOPED_TRACE(name);
        for (const bool chords : {false, true}) {
            for (const ConvexOnly convex : {ConvexOnly::yes, ConvexOnly::no}) {
                SCOPED_TRACE(std::string(chords ? "chords" : "no chords") +
                             (convex == ConvexOnly::yes ? ", convex only" : ""));
                StepSetup setup(input);
                auto& [mesh, departures, state] = setup;
                state.boundary_centres = true;
                state.several_hole_edges = true;
                state.chords = chords;
                std::vector<std::uint32_t> valence(mesh.vertex_slots());
                std::vector<std::uint8_t> was_boundary(mesh.vertex_slots());
                for (Index v = 0; v < mesh.vertex_slots(); ++v) {
                    valence[v] = mesh.vertex_valence(v);
                    was_boundary[v] = mesh.is_boundary_vertex(v) ? 1 : 0;
                }
                const std::size_t corners_before = hole_corners(mesh);
                const DecimationResult step = decimation_step(mesh, departures, state, convex);
                std::uint64_t chord_count = 0, ears = 0, boundary_centres = 0;
                for (const Patch& p : step.patches) {
                    const PatchMark& mark = state.face_patch[p.face];
                    EXPECT_EQ(mark.chord, valence[p.centre] == 2) << "centre " << p.centre;
                    boundary_centres += mark.boundary ? 1 : 0;
                    if (!mark.chord)
                        continue;
                    ++chord_count;
                    ears += mark.boundary ? 1 : 0;
                    EXPECT_EQ(mark.boundary, was_boundary[p.centre] != 0);
                    const std::vector<Index> corners = face_vertices(mesh, p.face);
                    EXPECT_GE(corners.size(), 3u);
                    for (const Index end : mark.chord_ends) {
                        EXPECT_NE(std::find(corners.begin(), corners.end(), end), corners.end());
                    }
                    // Its residual is taken against the midpoint of the corners it joins.
                    const IVec3 mid = midpoint(mesh.position(mark.chord_ends[0]),
                                               mesh.position(mark.chord_ends[1]));
                    for (int k = 0; k < 3; ++k)
                        EXPECT_EQ(p.residual[k], mesh.position(p.centre)[k] - mid[k]);
                    if (mark.boundary) {
                        EXPECT_TRUE(is_hole_edge_of(mesh, p.face, mark.hole_edge));
                    }
                }
                EXPECT_EQ(step.chords, chord_count);
                EXPECT_EQ(step.ears, ears);
                if (!chords || convex == ConvexOnly::yes) {
                    EXPECT_EQ(chord_count, 0u);
                } else {
                    EXPECT_GT(chord_count, 0u);
                    if (std::string(name) == "split quad grid") {
                        EXPECT_GT(ears, 0u);
                    }
                }
                // Every boundary centre (ears too) gives the hole one corner.
                EXPECT_EQ(hole_corners(mesh), corners_before - boundary_centres);
                std::vector<Vec3d> positions(mesh.vertex_slots());
                for (Index v = 0; v < mesh.vertex_slots(); ++v) {
                    const IVec3& q = mesh.position(v);
                    positions[v] = {double(q[0]), double(q[1]), double(q[2])};
                }
                EXPECT_TRUE(validate_mesh(mesh.to_mesh(positions)).ok());
            }
        }
    }
}

TEST(Decimation, BoundaryVerticesStayWithoutBoundaryCentresOrBesideACutVertex) {
    const Mesh input = io::synthetic::quad_grid(12, 9);
    {
        StepSetup setup(input);  // boundary centres not allowed (formats before 10)
        auto& [mesh, departures, state] = setup;
        const std::size_t corners_before = hole_corners(mesh);
        const DecimationResult step = decimation_step(mesh, departures, state, ConvexOnly::no);
        EXPECT_GT(step.patches.size(), 0u);
        EXPECT_EQ(hole_corners(mesh), corners_before);
    }
    {
        // Every other boundary vertex is a vertex of the cut: each of the others has one beside
        // it on the hole, so no boundary vertex may go.
        StepSetup setup(input);
        auto& [mesh, departures, state] = setup;
        state.boundary_centres = true;
        for (Index f = 0; f < mesh.face_slots(); ++f) {
            if (!mesh.face_alive(f) || !mesh.is_hole(f))
                continue;
            const Index h0 = mesh.face_halfedge(f);
            Index h = h0;
            bool cut = true;
            do {
                if (cut && state.fixed[mesh.to(h)] == k_vertex_free)
                    state.fixed[mesh.to(h)] = k_vertex_cut;
                cut = !cut;
                h = mesh.next(h);
            } while (h != h0);
        }
        const std::size_t corners_before = hole_corners(mesh);
        const DecimationResult step = decimation_step(mesh, departures, state, ConvexOnly::no);
        EXPECT_GT(step.patches.size(), 0u);
        EXPECT_EQ(hole_corners(mesh), corners_before);
    }
}

}  // namespace
}  // namespace pmc::codec
