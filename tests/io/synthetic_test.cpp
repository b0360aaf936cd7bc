#include "pmc/io/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "mesh_compare.hpp"
#include "pmc/codec/validate.hpp"

namespace pmc::io::synthetic {
namespace {

ManifoldReport report_of(const Mesh& mesh) {
    ManifoldReport report;
    const Status status = validate_mesh(mesh, "synthetic", &report);
    EXPECT_TRUE(status.ok()) << status.error().message;
    return report;
}

std::set<std::size_t> degrees(const Mesh& mesh) {
    std::set<std::size_t> result;
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
        result.insert(mesh.face_degree(f));
    return result;
}

std::size_t max_degree(const Mesh& mesh) {
    return *degrees(mesh).rbegin();
}

// Undirected edges, each once.
std::set<std::pair<std::uint32_t, std::uint32_t>> edges(const Mesh& mesh) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> result;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        for (std::size_t k = 0; k < face.size(); ++k) {
            result.insert(std::minmax(face[k], face[(k + 1) % face.size()]));
        }
    }
    return result;
}

// The number of edges at each vertex.
std::vector<std::size_t> valences(const Mesh& mesh) {
    std::vector<std::size_t> valence(mesh.vertex_count(), 0);
    for (const auto& [a, b] : edges(mesh)) {
        ++valence[a];
        ++valence[b];
    }
    return valence;
}

// V - E + F over the vertices faces use.
long long euler_characteristic(const Mesh& mesh) {
    const std::set<std::uint32_t> used(mesh.face_indices.begin(), mesh.face_indices.end());
    return static_cast<long long>(used.size()) - static_cast<long long>(edges(mesh).size()) +
           static_cast<long long>(mesh.face_count());
}

// The volume enclosed by a closed mesh, positive when its faces point outward (each face
// fanned into triangles from its first vertex; the divergence theorem).
double signed_volume(const Mesh& mesh) {
    double volume = 0;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.face(f);
        const Vec3d& a = mesh.positions[face[0]];
        for (std::size_t k = 1; k + 1 < face.size(); ++k) {
            const Vec3d& b = mesh.positions[face[k]];
            const Vec3d& c = mesh.positions[face[k + 1]];
            volume += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                      a[2] * (b[0] * c[1] - b[1] * c[0]);
        }
    }
    return volume / 6;
}

bool same_bits(const Mesh& a, const Mesh& b) {
    return a.positions == b.positions && a.face_offsets == b.face_offsets &&
           a.face_indices == b.face_indices;
}

TEST(SyntheticFamilies, EveryFamilyAndSampleIsAValidManifold) {
    const std::vector<NamedMesh> families = test_families();
    const std::vector<NamedMesh> samples = sample_meshes();
    for (const auto* list : {&families, &samples}) {
        for (const NamedMesh& family : *list) {
            SCOPED_TRACE(family.name);
            EXPECT_TRUE(pmc::test::is_valid_manifold(family.mesh));
            EXPECT_GT(family.mesh.face_count(), 0u);
        }
    }
}

TEST(SyntheticFamilies, AreDeterministic) {
    const auto first = test_families();
    const auto second = test_families();
    ASSERT_EQ(first.size(), second.size());
    for (std::size_t k = 0; k < first.size(); ++k) {
        SCOPED_TRACE(first[k].name);
        EXPECT_EQ(first[k].name, second[k].name);
        EXPECT_TRUE(same_bits(first[k].mesh, second[k].mesh));
    }
    const auto samples = sample_meshes();
    const auto samples_again = sample_meshes();
    ASSERT_EQ(samples.size(), samples_again.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
        EXPECT_TRUE(same_bits(samples[k].mesh, samples_again[k].mesh)) << samples[k].name;
    }
}

TEST(SyntheticFamilies, TestFamiliesAreSmallAndUniquelyNamed) {
    std::set<std::string> names;
    for (const NamedMesh& family : test_families()) {
        EXPECT_TRUE(names.insert(family.name).second) << "duplicate " << family.name;
        EXPECT_LT(family.mesh.face_count(), 5000u) << family.name;
    }
    EXPECT_GE(names.size(), 13u);
}

