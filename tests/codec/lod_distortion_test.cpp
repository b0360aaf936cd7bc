// The distortion the encoder stores for each LOD (format.hpp, distance.hpp) against an
// independent measurement: each LOD decoded from its prefix, triangulated as `pmc decode
// --triangulate` writes it, and its distance to the input computed by brute force over every
// triangle with ten times the samples. The encoder samples other points (its own mesh's
// triangle order), so the figures agree within the sampling's spread, not to the bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "distortion.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/triangulate.hpp"
#include "pmc/io/synthetic.hpp"
#include "triangle_bvh.hpp"

namespace pmc::codec {
namespace {

double brute_nearest(const Mesh& triangles, const Vec3d& p) {
    double best = INFINITY;
    for (std::size_t t = 0; t < triangles.face_count(); ++t) {
        const auto f = triangles.face(t);
        const Vec3d& a = triangles.positions[f[0]];
        const Vec3d ab{triangles.positions[f[1]][0] - a[0], triangles.positions[f[1]][1] - a[1],
                       triangles.positions[f[1]][2] - a[2]};
        const Vec3d ac{triangles.positions[f[2]][0] - a[0], triangles.positions[f[2]][1] - a[1],
                       triangles.positions[f[2]][2] - a[2]};
        best = std::min(best, point_triangle_squared(p, a, ab, ac));
    }
    return std::sqrt(best);
}

// RMS of the distances from `samples` of `from` to `to`, and their maximum with that of every
// vertex `from`'s faces use.
SurfaceDistance one_way(const Mesh& from, const Mesh& to, std::uint32_t samples) {
    std::vector<Vec3d> points;
    sample_surface(from.positions, from.face_indices, samples, points);
    double sum = 0, max = 0;
    for (const Vec3d& p : points) {
        const double d = brute_nearest(to, p);
        sum += d * d;
        max = std::max(max, d);
    }
    for (const std::uint32_t v : from.face_indices)
        max = std::max(max, brute_nearest(to, from.positions[v]));
    return {std::sqrt(sum / static_cast<double>(points.size())), max};
}

void expect_stored_distortion_matches(const Mesh& input) {
    EncodeOptions options;
    options.distortion_samples = 2000;
    auto encoded = encode(input, options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const Mesh reference = triangulate(input, Triangulation::surface);
    Vec3d lo = input.positions[0], hi = lo;
    for (const Vec3d& p : input.positions) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    }
    const double diagonal =
        std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    const StreamInfo& info = encoded->info;
    for (std::size_t k = 0; k < info.lods.size(); ++k) {
        SCOPED_TRACE("LOD " + std::to_string(k));
        ASSERT_TRUE(info.lods[k].distortion);
        const auto prefix = std::span(encoded->bytes).first(info.lods[k].byte_end);
        auto decoded = decode(prefix);
        ASSERT_TRUE(decoded.ok()) << decoded.error().message;
        const Mesh lod = triangulate(decoded->mesh, Triangulation::surface);
        const SurfaceDistance forward = one_way(reference, lod, 20000);
        const SurfaceDistance backward = one_way(lod, reference, 20000);
        const double rms = std::max(forward.rms, backward.rms) / diagonal;
        const double max = std::max(forward.hausdorff, backward.hausdorff) / diagonal;
        const SurfaceDistance& stored = *info.lods[k].distortion;
        EXPECT_NEAR(stored.rms, rms, 0.06 * rms + 1e-9);
        // A sampled maximum is a lower bound of the true one; more samples find a larger one.
        EXPECT_LE(stored.hausdorff, max * 1.02 + 1e-9);
        EXPECT_GE(stored.hausdorff, max * 0.5);
    }
}

TEST(LodDistortion, StoredFiguresMatchABruteForceMeasurementOfEachDecodedLod) {
    expect_stored_distortion_matches(io::synthetic::bumpy_sphere(2, 11));
    expect_stored_distortion_matches(io::synthetic::mixed_degree_surface(5));
}

// Relative figures do not depend on the scale. Meshes of coordinates beyond about 1e77 or
// below 1e-77 used to give 0 (squares overflowed to infinity, or vanished), whatever their
// LODs looked like; a power of two changes none of the encoder's choices, so the same mesh at
// 2^600 and 2^-600 has the same LODs, and now the same figures, bit for bit.
TEST(LodDistortion, TheFiguresDoNotDependOnTheMeshesScale) {
    for (const Mesh& input :
         {io::synthetic::bumpy_sphere(2, 5), io::synthetic::mixed_degree_surface(12)}) {
        const auto unit = encode(input, {});
        ASSERT_TRUE(unit.ok()) << unit.error().message;
        const auto& lods = unit->info.lods;
        ASSERT_GT(lods.size(), 2u);
        EXPECT_GT(lods.front().distortion->rms, 0.0);
        for (const int exponent : {600, -600}) {
            SCOPED_TRACE(exponent);
            Mesh scaled = input;
            for (Vec3d& p : scaled.positions) {
                for (double& c : p)
                    c = std::ldexp(c, exponent);
            }
            const auto encoded = encode(scaled, {});
            ASSERT_TRUE(encoded.ok()) << encoded.error().message;
            ASSERT_EQ(encoded->info.lods.size(), lods.size());
            for (std::size_t k = 0; k < lods.size(); ++k) {
                EXPECT_EQ(encoded->info.lods[k].vertices, lods[k].vertices) << k;
                EXPECT_EQ(*encoded->info.lods[k].distortion, *lods[k].distortion) << k;
            }
        }
    }
}

TEST(LodDistortion, TheFullLodIsWithinTheQuantizationOfTheInput) {
    const Mesh input = io::synthetic::bumpy_sphere(3, 2);
    for (const int bits : {8, 12}) {
        EncodeOptions options;
        options.bits = bits;
        auto encoded = encode(input, options);
        ASSERT_TRUE(encoded.ok());
        const SurfaceDistance& full = *encoded->info.lods.back().distortion;
        // Half a step on each axis; the step is the longest side over 2^bits - 1 and the
        // diagonal at least that side.
        const double bound = 0.5 * std::sqrt(3.0) / ((1u << bits) - 1);
        EXPECT_LE(full.hausdorff, bound * 1.001) << bits << " bits";
        EXPECT_LE(full.rms, full.hausdorff);
    }
}

}  // namespace
}  // namespace pmc::codec
