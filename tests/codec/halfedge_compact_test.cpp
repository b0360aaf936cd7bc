// HalfedgeMesh::compact_numbered renumbers the mesh for locality, by the numbering the chunk's
// conquest makes face by face (number_face). It must change ids only: the same polygons over
// the same vertices, twins still paired, every stored halfedge (face and vertex anchors)
// pointing at the same combinatorial element. A face list that is not every live face exactly
// once, and a numbering that misses edges or was made before the mesh changed, must be
// refused without touching the mesh.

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

// Numbers the faces of `faces` that exist, each from its face_halfedge(), then compacts.
bool compact_in_order(HalfedgeMesh& mesh, const std::vector<Index>& faces,
                      std::span<const Index> isolated, HalfedgeMesh::Renumbering& map) {
    mesh.start_numbering(map);
    for (const Index f : faces) {
        if (f < mesh.face_slots() && mesh.face_alive(f))
            mesh.number_face(mesh.face_halfedge(f), map);
    }
    return mesh.compact_numbered(faces, isolated, map);
}

std::vector<Index> conquest_order(const HalfedgeMesh& mesh, Index departure) {
    StampSet conquered;
    LargeVector<Index> queue;
    std::vector<Index> order;
    const Index departures[] = {departure};
    face_conquest(mesh, departures, conquered, queue, [&](Index f, Index) { order.push_back(f); });
    return order;
}

// What a mesh looked like before compacting, to check what compacting kept.
struct Before {
    std::vector<std::vector<Index>> cycles;
    std::vector<Index> vertex_he;
    Index departure = k_none, departure_face_degree = 0;
};

Before take(const HalfedgeMesh& mesh, Index departure) {
    Before b;
    b.cycles = cycles(mesh, {});
    for (Index v = 0; v < mesh.vertex_slots(); ++v)
        b.vertex_he.push_back(mesh.vertex_halfedge(v));
    b.departure = departure;
    b.departure_face_degree = mesh.face_degree(mesh.face(departure));
    return b;
}

void expect_renumbered_only(const Before& before, const HalfedgeMesh& mesh,
                            const HalfedgeMesh::Renumbering& map) {
    EXPECT_EQ(mesh.live_faces(), mesh.face_slots());  // no free slots are left
    EXPECT_EQ(cycles(mesh, {}), cycles_after_rename(before.cycles, map.vertex));
    for (Index h = 0; h < map.halfedge.size(); h += 2) {
        if (map.halfedge[h] != k_none) {
            EXPECT_EQ(map.halfedge[h] ^ 1u, map.halfedge[h + 1]);
        }
    }
    for (Index v = 0; v < before.vertex_he.size(); ++v) {
        ASSERT_NE(map.vertex[v], k_none);
        EXPECT_EQ(mesh.vertex_halfedge(map.vertex[v]), map.halfedge[before.vertex_he[v]]);
    }
    const Index departure = map.halfedge[before.departure];
    EXPECT_EQ(mesh.face_degree(mesh.face(departure)), before.departure_face_degree);
    // The conquest order is now the id order.
    const auto order = conquest_order(mesh, departure);
    for (Index i = 0; i < order.size(); ++i)
        EXPECT_EQ(order[i], i);
}

// Holes (hole faces), several degrees, and ids first scrambled by edits: re-edged corners,
// so free lists and appended slots exist before compacting.
std::vector<HalfedgeMesh> edited_meshes() {
    std::vector<HalfedgeMesh> out;
    for (const Mesh& input :
         {io::synthetic::grid_with_holes(9, 2), io::synthetic::mixed_degree_surface(5)}) {
        HalfedgeMesh mesh = build_from(input);
        for (Index f = 0; f < 6 && f < mesh.face_slots(); ++f) {
            if (!mesh.is_hole(f) && mesh.face_degree(f) > 3)
                mesh.split_corner(mesh.face_halfedge(f));
        }
        out.push_back(std::move(mesh));
    }
    return out;
}