// `pmc sample --large` exists to measure the speed target on meshes of a million faces or more.
TEST(SyntheticFamilies, LargeMeshesHaveAMillionFacesAndAreValid) {
    const std::vector<NamedMesh> large = large_meshes();
    ASSERT_EQ(large.size(), 2u);
    for (const NamedMesh& m : large) {
        SCOPED_TRACE(m.name);
        EXPECT_GE(m.mesh.face_count(), 1000000u);
        EXPECT_TRUE(pmc::test::is_valid_manifold(m.mesh));
    }
    EXPECT_EQ(large[0].mesh.face_count(), 1310720u);  // 20 * 4^8 triangles
    EXPECT_EQ(large[1].mesh.face_count(), 1048576u);  // 1024 x 1024 quads
}

TEST(SyntheticFamilies, ClosedMeshesFaceOutward) {
    for (const NamedMesh& family : test_families()) {
        SCOPED_TRACE(family.name);
        if (report_of(family.mesh).boundary_edges == 0) {
            EXPECT_GT(signed_volume(family.mesh), 0);
        }
    }
    for (const Mesh& mesh : {tetrahedron(), quad_torus(8, 6), large_polygon_prism(6),
                             triangle_sphere(1), high_valence_fan(50), mixed_degree_surface(12)}) {
        EXPECT_GT(signed_volume(mesh), 0);
    }
}

TEST(SyntheticFamilies, QuadGridIsAnOpenDiskOfQuads) {
    const Mesh grid = quad_grid(7, 5);
    EXPECT_EQ(grid.vertex_count(), 8u * 6u);
    EXPECT_EQ(grid.face_count(), 35u);
    EXPECT_EQ(degrees(grid), std::set<std::size_t>{4});
    const ManifoldReport report = report_of(grid);
    EXPECT_EQ(report.boundary_loops, 1u);
    EXPECT_EQ(report.boundary_edges, 2u * (7 + 5));
    EXPECT_EQ(euler_characteristic(grid), 1);
}

TEST(SyntheticFamilies, QuadTorusIsAClosedGenusOneSurface) {
    const Mesh torus = quad_torus(16, 8);
    EXPECT_EQ(torus.vertex_count(), 128u);
    EXPECT_EQ(torus.face_count(), 128u);
    EXPECT_EQ(degrees(torus), std::set<std::size_t>{4});
    EXPECT_EQ(report_of(torus).boundary_edges, 0u);
    EXPECT_EQ(euler_characteristic(torus), 0);
}

TEST(SyntheticFamilies, TriangleSphereIsAWeldedSubdividedIcosahedron) {
    for (int s = 0; s <= 3; ++s) {
        SCOPED_TRACE(s);
        const Mesh sphere = triangle_sphere(s);
        const std::size_t power = std::size_t{1} << (2 * s);
        EXPECT_EQ(sphere.vertex_count(), 10 * power + 2);
        EXPECT_EQ(sphere.face_count(), 20 * power);
        EXPECT_EQ(degrees(sphere), std::set<std::size_t>{3});
        EXPECT_EQ(report_of(sphere).boundary_edges, 0u);
        EXPECT_EQ(euler_characteristic(sphere), 2);
        for (const Vec3d& p : sphere.positions) {
            EXPECT_NEAR(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]), 1.0, 1e-15);
        }
    }
}

TEST(SyntheticFamilies, HexagonPatchIsAnOpenDiskOfHexagons) {
    for (int rings : {0, 1, 5}) {
        SCOPED_TRACE(rings);
        const Mesh patch = hexagon_patch(rings);
        EXPECT_EQ(patch.face_count(), static_cast<std::size_t>(3 * rings * (rings + 1) + 1));
        EXPECT_EQ(degrees(patch), std::set<std::size_t>{6});
        EXPECT_EQ(report_of(patch).boundary_loops, 1u);
        EXPECT_EQ(euler_characteristic(patch), 1);
    }
}

