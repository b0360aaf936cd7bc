// Tests of the round-trip oracle itself (tests/support/mesh_compare): it must accept exactly the
// decodings the house style calls exact and reject everything else with a precise message.

#include "mesh_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pmc/io/synthetic.hpp"

namespace pmc::test {
namespace {

constexpr double k_step = 1.0 / 256;

// What a decoder would output: vertices renumbered (decoded i = original order[i]), each face
// rotated, positions moved to their nearest quantization node.
struct FakeDecoding {
    Mesh mesh;
    std::vector<std::uint32_t> order;
};

FakeDecoding fake_decoding(const Mesh& original) {
    FakeDecoding result;
    result.order.resize(original.vertex_count());
    std::iota(result.order.begin(), result.order.end(), 0u);
    std::reverse(result.order.begin(), result.order.end());
    std::vector<std::uint32_t> decoded_of(original.vertex_count());
    for (std::size_t i = 0; i < result.order.size(); ++i) {
        decoded_of[result.order[i]] = static_cast<std::uint32_t>(i);
    }
    Vec3d low = original.positions[0];
    for (const Vec3d& p : original.positions) {
        for (int axis = 0; axis < 3; ++axis)
            low[axis] = std::min(low[axis], p[axis]);
    }
    for (std::uint32_t v : result.order) {
        Vec3d p = original.positions[v];
        for (int axis = 0; axis < 3; ++axis) {
            p[axis] = low[axis] + std::floor((p[axis] - low[axis]) / k_step + 0.5) * k_step;
        }
        result.mesh.positions.push_back(p);
    }
    for (std::size_t f = original.face_count(); f-- > 0;) {
        std::vector<std::uint32_t> face;
        for (std::uint32_t v : original.face(f))
            face.push_back(decoded_of[v]);
        std::rotate(face.begin(), face.begin() + static_cast<long>(f % face.size()), face.end());
        result.mesh.add_face(face);
    }
    return result;
}

TEST(MeshCompare, AcceptsARenumberedRotatedQuantizedCopy) {
    const Mesh original = io::synthetic::mixed_degree_surface(12);
    const FakeDecoding decoded = fake_decoding(original);
    EXPECT_TRUE(same_mesh_exactly(original, decoded.mesh, decoded.order, k_step));
    EXPECT_TRUE(same_mesh_by_position(original, decoded.mesh, k_step));
    EXPECT_FALSE(same_mesh_exactly(original, original, decoded.order, k_step));
}

TEST(MeshCompare, RejectsAFaceWithTheOppositeOrientation) {
    const Mesh original = io::synthetic::quad_torus(6, 4);
    FakeDecoding decoded = fake_decoding(original);
    std::reverse(decoded.mesh.face_indices.begin() + decoded.mesh.face_offsets[2],
                 decoded.mesh.face_indices.begin() + decoded.mesh.face_offsets[3]);
    const auto result = same_mesh_exactly(original, decoded.mesh, decoded.order, k_step);
    ASSERT_FALSE(result);
    EXPECT_NE(std::string(result.message()).find("opposite orientation"), std::string::npos)
        << result.message();
}

TEST(MeshCompare, RejectsADifferentFace) {
    const Mesh original = io::synthetic::triangle_sphere(1);
    FakeDecoding decoded = fake_decoding(original);
    decoded.mesh.face_indices[4] = decoded.mesh.face_indices[4] == 7 ? 8 : 7;
    const auto result = same_mesh_exactly(original, decoded.mesh, decoded.order, k_step);
    ASSERT_FALSE(result);
    EXPECT_NE(std::string(result.message()).find("face"), std::string::npos) << result.message();
}

TEST(MeshCompare, RejectsADuplicatedFaceInPlaceOfAnother) {
    // The same faces as a set, but not as a multiset.
    Mesh original;
    original.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    original.add_face({0, 1, 2});
    original.add_face({1, 3, 2});
    Mesh decoded = original;
    decoded.face_indices = {0, 1, 2, 1, 2, 0};
    const std::vector<std::uint32_t> identity = {0, 1, 2, 3};
    EXPECT_FALSE(same_mesh_exactly(original, decoded, identity, 1.0));
}

TEST(MeshCompare, RejectsAVertexMoreThanHalfACellAway) {
    const Mesh original = io::synthetic::quad_grid(4, 4);
    Mesh moved = original;
    moved.positions[7][1] += 0.51 * k_step;
    std::vector<std::uint32_t> identity(original.vertex_count());
    std::iota(identity.begin(), identity.end(), 0u);
    const auto result = same_mesh_exactly(original, moved, identity, k_step);
    ASSERT_FALSE(result);
    const std::string message = result.message();
    EXPECT_NE(message.find("decoded vertex 7"), std::string::npos) << message;
    EXPECT_NE(message.find("axis y"), std::string::npos) << message;
    moved.positions[7][1] -= 0.02 * k_step;
    EXPECT_TRUE(same_mesh_exactly(original, moved, identity, k_step));
}

TEST(MeshCompare, RejectsAnOrderThatIsNoPermutation) {
    const Mesh original = io::synthetic::tetrahedron();
    const std::vector<std::uint32_t> repeated = {0, 1, 1, 3};
    const auto result = same_mesh_exactly(original, original, repeated, 1.0);
    ASSERT_FALSE(result);
    EXPECT_NE(std::string(result.message()).find("not a permutation"), std::string::npos);
    const std::vector<std::uint32_t> short_order = {0, 1, 2};
    EXPECT_FALSE(same_mesh_exactly(original, original, short_order, 1.0));
    const std::vector<std::uint32_t> out_of_range = {0, 1, 2, 4};
    EXPECT_FALSE(same_mesh_exactly(original, original, out_of_range, 1.0));
}

TEST(MeshCompare, RejectsDifferentCounts) {
    const Mesh original = io::synthetic::tetrahedron();
    const Mesh more = io::synthetic::with_unused_vertices(original, 1);
    const std::vector<std::uint32_t> order = {0, 1, 2, 3, 4};
    const auto result = same_mesh_exactly(original, more, order, 1.0);
    ASSERT_FALSE(result);
    EXPECT_NE(std::string(result.message()).find("vertex counts differ"), std::string::npos);
    EXPECT_FALSE(same_mesh_by_position(original, more, 1.0));
}

TEST(MeshCompare, ByPositionSaysWhenCellsCollide) {
    const Mesh original = io::synthetic::quad_grid(8, 8);
    const auto result = same_mesh_by_position(original, original, 0.5);
    ASSERT_FALSE(result);
    EXPECT_NE(std::string(result.message()).find("share quantization cell"), std::string::npos)
        << result.message();
}

TEST(MeshCompare, ByPositionHandlesTheTopNodeOfTheGrid) {
    // The maximum coordinate is the grid's last node; a decoding a rounding below or above it
    // must match it, and a decoding a node away must not.
    Mesh original;
    original.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    original.add_face({0, 1, 2});
    const double step = 1.0 / 15;
    Mesh decoded = original;
    decoded.positions = {{0, 0, 0}, {15 * step, 0, 0}, {0, 1 + 1e-12, 0}};
    EXPECT_TRUE(same_mesh_by_position(original, decoded, step));
    decoded.positions[1][0] = 14 * step;
    EXPECT_FALSE(same_mesh_by_position(original, decoded, step));
}

TEST(MeshCompare, IsValidManifoldCarriesTheValidatorsMessage) {
    EXPECT_TRUE(is_valid_manifold(io::synthetic::tetrahedron()));
    Mesh flipped = io::synthetic::tetrahedron();
    std::reverse(flipped.face_indices.begin(), flipped.face_indices.begin() + 3);
    const auto result = is_valid_manifold(flipped);
    ASSERT_FALSE(result);
    const std::string message = result.message();
    EXPECT_NE(message.find("not a valid manifold"), std::string::npos) << message;
    EXPECT_NE(message.find("edge"), std::string::npos) << message;  // the validator's words
}

}  // namespace
}  // namespace pmc::test
