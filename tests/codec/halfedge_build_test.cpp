// The encoder builds its halfedge mesh from the validator's corner pairing
// (corner_twins.hpp). That must give exactly the mesh build() makes by pairing the corners
// itself, on every family (boundaries, several components, any degree), and the validator
// must refuse what validate_mesh refuses, with the same message. Laid out in the input's
// conquest order (input_order.hpp), it must be the same mesh renumbered.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "corner_twins.hpp"
#include "halfedge_fixture.hpp"
#include "halfedge_mesh.hpp"
#include "input_order.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

using test::integer_positions;

// Every link of every halfedge, face and vertex.
std::vector<Index> links(const HalfedgeMesh& mesh) {
    std::vector<Index> out;
    for (Index h = 0; h < mesh.halfedge_slots(); ++h)
        out.insert(out.end(), {mesh.to(h), mesh.next(h), mesh.prev(h), mesh.face(h)});
    for (Index f = 0; f < mesh.face_slots(); ++f)
        out.insert(out.end(), {mesh.face_halfedge(f), mesh.is_hole(f) ? 1u : 0u});
    for (Index v = 0; v < mesh.vertex_slots(); ++v)
        out.push_back(mesh.vertex_halfedge(v));
    return out;
}

TEST(HalfedgeBuild, ValidatorPairingGivesTheSameMesh) {
    for (const auto& [name, mesh] : io::synthetic::test_families()) {
        LargeVector<std::uint32_t> twins;
        ASSERT_TRUE(validate_mesh_with_twins(mesh, twins).ok()) << name;
        ASSERT_EQ(twins.size(), mesh.face_indices.size()) << name;
        auto paired = HalfedgeMesh::build(integer_positions(mesh), mesh.face_offsets,
                                          mesh.face_indices, {}, twins);
        auto own =
            HalfedgeMesh::build(integer_positions(mesh), mesh.face_offsets, mesh.face_indices);
        ASSERT_TRUE(paired.ok() && own.ok()) << name;
        EXPECT_EQ(links(*paired), links(*own)) << name;
    }
}

TEST(HalfedgeBuild, ValidatorWithTwinsRefusesWhatValidateRefuses) {
    Mesh bowtie;
    for (int i = 0; i < 5; ++i)
        bowtie.positions.push_back({static_cast<double>(i), static_cast<double>(i % 2), 0});
    bowtie.add_face({0, 1, 2});
    bowtie.add_face({2, 3, 4});
    LargeVector<std::uint32_t> twins;
    const Status with_twins = validate_mesh_with_twins(bowtie, twins);
    const Status plain = validate_mesh(bowtie);
    ASSERT_FALSE(with_twins.ok());
    ASSERT_FALSE(plain.ok());
    EXPECT_EQ(with_twins.error().code, plain.error().code);
    EXPECT_EQ(with_twins.error().message, plain.error().message);
}

// Every halfedge in input terms: its input vertices, its face (the input face, or for a hole
// the lowest input vertex of the hole) and the head of the next halfedge; plus each vertex's
// halfedge and each input face's halfedge, in the same terms.
using Described = std::array<std::uint64_t, 5>;
struct InputTerms {
    std::vector<Described> halfedges, vertex_halfedges, face_halfedges;
};

