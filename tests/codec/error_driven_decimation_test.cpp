// The decimation's error gate (decimation.hpp, removal_cost.hpp): on a sphere with twelve
// spikes, the coarser LODs (below half the input's vertices, where the gate acts) keep every
// spike the finer ones still have and lie nearer the input than the plain decimation's LODs
// of as many vertices; the quadric arithmetic behind the costs; and the steps the quadrics
// leave unlifted.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "format.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/io/synthetic.hpp"
#include "removal_cost.hpp"

namespace pmc::codec {
namespace {

// A subdivided icosahedron (642 vertices) whose 12 original vertices (the first 12) stick out by
// 60%.
Mesh spiky_sphere() {
    Mesh mesh = io::synthetic::triangle_sphere(3);
    for (int i = 0; i < 12; ++i) {
        for (double& c : mesh.positions[i])
            c *= 1.6;
    }
    return mesh;
}

struct LodShape {
    std::size_t vertices = 0;
    int spikes = 0;  // spike tips the LOD still has
    double rms = 0;  // as stored
};

std::vector<LodShape> lod_shapes(const Mesh& mesh, bool error_driven) {
    EncodeOptions options;
    options.error_driven_decimation = error_driven;
    auto encoded = encode(mesh, options);
    EXPECT_TRUE(encoded.ok());
    std::vector<LodShape> shapes;
    for (std::size_t k = 0; k < encoded->info.lods.size(); ++k) {
        DecodeLimits limits;
        limits.max_lod = static_cast<std::uint32_t>(k);
        auto decoded = decode(encoded->bytes, limits);
        EXPECT_TRUE(decoded.ok());
        LodShape shape{decoded->mesh.vertex_count(), 0, encoded->info.lods[k].distortion->rms};
        for (const Vec3d& p : decoded->mesh.positions)
            shape.spikes += std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) > 1.4;
        shapes.push_back(shape);
    }
    return shapes;
}

// log-log interpolation of the RMS of `lods` at `vertices`.
double rms_at(const std::vector<LodShape>& lods, std::size_t vertices) {
    for (std::size_t k = 1; k < lods.size(); ++k) {
        if (lods[k].vertices >= vertices) {
            const double t = std::log(double(vertices) / double(lods[k - 1].vertices)) /
                             std::log(double(lods[k].vertices) / double(lods[k - 1].vertices));
            return std::exp(std::log(lods[k - 1].rms) +
                            t * std::log(lods[k].rms / lods[k - 1].rms));
        }
    }
    return lods.back().rms;
}

TEST(ErrorDrivenDecimation, CoarseLodsKeepTheSpikesAndLieNearerTheInput) {
    const Mesh mesh = spiky_sphere();
    const std::vector<LodShape> gated = lod_shapes(mesh, true);
    const std::vector<LodShape> plain = lod_shapes(mesh, false);
    const std::size_t half = mesh.vertex_count() / 2;
    // The finest gated LOD below half the input: the gate's first.
    int spikes_at_gate = -1;
    for (std::size_t k = gated.size(); k-- > 0;) {
        if (gated[k].vertices < half) {
            spikes_at_gate = gated[k].spikes;
            break;
        }
    }
    ASSERT_GT(spikes_at_gate, 0);
    int compared = 0;
    for (const LodShape& lod : gated) {
        if (lod.vertices < 80 || lod.vertices >= half)
            continue;
        SCOPED_TRACE(std::to_string(lod.vertices) + " vertices");
        EXPECT_EQ(lod.spikes, spikes_at_gate);
        if (lod.vertices <= 200) {
            EXPECT_LT(lod.rms, 0.95 * rms_at(plain, lod.vertices));
            ++compared;
        }
    }
    EXPECT_GE(compared, 3);
    // Without the gate the spikes go sooner (so the check above can fail).
    bool lost = false;
    for (const LodShape& lod : plain)
        lost = lost || (lod.vertices >= 60 && lod.vertices < half && lod.spikes < spikes_at_gate);
    EXPECT_TRUE(lost);
}

// The encoder lifts a step only where the error gate's quadrics say lifting brings the coarse
// vertices nearer the input (encoder.cpp's lift_step()), and the LOD's flags say which: the
// decoder must follow them, so a LOD after an unlifted step keeps the coarser LOD's vertices
// where they were, and one after a lifted step moves some. Both kinds occur on these meshes
// (smooth, spiky and bumpy), and a stream encoded without lifting flags none.
TEST(LiftingChoice, UnliftedStepsKeepTheCoarserLodsVerticesInPlace) {
    const std::vector<Mesh> meshes = {spiky_sphere(), io::synthetic::bumpy_sphere(3, 7),
                                      io::synthetic::triangle_sphere(4),
                                      io::synthetic::mixed_degree_surface(12)};
    int unlifted = 0, lifted = 0;
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        SCOPED_TRACE("mesh " + std::to_string(m));
        auto encoded = encode(meshes[m]);
        ASSERT_TRUE(encoded.ok()) << encoded.error().message;
        auto header = read_header(encoded->bytes);
        ASSERT_TRUE(header.ok()) << header.error().message;
        std::vector<Mesh> lods;
        for (std::size_t k = 0; k < header->chunks.size(); ++k) {
            DecodeLimits limits;
            limits.max_lod = static_cast<std::uint32_t>(k);
            auto decoded = decode(encoded->bytes, limits);
            ASSERT_TRUE(decoded.ok()) << decoded.error().message;
            lods.push_back(std::move(decoded->mesh));
        }
        for (std::size_t k = 1; k < lods.size(); ++k) {
            const std::uint8_t flags = header->chunks[k].flags;
            if ((flags & (k_lod_refinement | k_lod_restore)) != 0)
                continue;
            // Vertices are numbered in creation order: LOD k - 1's are LOD k's first ones.
            std::size_t moved = 0;
            for (std::size_t v = 0; v < lods[k - 1].vertex_count(); ++v)
                moved += lods[k - 1].positions[v] != lods[k].positions[v];
            SCOPED_TRACE("LOD " + std::to_string(k));
            if ((flags & k_lod_unlifted) != 0) {
                EXPECT_EQ(moved, 0u);
                ++unlifted;
            } else {
                EXPECT_GT(moved, 0u);
                ++lifted;
            }
        }
        EncodeOptions no_lifting;
        no_lifting.lifting = false;
        auto plain = encode(meshes[m], no_lifting);
        ASSERT_TRUE(plain.ok());
        auto plain_header = read_header(plain->bytes);
        ASSERT_TRUE(plain_header.ok());
        for (const ChunkEntry& c : plain_header->chunks)
            EXPECT_EQ(c.flags & k_lod_unlifted, 0);
    }
    EXPECT_GT(unlifted, 0);
    EXPECT_GT(lifted, 0);
}

TEST(RemovalCost, QuadricsMeasureSquaredDistancesToTheirPlanes) {
    // The plane z = 2 with weight 3, and x = 0 with weight 1.
    Quadric q = Quadric::plane({0, 0, 1}, -2, 3);
    q.add(Quadric::plane({1, 0, 0}, 0, 1));
    EXPECT_DOUBLE_EQ(q.evaluate({0, 5, 2}), 0.0);
    EXPECT_DOUBLE_EQ(q.evaluate({1, 0, 2}), 1.0);
    EXPECT_DOUBLE_EQ(q.evaluate({2, 0, 4}), 3 * 4.0 + 4.0);
    Quadric half;
    half.add(q, 0.5);
    EXPECT_DOUBLE_EQ(half.evaluate({2, 0, 4}), 8.0);
}

}  // namespace
}  // namespace pmc::codec
