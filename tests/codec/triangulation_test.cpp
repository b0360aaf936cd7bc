// Polygons as triangles (triangulate.hpp): every triangulation covers its polygon exactly once
// with its own orientation; the surface rule splits a folded polygon along its crease when it
// knows the faces beside it, gives a valid triangulation of a planar concave polygon, and does
// not depend on which corner the polygon's cycle starts at.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "pmc/codec/triangulate.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

Vec3d cross(const Vec3d& u, const Vec3d& w) {
    return {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
}
Vec3d minus(const Vec3d& a, const Vec3d& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const Vec3d& a, const Vec3d& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Twice the vector area of a closed polygon (the sum of its triangles' cross products, for any
// triangulation that keeps its orientation).
Vec3d vector_area(const std::vector<Vec3d>& p, const std::vector<std::uint32_t>& corners) {
    Vec3d n{0, 0, 0};
    for (std::size_t i = 0; i < corners.size(); ++i) {
        const Vec3d c = cross(p[corners[i]], p[corners[(i + 1) % corners.size()]]);
        for (int k = 0; k < 3; ++k)
            n[k] += c[k];
    }
    return n;
}

// Each triangle as its corners rotated to start at the smallest index, so sets compare.
std::set<std::array<std::uint32_t, 3>> triangle_set(const std::vector<std::uint32_t>& t) {
    std::set<std::array<std::uint32_t, 3>> out;
    for (std::size_t i = 0; i < t.size(); i += 3) {
        std::array<std::uint32_t, 3> tri{t[i], t[i + 1], t[i + 2]};
        std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
        out.insert(tri);
    }
    return out;
}

// Every polygon edge in exactly one triangle, in the polygon's direction; every diagonal in
// exactly two, once each way.
void expect_cover_of_the_edges(const std::vector<std::uint32_t>& corners,
                               const std::vector<std::uint32_t>& triangles) {
    ASSERT_EQ(triangles.size(), 3 * (corners.size() - 2));
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (std::size_t i = 0; i < triangles.size(); i += 3) {
        for (int k = 0; k < 3; ++k)
            ++directed[{triangles[i + k], triangles[i + (k + 1) % 3]}];
    }
    for (std::size_t i = 0; i < corners.size(); ++i) {
        const std::uint32_t a = corners[i], b = corners[(i + 1) % corners.size()];
        EXPECT_EQ(directed[std::make_pair(a, b)], 1);
        EXPECT_EQ(directed[std::make_pair(b, a)], 0);
        directed.erase(std::make_pair(a, b));
        directed.erase(std::make_pair(b, a));
    }
    for (const auto& [edge, count] : directed) {
        EXPECT_EQ(count, 1);
        EXPECT_EQ(directed.count({edge.second, edge.first}), 1u);
    }
}

void expect_exact_cover(const std::vector<Vec3d>& p, const std::vector<std::uint32_t>& corners,
                        const std::vector<std::uint32_t>& triangles) {
    expect_cover_of_the_edges(corners, triangles);
    Vec3d sum{0, 0, 0};
    for (std::size_t i = 0; i < triangles.size(); i += 3) {
        const Vec3d c = cross(minus(p[triangles[i + 1]], p[triangles[i]]),
                              minus(p[triangles[i + 2]], p[triangles[i]]));
        for (int k = 0; k < 3; ++k)
            sum[k] += c[k];
    }
    const Vec3d expected = vector_area(p, corners);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(sum[k], expected[k], 1e-9);
}

TEST(Triangulation, BothRulesCoverEveryPolygonOnceWithItsOrientation) {
    const Mesh mesh = io::synthetic::mixed_degree_surface(4);
    for (const Triangulation rule : {Triangulation::fan, Triangulation::surface}) {
        for (std::size_t f = 0; f < mesh.face_count(); ++f) {
            const auto face = mesh.face(f);
            const std::vector<std::uint32_t> corners(face.begin(), face.end());
            std::vector<std::uint32_t> triangles;
            triangulate_polygon(mesh.positions, corners, rule, triangles);
            expect_exact_cover(mesh.positions, corners, triangles);
        }
    }
}

// Beyond about 1e154 the squares of the coordinates overflowed, every split cost infinity or
// NaN, the programme picked no apex at all, and writing its triangles never ended (pmc encode's
// distortion measurement and pmc decode --triangulate hung on such a mesh). Huge polygons are
// now triangulated at a scale near 1; a polygon with an infinite or NaN coordinate (which no
// reader or decoder gives, but a caller may) still ends, with its first apexes.
TEST(Triangulation, SurfaceRuleEndsWhateverTheCoordinates) {
    constexpr double k_largest = std::numeric_limits<double>::max();
    for (const double scale : {1e160, 1e200, k_largest, std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::quiet_NaN()}) {
        SCOPED_TRACE(scale);
        std::vector<Vec3d> p;
        std::vector<std::uint32_t> corners;
        for (std::uint32_t i = 0; i < 7; ++i) {
            const double x = i < 4 ? double(i) : 6.0 - i, y = i < 4 ? 0.0 : 1.0;
            p.push_back({x * scale / 4, y * scale, (i % 2) * scale / 8});
            corners.push_back(i);
        }
        for (const std::size_t degree : {4u, 5u, 7u}) {
            const std::vector<std::uint32_t> polygon(corners.begin(),
                                                     corners.begin() + std::ptrdiff_t(degree));
            std::vector<std::uint32_t> triangles;
            triangulate_polygon(p, polygon, Triangulation::surface, triangles);
            expect_cover_of_the_edges(polygon, triangles);
        }
    }
}

// The costs scale with the polygon, so the triangulation does not depend on the scale: the
// same triangles at 2^-700 and 2^700, whose squares a double cannot hold, as at 1.
TEST(Triangulation, SurfaceRuleDoesNotDependOnTheScale) {
    const Mesh mesh = io::synthetic::mixed_degree_surface(6);
    std::vector<std::uint32_t> unit;
    Triangulator().run(mesh, Triangulation::surface, unit);
    for (const int exponent : {-700, -300, 300, 700}) {
        Mesh scaled = mesh;
        for (Vec3d& q : scaled.positions) {
            for (double& c : q)
                c = std::ldexp(c, exponent);
        }
        std::vector<std::uint32_t> triangles;
        Triangulator().run(scaled, Triangulation::surface, triangles);
        EXPECT_EQ(triangles, unit) << exponent;
    }
}

TEST(Triangulation, FanSplitsFromTheFirstCorner) {
    const std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0}, {2, 1, 0}, {1, 2, 0}, {0, 1, 0}};
    std::vector<std::uint32_t> triangles;
    triangulate_polygon(p, std::vector<std::uint32_t>{0, 1, 2, 3, 4}, Triangulation::fan,
                        triangles);
    EXPECT_EQ(triangles, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

// A quad folded by 90 degrees along its diagonal 0-2, as a patch left by removing a vertex of
// a box's edge: corners 0 and 2 on the crease, 1 on the floor (z = 0), 3 on the wall (y = 0).
// The faces beside it lie in those two planes. Cutting the fold's corner off (diagonal 1-3)
// bends less inside the quad, but only the crease keeps both halves in their planes.
TEST(Triangulation, SurfaceRuleSplitsAFoldAlongItsCreaseGivenTheFacesBeside) {
    const std::vector<Vec3d> p = {{0, 0, 0}, {1, -1, 0}, {2, 0, 0}, {1, 0, 1}};
    const std::vector<std::uint32_t> corners = {0, 1, 2, 3};
    const Vec3d floor{0, 0, 1}, wall{0, -1, 0};
    // Edge i runs from corner i to corner i + 1: 0-1 and 1-2 on the floor, 2-3 and 3-0 on the wall.
    const std::vector<Vec3d> outside = {floor, floor, wall, wall};
    std::vector<std::uint32_t> triangles;
    triangulate_polygon(p, corners, Triangulation::surface, triangles, outside);
    expect_exact_cover(p, corners, triangles);
    EXPECT_EQ(triangle_set(triangles),
              (std::set<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}}));
}

TEST(Triangulation, SurfaceRuleFindsAValidSplitOfAPlanarConcavePolygon) {
    // An arrow head: the fan from corner 0 would put a triangle outside the polygon.
    const std::vector<Vec3d> p = {{0, 0, 0}, {4, 2, 0}, {0, 4, 0}, {1, 2, 0}};
    for (std::uint32_t start = 0; start < 4; ++start) {
        std::vector<std::uint32_t> corners;
        for (std::uint32_t i = 0; i < 4; ++i)
            corners.push_back((start + i) % 4);
        std::vector<std::uint32_t> triangles;
        triangulate_polygon(p, corners, Triangulation::surface, triangles);
        expect_exact_cover(p, corners, triangles);
        const Vec3d polygon = vector_area(p, corners);
        for (std::size_t i = 0; i < triangles.size(); i += 3) {
            const Vec3d n = cross(minus(p[triangles[i + 1]], p[triangles[i]]),
                                  minus(p[triangles[i + 2]], p[triangles[i]]));
            EXPECT_GT(dot(n, polygon), 0) << "start " << start << ", triangle " << i / 3;
        }
    }
}

TEST(Triangulation, SurfaceRuleDoesNotDependOnTheCycleStart) {
    // A non-planar heptagon: every rotation of its cycle gives the same triangles.
    std::vector<Vec3d> p;
    for (int i = 0; i < 7; ++i) {
        const double a = 2 * 3.14159265358979 * i / 7;
        p.push_back({std::cos(a), std::sin(a), 0.3 * std::cos(3 * a) + 0.05 * i});
    }
    std::set<std::array<std::uint32_t, 3>> first;
    for (std::uint32_t start = 0; start < 7; ++start) {
        std::vector<std::uint32_t> corners;
        for (std::uint32_t i = 0; i < 7; ++i)
            corners.push_back((start + i) % 7);
        std::vector<std::uint32_t> triangles;
        triangulate_polygon(p, corners, Triangulation::surface, triangles);
        expect_exact_cover(p, corners, triangles);
        if (start == 0)
            first = triangle_set(triangles);
        else
            EXPECT_EQ(triangle_set(triangles), first) << "start " << start;
    }
}

TEST(Triangulation, MeshTriangulationKeepsPositionsAndCountsTriangles) {
    const Mesh mesh = io::synthetic::mixed_degree_surface(3);
    std::size_t expected = 0;
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
        expected += mesh.face_degree(f) - 2;
    for (const Triangulation rule : {Triangulation::fan, Triangulation::surface}) {
        const Mesh triangles = triangulate(mesh, rule);
        EXPECT_EQ(triangles.positions, mesh.positions);
        ASSERT_EQ(triangles.face_count(), expected);
        for (std::size_t t = 0; t < triangles.face_count(); ++t)
            EXPECT_EQ(triangles.face_degree(t), 3u);
    }
}

// What a restore LOD holds (format.hpp): faces of 1 and 2 vertices (no triangle), a face with
// a vertex twice, many small faces beside one quad (the quad still gets its neighbours'
// normals), lines and points (kept as they are).
TEST(Triangulation, OddFacesLinesAndPointsOfARestoredMesh) {
    Mesh mesh = io::synthetic::quad_grid(2, 1);
    for (int k = 0; k < 8; ++k)
        mesh.add_face({0, 1});
    mesh.add_face({2});
    mesh.add_face({0, 1, 0, 3});
    mesh.add_line(std::vector<std::uint32_t>{0, 4, 5});
    mesh.point_indices = {5, 2};
    for (const Triangulation rule : {Triangulation::fan, Triangulation::surface}) {
        const Mesh out = triangulate(mesh, rule);
        EXPECT_EQ(out.face_count(), 2u * 2 + 2) << "two quads and the repeated-vertex face";
        for (std::size_t t = 0; t < out.face_count(); ++t)
            EXPECT_EQ(out.face_degree(t), 3u);
        EXPECT_EQ(out.line_offsets, mesh.line_offsets);
        EXPECT_EQ(out.line_indices, mesh.line_indices);
        EXPECT_EQ(out.point_indices, mesh.point_indices);
    }
}

// A restored mesh may hold two faces that run along an edge in the same direction (oriented
// against each other, as the input had them): that edge has no face across, and the quads are
// still split, in either order (the search for a face across once read past its arrays here).
TEST(Triangulation, EdgesUsedTwiceInTheSameDirectionHaveNoFaceAcross) {
    for (const bool flipped_first : {false, true}) {
        Mesh mesh;
        mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.2}, {0, 1, 0}, {1, -1, 0.1}, {0, -1, 0}};
        if (flipped_first)
            mesh.add_face({0, 1, 4, 5});  // runs 0 -> 1 as the quad below does
        mesh.add_face({0, 1, 2, 3});
        if (!flipped_first)
            mesh.add_face({0, 1, 4, 5});
        const Mesh out = triangulate(mesh, Triangulation::surface);
        EXPECT_EQ(out.face_count(), 2u + 2) << flipped_first;
        for (std::size_t t = 0; t < out.face_count(); ++t)
            EXPECT_EQ(out.face_degree(t), 3u);
    }
}

}  // namespace
}  // namespace pmc::codec