TEST(HalfedgeCompact, RenumbersIdsAndNothingElse) {
    for (HalfedgeMesh& mesh : edited_meshes()) {
        const Before before = take(mesh, mesh.face_halfedge(0));
        HalfedgeMesh::Renumbering map;
        ASSERT_TRUE(compact_in_order(mesh, conquest_order(mesh, before.departure), {}, map));
        expect_renumbered_only(before, mesh, map);
    }
}

// The chunk pass numbers each face as its conquest visits it, from the face's gate rather
// than its face_halfedge(): the compacted mesh must keep the same promises.
TEST(HalfedgeCompact, NumberingMadeDuringTheConquestCompactsTheSame) {
    for (HalfedgeMesh& mesh : edited_meshes()) {
        const Before before = take(mesh, mesh.face_halfedge(0));
        HalfedgeMesh::Renumbering map;
        mesh.start_numbering(map);
        StampSet conquered;
        LargeVector<Index> queue;
        std::vector<Index> order;
        const Index departures[] = {before.departure};
        face_conquest(mesh, departures, conquered, queue, [&](Index f, Index gate) {
            order.push_back(f);
            mesh.number_face(gate, map);
        });
        ASSERT_TRUE(mesh.compact_numbered(order, {}, map));
        expect_renumbered_only(before, mesh, map);
    }
}

TEST(HalfedgeCompact, RefusesANumberingThatMissesEdgesOrIsStale) {
    HalfedgeMesh mesh = build_from(io::synthetic::quad_torus(5, 4));
    const auto before = cycles(mesh, {});
    const std::vector<Index> order = conquest_order(mesh, mesh.face_halfedge(0));
    HalfedgeMesh::Renumbering map;

    // Half of the faces numbered: the other half's edges have no number.
    mesh.start_numbering(map);
    for (std::size_t i = 0; i < order.size() / 2; ++i)
        mesh.number_face(mesh.face_halfedge(order[i]), map);
    EXPECT_FALSE(mesh.compact_numbered(order, {}, map));
    // Nothing numbered at all.
    mesh.start_numbering(map);
    EXPECT_FALSE(mesh.compact_numbered(order, {}, map));
    // A complete numbering with a bad face list.
    for (const Index f : order)
        mesh.number_face(mesh.face_halfedge(f), map);
    const std::vector<Index> missing(order.begin(), order.end() - 1);
    EXPECT_FALSE(mesh.compact_numbered(missing, {}, map));
    EXPECT_EQ(cycles(mesh, {}), before);  // untouched

    // Numbered, then the mesh changed: the numbering is stale.
    mesh.start_numbering(map);
    for (const Index f : order)
        mesh.number_face(mesh.face_halfedge(f), map);
    mesh.split_corner(mesh.face_halfedge(order[3]));
    const auto edited = cycles(mesh, {});
    const std::vector<Index> edited_order = conquest_order(mesh, mesh.face_halfedge(0));
    EXPECT_FALSE(mesh.compact_numbered(edited_order, {}, map));
    EXPECT_EQ(cycles(mesh, {}), edited);
}

TEST(HalfedgeCompact, RefusesAFaceListThatIsNotEveryLiveFaceOnce) {
    HalfedgeMesh mesh = build_from(io::synthetic::quad_torus(5, 4));
    const auto before = cycles(mesh, {});
    std::vector<Index> order = conquest_order(mesh, mesh.face_halfedge(0));
    HalfedgeMesh::Renumbering map;

    std::vector<Index> missing(order.begin(), order.end() - 1);
    EXPECT_FALSE(compact_in_order(mesh, missing, {}, map));
    std::vector<Index> repeated = missing;
    repeated.push_back(order.front());
    EXPECT_FALSE(compact_in_order(mesh, repeated, {}, map));
    std::vector<Index> out_of_range = missing;
    out_of_range.push_back(mesh.face_slots() + 7);
    EXPECT_FALSE(compact_in_order(mesh, out_of_range, {}, map));
    const Index not_isolated[] = {0};
    EXPECT_FALSE(compact_in_order(mesh, order, not_isolated, map));
    EXPECT_EQ(cycles(mesh, {}), before);  // untouched
}

}  // namespace
}  // namespace pmc::codec