TEST(SyntheticFamilies, MixedDegreeSurfaceHasEveryDegreeFrom3To8) {
    for (int n : {12, 30}) {
        SCOPED_TRACE(n);
        const Mesh mesh = mixed_degree_surface(n);
        EXPECT_EQ(degrees(mesh), (std::set<std::size_t>{3, 4, 5, 6, 7, 8}));
        EXPECT_EQ(report_of(mesh).boundary_edges, 0u);
        const auto valence = valences(mesh);
        EXPECT_GE(*std::min_element(valence.begin(), valence.end()), 3u);
        EXPECT_EQ(euler_characteristic(mesh), 0);
    }
}

TEST(SyntheticFamilies, HighValenceFanHasOneVertexOfThatValence) {
    for (int valence : {3, 50, 64, 257}) {
        SCOPED_TRACE(valence);
        const Mesh fan = high_valence_fan(valence);
        const ManifoldReport report = report_of(fan);
        EXPECT_EQ(report.boundary_edges, 0u);
        EXPECT_EQ(report.components, 1u);
        EXPECT_EQ(euler_characteristic(fan), 2);
        auto valence_of = valences(fan);
        std::sort(valence_of.rbegin(), valence_of.rend());
        EXPECT_EQ(valence_of[0], static_cast<std::size_t>(valence));
        if (valence > 8) {
            EXPECT_LE(valence_of[1], 6u);
        }
    }
}

TEST(SyntheticFamilies, LargePolygonPrismHasTwoBigFaces) {
    for (int sides : {3, 24, 100}) {
        SCOPED_TRACE(sides);
        const Mesh prism = large_polygon_prism(sides);
        EXPECT_EQ(prism.face_count(), static_cast<std::size_t>(sides + 2));
        EXPECT_EQ(max_degree(prism), static_cast<std::size_t>(std::max(sides, 4)));
        EXPECT_EQ(report_of(prism).boundary_edges, 0u);
        EXPECT_EQ(euler_characteristic(prism), 2);
    }
}

TEST(SyntheticFamilies, GridWithHolesHasOneBoundaryPerHole) {
    for (const auto& [n, holes] : {std::pair{10, 1}, std::pair{20, 4}, std::pair{33, 9},
                                   std::pair{48, 9}, std::pair{12, 0}}) {
        SCOPED_TRACE(std::to_string(n) + " x " + std::to_string(holes));
        const Mesh grid = grid_with_holes(n, holes);
        const ManifoldReport report = report_of(grid);
        EXPECT_EQ(report.boundary_loops, static_cast<std::uint64_t>(holes) + 1);
        EXPECT_EQ(report.components, 1u);
        EXPECT_EQ(report.unused_vertices, 0u);
        EXPECT_EQ(euler_characteristic(grid), 1 - holes);
    }
}

TEST(SyntheticFamilies, SeveralComponentsAreClosedAndDisjoint) {
    const ManifoldReport report = report_of(several_components());
    EXPECT_EQ(report.components, 4u);
    EXPECT_EQ(report.boundary_edges, 0u);
    EXPECT_EQ(report.unused_vertices, 0u);
}

TEST(SyntheticFamilies, WithUnusedVerticesAppendsVerticesInsideTheBox) {
    const Mesh sphere = triangle_sphere(1);
    const Mesh mesh = with_unused_vertices(sphere, 5);
    EXPECT_EQ(mesh.vertex_count(), sphere.vertex_count() + 5);
    EXPECT_EQ(mesh.face_indices, sphere.face_indices);
    EXPECT_EQ(report_of(mesh).unused_vertices, 5u);
    for (std::size_t v = sphere.vertex_count(); v < mesh.vertex_count(); ++v) {
        for (double coordinate : mesh.positions[v]) {
            EXPECT_LE(std::abs(coordinate), 1.0);
        }
    }
}