InputTerms describe(const HalfedgeMesh& mesh, std::span<const Index> face_source,
                    std::span<const Index> vertex_source, std::size_t input_faces) {
    auto hole_id = [&](Index f) {
        Index lowest = k_none;
        const Index h0 = mesh.face_halfedge(f);
        Index h = h0;
        do {
            lowest = std::min(lowest, vertex_source[mesh.to(h)]);
            h = mesh.next(h);
        } while (h != h0);
        return std::uint64_t{lowest} + (std::uint64_t{1} << 40);
    };
    auto face_term = [&](Index f) {
        return mesh.is_hole(f) ? hole_id(f) : std::uint64_t{face_source[f]};
    };
    auto term = [&](Index h) -> Described {
        return {vertex_source[mesh.from(h)], vertex_source[mesh.to(h)], face_term(mesh.face(h)),
                vertex_source[mesh.to(mesh.next(h))], 0};
    };
    InputTerms out;
    for (Index h = 0; h < mesh.halfedge_slots(); ++h)
        out.halfedges.push_back(term(h));
    std::sort(out.halfedges.begin(), out.halfedges.end());
    for (Index v = 0; v < mesh.vertex_slots(); ++v) {
        const Index h = mesh.vertex_halfedge(v);
        out.vertex_halfedges.push_back(h == k_none ? Described{vertex_source[v], k_none, 0, 0, 1}
                                                   : term(h));
    }
    std::sort(out.vertex_halfedges.begin(), out.vertex_halfedges.end());
    for (Index f = 0; f < input_faces; ++f)
        out.face_halfedges.push_back(term(mesh.face_halfedge(f)));
    std::sort(out.face_halfedges.begin(), out.face_halfedges.end());
    return out;
}

TEST(HalfedgeBuild, ConquestLayoutIsTheSameMeshRenumbered) {
    for (const auto& [name, mesh] : io::synthetic::test_families()) {
        LargeVector<std::uint32_t> twins;
        ASSERT_TRUE(validate_mesh_with_twins(mesh, twins).ok()) << name;
        const InputOrder order = conquer_input_corners(mesh.face_offsets, twins);
        const std::size_t nf = mesh.face_count();

        // Every face once, entered by a corner of its own; each component starts with its
        // lowest face, entered by that face's first corner.
        ASSERT_EQ(order.faces.size(), nf) << name;
        ASSERT_EQ(order.gates.size(), nf) << name;
        std::vector<Index> sorted(order.faces.begin(), order.faces.end());
        std::sort(sorted.begin(), sorted.end());
        for (std::size_t i = 0; i < nf; ++i) {
            ASSERT_EQ(sorted[i], i) << name;
            const Index f = order.faces[i];
            EXPECT_GE(order.gates[i], mesh.face_offsets[f]) << name;
            EXPECT_LT(order.gates[i], mesh.face_offsets[f + 1]) << name;
        }
        ASSERT_FALSE(order.component_starts.empty()) << name;
        for (std::size_t k = 0; k < order.component_starts.size(); ++k) {
            const Index start = order.component_starts[k];
            const Index end = k + 1 < order.component_starts.size() ? order.component_starts[k + 1]
                                                                    : static_cast<Index>(nf);
            const Index first = order.faces[start];
            EXPECT_EQ(*std::min_element(order.faces.begin() + start, order.faces.begin() + end),
                      first)
                << name;
            EXPECT_EQ(order.gates[start], mesh.face_offsets[first]) << name;
        }

        LargeVector<Index> vertex_source;
        const HalfedgeMesh::Layout layout{order.faces, order.gates, &vertex_source};
        auto laid = HalfedgeMesh::build(integer_positions(mesh), mesh.face_offsets,
                                        mesh.face_indices, {}, twins, &layout);
        auto plain = HalfedgeMesh::build(integer_positions(mesh), mesh.face_offsets,
                                         mesh.face_indices, {}, twins);
        ASSERT_TRUE(laid.ok() && plain.ok()) << name;
        ASSERT_EQ(vertex_source.size(), mesh.vertex_count()) << name;

        // Vertices numbered in the order the laid-out faces first use them.
        std::vector<bool> seen(mesh.vertex_count(), false);
        Index expected = 0;
        for (const Index f : order.faces) {
            for (std::uint32_t c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
                const std::uint32_t v = mesh.face_indices[c];
                if (!seen[v]) {
                    seen[v] = true;
                    EXPECT_EQ(vertex_source[expected++], v) << name;
                }
            }
        }
        for (Index v = 0; v < mesh.vertex_count(); ++v)
            EXPECT_EQ(laid->position(v), plain->position(vertex_source[v])) << name;

        // Face i is input face faces[i], its halfedge that of corner gates[i].
        for (std::size_t i = 0; i < nf; ++i) {
            const Index h = laid->face_halfedge(static_cast<Index>(i));
            const Index gate = order.gates[i];
            EXPECT_EQ(vertex_source[laid->from(h)], mesh.face_indices[gate]) << name;
        }

        // A vertex's halfedge is that of its last corner in input order: the decimation walks
        // rings from it, so this is what keeps the layout from changing the stream.
        std::vector<std::array<Index, 2>> last(mesh.vertex_count(), {k_none, k_none});
        for (Index f = 0; f < nf; ++f) {
            const std::uint32_t b = mesh.face_offsets[f], e = mesh.face_offsets[f + 1];
            for (std::uint32_t c = b; c < e; ++c)
                last[mesh.face_indices[c]] = {mesh.face_indices[c + 1 < e ? c + 1 : b], f};
        }
        for (Index v = 0; v < mesh.vertex_count(); ++v) {
            const Index h = laid->vertex_halfedge(v);
            const std::uint32_t u = vertex_source[v];
            if (last[u][0] == k_none) {
                EXPECT_EQ(h, k_none) << name;
                continue;
            }
            EXPECT_EQ(vertex_source[laid->to(h)], last[u][0]) << name;
            EXPECT_EQ(order.faces[laid->face(h)], last[u][1]) << name;
        }

        std::vector<Index> identity(mesh.vertex_count());
        for (Index v = 0; v < identity.size(); ++v)
            identity[v] = v;
        std::vector<Index> plain_faces(nf);
        for (Index f = 0; f < nf; ++f)
            plain_faces[f] = f;
        const InputTerms a = describe(*laid, order.faces, vertex_source, nf);
        const InputTerms b = describe(*plain, plain_faces, identity, nf);
        EXPECT_EQ(a.halfedges, b.halfedges) << name;
        EXPECT_EQ(a.vertex_halfedges, b.vertex_halfedges) << name;
        EXPECT_EQ(laid->live_vertices(), plain->live_vertices()) << name;
        EXPECT_EQ(laid->live_real_faces(), plain->live_real_faces()) << name;
    }
}

