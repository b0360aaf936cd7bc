// The manifold validator: valid meshes (closed, open, several components, unused vertices)
// with their statistics, and every rejection with the message naming the first offender.

#include "pmc/codec/validate.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace pmc {
namespace {

Mesh with_positions(std::size_t vertices) {
    Mesh mesh;
    for (std::size_t v = 0; v < vertices; ++v) {
        mesh.positions.push_back({static_cast<double>(v), static_cast<double>(v * v % 7), 0.5});
    }
    return mesh;
}

Mesh tetrahedron() {
    Mesh mesh = with_positions(4);
    mesh.add_face({0, 2, 1});
    mesh.add_face({0, 1, 3});
    mesh.add_face({1, 2, 3});
    mesh.add_face({2, 0, 3});
    return mesh;
}

// A cube of quads (vertices 0..7 from `base`), outward oriented.
void add_cube(Mesh& mesh, std::uint32_t base) {
    const std::uint32_t b = base;
    mesh.add_face({b + 0, b + 3, b + 2, b + 1});
    mesh.add_face({b + 4, b + 5, b + 6, b + 7});
    mesh.add_face({b + 0, b + 1, b + 5, b + 4});
    mesh.add_face({b + 1, b + 2, b + 6, b + 5});
    mesh.add_face({b + 2, b + 3, b + 7, b + 6});
    mesh.add_face({b + 3, b + 0, b + 4, b + 7});
}

// An open n x n grid of quads.
Mesh quad_grid(std::uint32_t n) {
    Mesh mesh = with_positions((n + 1) * (n + 1));
    for (std::uint32_t j = 0; j < n; ++j) {
        for (std::uint32_t i = 0; i < n; ++i) {
            const std::uint32_t a = j * (n + 1) + i;
            mesh.add_face({a, a + 1, a + n + 2, a + n + 1});
        }
    }
    return mesh;
}

::testing::AssertionResult refused(const Status& status, ErrorCode code,
                                   std::initializer_list<std::string> parts) {
    if (status.ok())
        return ::testing::AssertionFailure() << "accepted";
    if (status.error().code != code) {
        return ::testing::AssertionFailure()
               << "code " << error_code_name(status.error().code) << ": " << status.error().message;
    }
    for (const std::string& part : parts) {
        if (status.error().message.find(part) == std::string::npos) {
            return ::testing::AssertionFailure()
                   << "message lacks \"" << part << "\": " << status.error().message;
        }
    }
    return ::testing::AssertionSuccess();
}

TEST(Validate, ClosedMeshIsValid) {
    ManifoldReport report;
    const Status status = validate_mesh(tetrahedron(), "tet", &report);
    ASSERT_TRUE(status.ok()) << status.error().message;
    EXPECT_EQ(report.boundary_edges, 0u);
    EXPECT_EQ(report.boundary_loops, 0u);
    EXPECT_EQ(report.components, 1u);
    EXPECT_EQ(report.unused_vertices, 0u);
}

TEST(Validate, OpenMeshHasItsBoundaryCounted) {
    ManifoldReport report;
    const Status status = validate_mesh(quad_grid(3), "grid", &report);
    ASSERT_TRUE(status.ok()) << status.error().message;
    EXPECT_EQ(report.boundary_edges, 12u);
    EXPECT_EQ(report.boundary_loops, 1u);
    EXPECT_EQ(report.components, 1u);
}

TEST(Validate, GridWithAHoleHasTwoBoundaryLoops) {
    Mesh mesh = quad_grid(3);
    // Remove the middle quad (face 4 of 9).
    Mesh holed = with_positions(mesh.vertex_count());
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        if (f != 4)
            holed.add_face(mesh.face(f));
    }
    ManifoldReport report;
    ASSERT_TRUE(validate_mesh(holed, "", &report).ok());
    EXPECT_EQ(report.boundary_loops, 2u);
    EXPECT_EQ(report.boundary_edges, 16u);
}

