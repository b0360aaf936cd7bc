// The surface distance (distance.hpp, distortion.hpp, triangle_bvh.hpp) against brute force:
// the hierarchy's nearest distance is the minimum over every triangle, computed here by an
// independent formula (project onto the plane, else the nearest edge); the sampled measure is
// what the same samples give by brute force; and figures that are known exactly come out so.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "distortion.hpp"
#include "pmc/codec/distance.hpp"
#include "pmc/codec/triangulate.hpp"
#include "pmc/io/synthetic.hpp"
#include "triangle_bvh.hpp"

namespace pmc::codec {
namespace {

double dot(const Vec3d& a, const Vec3d& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3d minus(const Vec3d& a, const Vec3d& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3d cross(const Vec3d& u, const Vec3d& w) {
    return {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
}

double segment_distance(const Vec3d& p, const Vec3d& a, const Vec3d& b) {
    const Vec3d ab = minus(b, a);
    const double len = dot(ab, ab);
    const double t = len > 0 ? std::clamp(dot(minus(p, a), ab) / len, 0.0, 1.0) : 0.0;
    const Vec3d q{a[0] + t * ab[0] - p[0], a[1] + t * ab[1] - p[1], a[2] + t * ab[2] - p[2]};
    return std::sqrt(dot(q, q));
}

// The distance to a triangle another way: the foot of the perpendicular when it falls inside
// (all three edge tests agree), else the nearest of the three edges.
double brute_triangle_distance(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d n = cross(minus(b, a), minus(c, a));
    const double n2 = dot(n, n);
    if (n2 > 0) {
        const double h = dot(minus(p, a), n) / n2;
        const Vec3d foot{p[0] - h * n[0], p[1] - h * n[1], p[2] - h * n[2]};
        const bool inside = dot(cross(minus(b, a), minus(foot, a)), n) >= 0 &&
                            dot(cross(minus(c, b), minus(foot, b)), n) >= 0 &&
                            dot(cross(minus(a, c), minus(foot, c)), n) >= 0;
        if (inside)
            return std::fabs(h) * std::sqrt(n2);
    }
    return std::min(
        {segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

double brute_nearest(const Mesh& triangles, const Vec3d& p) {
    double best = INFINITY;
    for (std::size_t t = 0; t < triangles.face_count(); ++t) {
        const auto f = triangles.face(t);
        best = std::min(
            best, brute_triangle_distance(p, triangles.positions[f[0]], triangles.positions[f[1]],
                                          triangles.positions[f[2]]));
    }
    return best;
}

// A flat nx x ny grid of triangles at height z.
Mesh flat_grid(int nx, int ny, double z) {
    Mesh quads = io::synthetic::quad_grid(nx, ny);
    for (Vec3d& p : quads.positions)
        p[2] = z;
    return triangulate(quads, Triangulation::fan);
}

TEST(TriangleBvh, NearestDistanceIsTheMinimumOverEveryTriangle) {
    const Mesh sphere = triangulate(io::synthetic::bumpy_sphere(2, 7), Triangulation::fan);
    // Points inside, on and far outside the surface, and on a degenerate triangle's line.
    std::vector<Vec3d> points;
    for (int i = 0; i < 400; ++i) {
        const double t = 0.37 * i;
        const double r = 0.2 + 0.01 * (i % 300);
        points.push_back({r * std::cos(t) * std::sin(0.7 * t), r * std::sin(t) * std::sin(0.7 * t),
                          r * std::cos(0.7 * t)});
    }
    // Every leaf size, down to one triangle and up to the whole mesh in one leaf.
    for (const std::uint32_t leaf : {1u, 4u, 16u, 5000u}) {
        TriangleBvh bvh;
        bvh.build(sphere.positions, sphere.face_indices, leaf);
        std::uint32_t hint = 0;
        for (const Vec3d& p : points) {
            const double expected = brute_nearest(sphere, p);
            EXPECT_NEAR(std::sqrt(bvh.nearest_squared(p)), expected, 1e-12 * (1 + expected))
                << "leaves of " << leaf;
            EXPECT_NEAR(std::sqrt(bvh.nearest_squared(p, hint)), expected, 1e-12 * (1 + expected))
                << "leaves of " << leaf << ", from a hint";
        }
    }
}

// The hierarchy keeps its boxes as floats around its own centre: a small object far from the
// origin, and coordinates beyond the float range or below its normal numbers, must still get
// the exact minimum (the boxes are rounded outwards, never inwards).
TEST(TriangleBvh, NearestDistanceHoldsAtAnyOffsetAndScale) {
    const Mesh sphere = triangulate(io::synthetic::bumpy_sphere(2, 5), Triangulation::fan);
    struct Frame {
        double scale;
        Vec3d offset;
    };
    for (const Frame& frame : {Frame{1e-3, {1e7, -3e6, 5e5}}, Frame{1e45, {0, 0, 0}},
                               Frame{1e-45, {0, 0, 0}}, Frame{1e-41, {3e-41, 0, 0}}}) {
        Mesh moved = sphere;
        for (Vec3d& p : moved.positions) {
            for (int k = 0; k < 3; ++k)
                p[k] = p[k] * frame.scale + frame.offset[k];
        }
        TriangleBvh bvh;
        bvh.build(moved.positions, moved.face_indices);
        for (int i = 0; i < 200; ++i) {
            const double t = 0.37 * i, r = 0.3 + 0.008 * i;
            Vec3d p{r * std::cos(t) * std::sin(0.7 * t), r * std::sin(t) * std::sin(0.7 * t),
                    r * std::cos(0.7 * t)};
            for (int k = 0; k < 3; ++k)
                p[k] = p[k] * frame.scale + frame.offset[k];
            // Both formulas round at the coordinates' magnitude, not the distance's.
            const double magnitude = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
            const double expected = brute_nearest(moved, p);
            EXPECT_NEAR(std::sqrt(bvh.nearest_squared(p)), expected,
                        1e-9 * expected + 1e-13 * magnitude)
                << "scale " << frame.scale << ", point " << i;
        }
    }
}

TEST(TriangleBvh, HandlesDegenerateTriangles) {
    // A sliver whose corners are collinear: its distance is that of the segment.
    const std::vector<Vec3d> points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    const std::vector<std::uint32_t> triangle = {0, 1, 2};
    TriangleBvh bvh;
    bvh.build(points, triangle);
    EXPECT_NEAR(std::sqrt(bvh.nearest_squared({1, 1, 0})), 1.0, 1e-15);
    EXPECT_NEAR(std::sqrt(bvh.nearest_squared({3, 0, 0})), 1.0, 1e-15);
    TriangleBvh empty;
    empty.build(points, {});
    EXPECT_TRUE(std::isinf(empty.nearest_squared({0, 0, 0})));
}

TEST(SurfaceDistance, MeterAgreesWithBruteForceOnTheSameSamples) {
    const Mesh reference = triangulate(io::synthetic::bumpy_sphere(2, 3), Triangulation::fan);
    Mesh other = triangulate(io::synthetic::triangle_sphere(1), Triangulation::fan);
    for (Vec3d& p : other.positions) {
        for (double& c : p)
            c *= 1.05;
    }
    const std::uint32_t samples = 3000;
    DistortionMeter meter(reference.positions, reference.face_indices, samples);
    const SurfaceDistance measured = meter.measure(other.positions, other.face_indices);

    // By hand: the same samples (sample_surface), each distance by brute force, every vertex
    // counted for the maximum, the larger figure of the two directions, over the diagonal.
    auto one_sided = [&](const Mesh& from, const Mesh& to, double& rms, double& max) {
        std::vector<Vec3d> area_samples;
        sample_surface(from.positions, from.face_indices, samples, area_samples);
        double sum = 0;
        max = 0;
        for (const Vec3d& p : area_samples) {
            const double d = brute_nearest(to, p);
            sum += d * d;
            max = std::max(max, d);
        }
        for (const Vec3d& p : from.positions)  // fewer vertices than samples: all are used
            max = std::max(max, brute_nearest(to, p));
        rms = std::sqrt(sum / static_cast<double>(area_samples.size()));
    };
    double rms_ab, max_ab, rms_ba, max_ba;
    one_sided(reference, other, rms_ab, max_ab);
    one_sided(other, reference, rms_ba, max_ba);
    Vec3d lo = reference.positions[0], hi = lo;
    for (const Vec3d& p : reference.positions) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    }
    const double diagonal = std::sqrt(dot(minus(hi, lo), minus(hi, lo)));
    EXPECT_NEAR(measured.rms, std::max(rms_ab, rms_ba) / diagonal, 1e-12);
    EXPECT_NEAR(measured.hausdorff, std::max(max_ab, max_ba) / diagonal, 1e-12);
    EXPECT_GT(measured.rms, 0.005);  // the spheres really are apart
}

// The encoder queues every LOD and measures their distances back to the reference together;
// each figure must be the one that surface gets measured alone, bit for bit.
TEST(SurfaceDistance, QueuedSurfacesGetTheFiguresTheyGetAlone) {
    const Mesh reference = triangulate(io::synthetic::bumpy_sphere(2, 3), Triangulation::fan);
    std::vector<Mesh> others = {
        triangulate(io::synthetic::triangle_sphere(1), Triangulation::fan),
        triangulate(io::synthetic::bumpy_sphere(2, 9), Triangulation::fan),
        Mesh{},  // no triangles: infinitely far
        triangulate(io::synthetic::mixed_degree_surface(6), Triangulation::fan),
    };
    for (Vec3d& p : others[0].positions) {
        for (double& c : p)
            c *= 1.05;
    }
    DistortionMeter queued(reference.positions, reference.face_indices, 500);
    for (const Mesh& other : others)
        queued.add(other.positions, other.face_indices);
    const std::vector<SurfaceDistance> together = queued.results();
    ASSERT_EQ(together.size(), others.size());
    for (std::size_t i = 0; i < others.size(); ++i) {
        DistortionMeter alone(reference.positions, reference.face_indices, 500);
        const SurfaceDistance d = alone.measure(others[i].positions, others[i].face_indices);
        EXPECT_EQ(together[i].rms, d.rms) << "surface " << i;
        EXPECT_EQ(together[i].hausdorff, d.hausdorff) << "surface " << i;
    }
    EXPECT_TRUE(std::isinf(together[2].rms));
    EXPECT_GT(together[1].rms, 0);
    // The queue starts afresh after results().
    queued.add(others[3].positions, others[3].face_indices);
    const std::vector<SurfaceDistance> again = queued.results();
    ASSERT_EQ(again.size(), 1u);
    EXPECT_EQ(again[0].rms, together[3].rms);
}

TEST(SurfaceDistance, ParallelPlanesAreTheirGapApart) {
    const Mesh low = flat_grid(8, 8, 0.0);
    const Mesh high = flat_grid(8, 8, 0.25);
    const SurfaceDistance d = surface_distance(low, high, {20000, Triangulation::surface});
    const double diagonal = std::sqrt(2.0);  // the low grid's box: 1 x 1 x 0
    EXPECT_NEAR(d.rms, 0.25 / diagonal, 1e-12);
    EXPECT_NEAR(d.hausdorff, 0.25 / diagonal, 1e-12);
}

TEST(SurfaceDistance, AMeshIsNoDistanceFromItself) {
    const Mesh mesh = io::synthetic::mixed_degree_surface(4);
    const SurfaceDistance d = surface_distance(mesh, mesh);
    EXPECT_LT(d.rms, 1e-12);
    EXPECT_LT(d.hausdorff, 1e-12);
}

TEST(SurfaceDistance, DegenerateInputsHaveDefinedAnswers) {
    const Mesh mesh = io::synthetic::tetrahedron();
    Mesh no_faces;
    no_faces.positions = mesh.positions;
    const SurfaceDistance none = surface_distance(no_faces, mesh);  // no reference surface
    EXPECT_EQ(none.rms, 0);
    EXPECT_EQ(none.hausdorff, 0);
    const SurfaceDistance missing = surface_distance(mesh, no_faces);
    EXPECT_TRUE(std::isinf(missing.rms));
    EXPECT_TRUE(std::isinf(missing.hausdorff));
}

}  // namespace
}  // namespace pmc::codec
