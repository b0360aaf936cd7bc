// The encoder builds its halfedge mesh from the validator's corner pairing
// (corner_twins.hpp). That must give exactly the mesh build() makes by pairing the corners
// itself, on every family (boundaries, several components, any degree), and the validator
// must refuse what validate_mesh refuses, with the same message.

#include <gtest/gtest.h>

#include <vector>

#include "corner_twins.hpp"
#include "halfedge_fixture.hpp"
#include "halfedge_mesh.hpp"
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

}  // namespace
}  // namespace pmc::codec
