// HalfedgeMesh::compact renumbers the encoder's mesh for locality. It must change ids only:
// the same polygons over the same vertices, twins still paired, every stored halfedge (face
// and vertex anchors) pointing at the same combinatorial element, and a face list that is not
// every live face exactly once must be refused without touching the mesh.

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "face_conquest.hpp"
#include "halfedge_fixture.hpp"
#include "halfedge_mesh.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

using test::build_from;

// Each real face as its vertex cycle, rotated to start at its smallest id, after `rename`.
std::vector<std::vector<Index>> cycles(const HalfedgeMesh& mesh, const std::vector<Index>& rename) {
    std::vector<std::vector<Index>> out;
    for (Index f = 0; f < mesh.face_slots(); ++f) {
        if (!mesh.face_alive(f) || mesh.is_hole(f))
            continue;
        std::vector<Index> c;
        const Index h0 = mesh.face_halfedge(f);
        Index h = h0;
        do {
            c.push_back(rename.empty() ? mesh.to(h) : rename[mesh.to(h)]);
            h = mesh.next(h);
        } while (h != h0);
        std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
        out.push_back(c);
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::vector<Index>> cycles_after_rename(std::vector<std::vector<Index>> cs,
                                                    const LargeVector<Index>& rename) {
    for (auto& c : cs) {
        for (Index& v : c)
            v = rename[v];
        std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    }
    std::sort(cs.begin(), cs.end());
    return cs;
}

std::vector<Index> conquest_order(const HalfedgeMesh& mesh, Index departure) {
    StampSet conquered;
    LargeVector<Index> queue;
    std::vector<Index> order;
    const Index departures[] = {departure};
    face_conquest(mesh, departures, conquered, queue, [&](Index f, Index) { order.push_back(f); });
    return order;
}

TEST(HalfedgeCompact, RenumbersIdsAndNothingElse) {
    // Holes (hole faces), several degrees, and a mesh whose ids are first scrambled by edits.
    for (const Mesh& input :
         {io::synthetic::grid_with_holes(9, 2), io::synthetic::mixed_degree_surface(5)}) {
        HalfedgeMesh mesh = build_from(input);
        // Re-edge a few corners so free lists and appended slots exist before compacting.
        for (Index f = 0; f < 6 && f < mesh.face_slots(); ++f) {
            if (!mesh.is_hole(f) && mesh.face_degree(f) > 3)
                mesh.split_corner(mesh.face_halfedge(f));
        }
        const Index departure = mesh.face_halfedge(0);
        const auto before = cycles(mesh, {});
        std::vector<Index> old_vertex_he;
        for (Index v = 0; v < mesh.vertex_slots(); ++v)
            old_vertex_he.push_back(mesh.vertex_halfedge(v));
        const Index departure_face_degree = mesh.face_degree(mesh.face(departure));

        HalfedgeMesh::Renumbering map;
        ASSERT_TRUE(mesh.compact(conquest_order(mesh, departure), {}, map));
        EXPECT_EQ(mesh.live_faces(), mesh.face_slots());  // no free slots are left
        EXPECT_EQ(cycles(mesh, {}), cycles_after_rename(before, map.vertex));
        for (Index h = 0; h < map.halfedge.size(); h += 2) {
            if (map.halfedge[h] != k_none) {
                EXPECT_EQ(map.halfedge[h] ^ 1u, map.halfedge[h + 1]);
            }
        }
        for (Index v = 0; v < old_vertex_he.size(); ++v) {
            ASSERT_NE(map.vertex[v], k_none);
            EXPECT_EQ(mesh.vertex_halfedge(map.vertex[v]), map.halfedge[old_vertex_he[v]]);
        }
        EXPECT_EQ(mesh.face_degree(mesh.face(map.halfedge[departure])), departure_face_degree);
        // The conquest order is now the id order.
        const auto order = conquest_order(mesh, map.halfedge[departure]);
        for (Index i = 0; i < order.size(); ++i)
            EXPECT_EQ(order[i], i);
    }
}

TEST(HalfedgeCompact, RefusesAFaceListThatIsNotEveryLiveFaceOnce) {
    HalfedgeMesh mesh = build_from(io::synthetic::quad_torus(5, 4));
    const auto before = cycles(mesh, {});
    std::vector<Index> order = conquest_order(mesh, mesh.face_halfedge(0));
    HalfedgeMesh::Renumbering map;

    std::vector<Index> missing(order.begin(), order.end() - 1);
    EXPECT_FALSE(mesh.compact(missing, {}, map));
    std::vector<Index> repeated = missing;
    repeated.push_back(order.front());
    EXPECT_FALSE(mesh.compact(repeated, {}, map));
    std::vector<Index> out_of_range = missing;
    out_of_range.push_back(mesh.face_slots() + 7);
    EXPECT_FALSE(mesh.compact(out_of_range, {}, map));
    const Index not_isolated[] = {0};
    EXPECT_FALSE(mesh.compact(order, not_isolated, map));
    EXPECT_EQ(cycles(mesh, {}), before);  // untouched
}

}  // namespace
}  // namespace pmc::codec