TEST(HalfedgeBuild, BadLayoutsAreRefused) {
    const Mesh mesh = io::synthetic::quad_torus(4, 3);
    LargeVector<std::uint32_t> twins;
    ASSERT_TRUE(validate_mesh_with_twins(mesh, twins).ok());
    const InputOrder order = conquer_input_corners(mesh.face_offsets, twins);
    ASSERT_GE(order.faces.size(), 2u);
    auto refused = [&](std::vector<Index> faces, std::vector<Index> gates) {
        const HalfedgeMesh::Layout layout{faces, gates, nullptr};
        return !HalfedgeMesh::build(integer_positions(mesh), mesh.face_offsets, mesh.face_indices,
                                    {}, twins, &layout)
                    .ok();
    };
    const std::vector<Index> faces(order.faces.begin(), order.faces.end());
    const std::vector<Index> gates(order.gates.begin(), order.gates.end());
    EXPECT_FALSE(refused(faces, gates));
    EXPECT_TRUE(refused({faces.begin(), faces.end() - 1}, {gates.begin(), gates.end() - 1}));
    std::vector<Index> twice = faces, twice_gates = gates;
    twice.back() = twice.front();  // one face listed twice, another missing
    twice_gates.back() = twice_gates.front();
    EXPECT_TRUE(refused(twice, twice_gates));
    std::vector<Index> wrong_gate = gates;
    std::swap(wrong_gate[0], wrong_gate[1]);  // gates of other faces
    EXPECT_TRUE(refused(faces, wrong_gate));
    const HalfedgeMesh::Layout no_twins{faces, gates, nullptr};
    EXPECT_FALSE(HalfedgeMesh::build(integer_positions(mesh), mesh.face_offsets, mesh.face_indices,
                                     {}, {}, &no_twins)
                     .ok());
}

}  // namespace
}  // namespace pmc::codec