TEST(SyntheticFamilies, TestFamiliesCoverEveryProperty) {
    std::size_t most_degree = 0;
    std::size_t most_valence = 0;
    std::uint64_t most_components = 0;
    std::uint64_t most_boundaries = 0;
    std::uint64_t unused = 0;
    bool single_face = false;
    for (const NamedMesh& family : test_families()) {
        const ManifoldReport report = report_of(family.mesh);
        most_degree = std::max(most_degree, max_degree(family.mesh));
        const auto valence = valences(family.mesh);
        most_valence = std::max(most_valence, *std::max_element(valence.begin(), valence.end()));
        most_components = std::max(most_components, report.components);
        most_boundaries = std::max(most_boundaries, report.boundary_loops);
        unused += report.unused_vertices;
        single_face = single_face || family.mesh.face_count() == 1;
    }
    EXPECT_GE(most_degree, 20u);
    EXPECT_GE(most_valence, 50u);
    EXPECT_GE(most_components, 3u);
    EXPECT_GE(most_boundaries, 4u);
    EXPECT_GT(unused, 0u);
    EXPECT_TRUE(single_face);
}

TEST(SyntheticFamilies, TinyMeshes) {
    const Mesh tetra = tetrahedron();
    EXPECT_EQ(tetra.vertex_count(), 4u);
    EXPECT_EQ(tetra.face_count(), 4u);
    EXPECT_EQ(report_of(tetra).boundary_edges, 0u);
    for (int sides : {3, 4, 25}) {
        const Mesh polygon = single_polygon(sides);
        EXPECT_EQ(polygon.face_count(), 1u);
        EXPECT_EQ(report_of(polygon).boundary_edges, static_cast<std::uint64_t>(sides));
    }
}

TEST(SyntheticFamilies, PolygonCornersAreOnTheUnitCircle) {
    // The families use their own series for cos and sin (portable bits); check them against
    // the C library's.
    const Mesh polygon = single_polygon(360);
    for (std::size_t k = 0; k < polygon.vertex_count(); ++k) {
        const double angle = 2 * 3.14159265358979323846 * static_cast<double>(k) / 360;
        EXPECT_NEAR(polygon.positions[k][0], std::cos(angle), 1e-15) << k;
        EXPECT_NEAR(polygon.positions[k][1], std::sin(angle), 1e-15) << k;
    }
    const Mesh square = single_polygon(4);
    EXPECT_EQ(square.positions[1], (Vec3d{0, 1, 0}));
    EXPECT_EQ(square.positions[2], (Vec3d{-1, 0, 0}));
}

TEST(SyntheticFamilies, BumpySphereNoiseDependsOnTheSeedOnly) {
    const Mesh a = bumpy_sphere(2, 1);
    EXPECT_TRUE(same_bits(a, bumpy_sphere(2, 1)));
    EXPECT_NE(a.positions, bumpy_sphere(2, 2).positions);
    EXPECT_EQ(a.face_indices, triangle_sphere(2).face_indices);
    for (const Vec3d& p : a.positions) {
        const double radius = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        EXPECT_GE(radius, 0.92 - 1e-12);
        EXPECT_LE(radius, 1.08 + 1e-12);
    }
}

TEST(SyntheticFamilies, SampleMeshesAreVaried) {
    const auto samples = sample_meshes();
    EXPECT_GE(samples.size(), 4u);
    EXPECT_LE(samples.size(), 6u);
    bool quads = false;
    bool triangles = false;
    bool mixed = false;
    bool holes = false;
    for (const NamedMesh& sample : samples) {
        const auto d = degrees(sample.mesh);
        quads = quads || d == std::set<std::size_t>{4};
        triangles = triangles || d == std::set<std::size_t>{3};
        mixed = mixed || d.size() >= 4;
        holes = holes || report_of(sample.mesh).boundary_loops > 1;
    }
    EXPECT_TRUE(quads);
    EXPECT_TRUE(triangles);
    EXPECT_TRUE(mixed);
    EXPECT_TRUE(holes);
}

}  // namespace
}  // namespace pmc::io::synthetic