TEST(Validate, SeveralComponentsAndUnusedVerticesAreValid) {
    Mesh mesh = with_positions(16 + 3);
    add_cube(mesh, 0);
    add_cube(mesh, 8);
    mesh.add_face({16, 17, 18});  // a lone triangle, open
    Mesh with_unused = mesh;
    with_unused.positions.push_back({9, 9, 9});
    with_unused.positions.push_back({8, 8, 8});
    ManifoldReport report;
    const Status status = validate_mesh(with_unused, "", &report);
    ASSERT_TRUE(status.ok()) << status.error().message;
    EXPECT_EQ(report.components, 3u);
    EXPECT_EQ(report.unused_vertices, 2u);
    EXPECT_EQ(report.boundary_edges, 3u);
    EXPECT_EQ(report.boundary_loops, 1u);
}

TEST(Validate, EmptyMeshIsValid) {
    ManifoldReport report;
    EXPECT_TRUE(validate_mesh(Mesh{}, "", &report).ok());
    EXPECT_EQ(report.components, 0u);
}

TEST(Validate, EdgeInThreeFacesIsNonManifold) {
    // Three triangles share edge (0, 1); a second such edge (0, 2) counts as "1 more".
    Mesh mesh = with_positions(6);
    mesh.add_face({0, 1, 2});
    mesh.add_face({1, 0, 3});
    mesh.add_face({0, 1, 4});
    mesh.add_face({2, 0, 5});
    mesh.add_face({0, 2, 4});
    ManifoldReport report;
    EXPECT_TRUE(refused(validate_mesh(mesh, "fin.obj", &report), ErrorCode::non_manifold,
                        {"fin.obj: ", "edge (0, 1) is used by 3 faces", "1 more non-manifold"}));
    EXPECT_EQ(report.nonmanifold_edges, 2u);
}

TEST(Validate, MisorientedEdgeNamesBothFaces) {
    Mesh mesh = with_positions(4);
    mesh.add_face({0, 1, 2});
    mesh.add_face({0, 1, 3});  // uses 0 -> 1 again: flipped
    EXPECT_TRUE(refused(validate_mesh(mesh, "flip.off"), ErrorCode::non_manifold,
                        {"flip.off: ", "edge (0, 1)", "same direction", "faces 0 and 1"}));
}

TEST(Validate, FlippedFaceInAClosedMeshIsMisoriented) {
    Mesh mesh = tetrahedron();
    std::swap(mesh.face_indices[1], mesh.face_indices[2]);  // flip face 0
    ManifoldReport report;
    EXPECT_TRUE(refused(validate_mesh(mesh, "", &report), ErrorCode::non_manifold,
                        {"edge (0, 1)", "2 more misoriented edges"}));
    EXPECT_EQ(report.misoriented_edges, 3u);
}

TEST(Validate, BowTieVertexIsNonManifold) {
    // Two triangles meeting only at vertex 2.
    Mesh mesh = with_positions(5);
    mesh.add_face({0, 1, 2});
    mesh.add_face({2, 3, 4});
    ManifoldReport report;
    EXPECT_TRUE(refused(validate_mesh(mesh, "bowtie.ply", &report), ErrorCode::non_manifold,
                        {"bowtie.ply: ", "vertex 2", "2 separate fans"}));
    EXPECT_EQ(report.nonmanifold_vertices, 1u);
}

TEST(Validate, TwoClosedSurfacesSharingAVertexAreNonManifold) {
    // Two tetrahedra glued at vertex 0: every edge is fine, the vertex has two cycles.
    Mesh mesh = with_positions(7);
    mesh.add_face({0, 2, 1});
    mesh.add_face({0, 1, 3});
    mesh.add_face({1, 2, 3});
    mesh.add_face({2, 0, 3});
    mesh.add_face({0, 5, 4});
    mesh.add_face({0, 4, 6});
    mesh.add_face({4, 5, 6});
    mesh.add_face({5, 0, 6});
    EXPECT_TRUE(refused(validate_mesh(mesh), ErrorCode::non_manifold, {"vertex 0", "2 separate"}));
}

