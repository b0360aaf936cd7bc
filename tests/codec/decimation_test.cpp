// The decimation dry run the encoder uses to decide whether a convex-only step pays: on a
// mesh of triangles it must count exactly the centres the real step then removes, stop at its
// limit, and never change the mesh.

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "decimation.hpp"
#include "halfedge_fixture.hpp"
#include "halfedge_mesh.hpp"
#include "lifting.hpp"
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

}  // namespace
}  // namespace pmc::codec