TEST(Validate, ElementRulesAreInvalidMesh) {
    Mesh out_of_range = tetrahedron();
    out_of_range.face_indices[4] = 9;
    out_of_range.face_indices[7] = 10;
    EXPECT_TRUE(refused(validate_mesh(out_of_range, "m"), ErrorCode::invalid_mesh,
                        {"m: ", "face 1 uses vertex 9, out of range", "1 more"}));

    Mesh small = with_positions(3);
    small.add_face({0, 1});
    EXPECT_TRUE(refused(validate_mesh(small), ErrorCode::invalid_mesh, {"face 0 has 2 vertices"}));

    Mesh repeated = with_positions(4);
    repeated.add_face({0, 1, 2, 1});
    EXPECT_TRUE(
        refused(validate_mesh(repeated), ErrorCode::invalid_mesh, {"face 0 uses vertex 1 twice"}));

    Mesh nan = tetrahedron();
    nan.positions[2][1] = std::numeric_limits<double>::quiet_NaN();
    nan.positions[3][0] = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(refused(validate_mesh(nan), ErrorCode::invalid_mesh,
                        {"vertex 2 has a NaN coordinate", "1 more"}));

    Mesh offsets = tetrahedron();
    offsets.face_offsets.back() = 5;
    EXPECT_TRUE(refused(validate_mesh(offsets), ErrorCode::invalid_mesh, {"offsets"}));
}

// A closed double cone: apex 0, rim vertices base .. base + rim - 1, second apex base + rim.
// Every vertex of valence above 16 takes the validator's large-bucket path.
void add_double_cone(Mesh& mesh, std::uint32_t base, std::uint32_t rim) {
    for (std::uint32_t i = 0; i < rim; ++i) {
        const std::uint32_t a = base + i, b = base + (i + 1) % rim;
        mesh.add_face({0, a, b});
        mesh.add_face({base + rim, b, a});
    }
}

TEST(Validate, HighValenceVerticesGetTheSameVerdicts) {
    constexpr std::uint32_t k_rim = 40;
    Mesh one = with_positions(k_rim + 2);
    add_double_cone(one, 1, k_rim);
    ManifoldReport report;
    ASSERT_TRUE(validate_mesh(one, "", &report).ok());
    EXPECT_EQ(report.boundary_edges, 0u);

    // Two cones sharing apex 0: two closed fans of 40 faces each there.
    Mesh glued = with_positions(2 * (k_rim + 1) + 1);
    add_double_cone(glued, 1, k_rim);
    add_double_cone(glued, k_rim + 2, k_rim);
    EXPECT_TRUE(refused(validate_mesh(glued, "", &report), ErrorCode::non_manifold,
                        {"vertex 0 joins 2 separate fans"}));
    EXPECT_EQ(report.nonmanifold_vertices, 1u);

    // Face 2 (0, 2, 3) flipped to (0, 3, 2): its three edges now run as in faces 0, 3 and 4.
    // The first offender is the one with the lowest corner, 2 -> 0 on face 0.
    Mesh flipped = one;
    std::swap(flipped.face_indices[7], flipped.face_indices[8]);
    EXPECT_TRUE(refused(validate_mesh(flipped, "", &report), ErrorCode::non_manifold,
                        {"edge (2, 0)", "faces 0 and 2", "2 more misoriented edges"}));
    EXPECT_EQ(report.misoriented_edges, 3u);

    // A third face on edge (0, 1) of the apex.
    Mesh three = one;
    three.add_face({1, 0, k_rim + 1});
    EXPECT_TRUE(refused(validate_mesh(three, "", &report), ErrorCode::non_manifold,
                        {"edge (0, 1) is used by 3 faces"}));
}

TEST(Validate, LargeFanAndHighDegreeFacesAreFast) {
    // A disc of 200000 triangles around one vertex, plus a 200000-gon closing it: closed.
    constexpr std::uint32_t k_rim = 200000;
    Mesh mesh = with_positions(k_rim + 1);
    std::vector<std::uint32_t> cap;
    for (std::uint32_t i = 0; i < k_rim; ++i) {
        mesh.add_face({0, 1 + i, 1 + (i + 1) % k_rim});
        cap.push_back(k_rim - i);
    }
    mesh.add_face(cap);
    ManifoldReport report;
    const Status status = validate_mesh(mesh, "", &report);
    ASSERT_TRUE(status.ok()) << status.error().message;
    EXPECT_EQ(report.boundary_edges, 0u);
    EXPECT_EQ(report.components, 1u);
}

}  // namespace
}  // namespace pmc
