// Exact round-trips through the codec on the synthetic families: the full stream restores the
// input (same polygons as oriented cycles, every vertex within half a cell), and every LOD
// prefix decodes to a valid 2-manifold whose counts match the LOD table.

#include <gtest/gtest.h>

#include "mesh_compare.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/triangulate.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

using pmc::io::synthetic::NamedMesh;

void expect_round_trip(const NamedMesh& input, const EncodeOptions& options) {
    SCOPED_TRACE(input.name);
    auto encoded = encode(input.mesh, options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const StreamInfo& info = encoded->info;
    ASSERT_FALSE(info.lods.empty());
    EXPECT_EQ(info.lods.back().byte_end, encoded->bytes.size());
    EXPECT_EQ(info.vertices, input.mesh.vertex_count());
    EXPECT_EQ(info.faces, input.mesh.face_count());
    // The header's first convex LOD agrees with the per-LOD flags.
    ASSERT_LT(info.first_convex_lod, info.lods.size());
    EXPECT_TRUE(info.lods[info.first_convex_lod].all_convex ||
                info.first_convex_lod + 1 == info.lods.size());
    for (std::size_t k = 0; k < info.first_convex_lod; ++k)
        EXPECT_FALSE(info.lods[k].all_convex);

    auto full = decode(encoded->bytes);
    ASSERT_TRUE(full.ok()) << full.error().message;
    EXPECT_TRUE(full->complete);
    EXPECT_EQ(full->lod + 1, info.lods.size());
    EXPECT_TRUE(test::same_mesh_exactly(input.mesh, full->mesh, encoded->vertex_order, info.step));

    for (std::size_t k = 0; k < info.lods.size(); ++k) {
        SCOPED_TRACE("LOD " + std::to_string(k));
        const auto prefix = std::span(encoded->bytes).first(info.lods[k].byte_end);
        auto lod = decode(prefix);
        ASSERT_TRUE(lod.ok()) << lod.error().message;
        EXPECT_EQ(lod->lod, k);
        EXPECT_EQ(lod->mesh.vertex_count(), info.lods[k].vertices);
        EXPECT_EQ(lod->mesh.face_count(), info.lods[k].faces);
        EXPECT_TRUE(test::is_valid_manifold(lod->mesh));
        if (k + 1 < info.lods.size()) {
            // One byte short of the next LOD still gives this one.
            auto shorter = decode(std::span(encoded->bytes).first(info.lods[k + 1].byte_end - 1));
            ASSERT_TRUE(shorter.ok()) << shorter.error().message;
            EXPECT_EQ(shorter->lod, k);
        }
    }
}

TEST(CodecRoundTrip, EveryFamilyWithDefaultOptions) {
    for (const NamedMesh& m : io::synthetic::test_families())
        expect_round_trip(m, {});
}

TEST(CodecRoundTrip, EveryFamilyWithEveryOptionCombination) {
    const auto families = io::synthetic::test_families();
    for (int mask = 0; mask < 16; ++mask) {
        EncodeOptions options;
        options.connectivity_prediction = (mask & 1) != 0;
        options.curvature_prediction = (mask & 2) != 0;
        options.lifting = (mask & 4) != 0;
        options.adaptive_quantization = (mask & 8) != 0;
        SCOPED_TRACE("options mask " + std::to_string(mask));
        for (const NamedMesh& m : families)
            expect_round_trip(m, options);
    }
}

TEST(CodecRoundTrip, EveryQuantizationFromFourToTwentyFourBits) {
    const Mesh mesh = io::synthetic::bumpy_sphere(2, 7);
    for (int bits = k_min_bits; bits <= k_max_bits; ++bits) {
        EncodeOptions options;
        options.bits = bits;
        SCOPED_TRACE("bits " + std::to_string(bits));
        expect_round_trip({"bumpy sphere", mesh}, options);
    }
}

TEST(CodecRoundTrip, DecimatesLargeMeshesDeeply) {
    const Mesh mesh = io::synthetic::quad_torus(64, 48);
    auto encoded = encode(mesh);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const auto& lods = encoded->info.lods;
    ASSERT_GT(lods.size(), 3u);
    // The base mesh should be a small fraction of the input.
    EXPECT_LT(lods.front().vertices * 10, lods.back().vertices);
}

TEST(CodecRoundTrip, SmallMeshesMakeNoStepOfFewerThanSixVertices) {
    // Below 4096 input vertices, an ungated step among fewer than 256 makes a LOD only when it
    // removes 6 vertices or more (encoder.cpp: a LOD's record costs about as much as a few base
    // vertices). Without the error gate every step is ungated; on closed triangle meshes the
    // encoder's count is exact. A larger mesh keeps such steps, for a small LOD 0.
    EncodeOptions plain;
    plain.error_driven_decimation = false;
    for (const Mesh& mesh : {io::synthetic::triangle_sphere(2), io::synthetic::bumpy_sphere(2, 4),
                             io::synthetic::triangle_sphere(1)}) {
        auto encoded = encode(mesh, plain);
        ASSERT_TRUE(encoded.ok()) << encoded.error().message;
        const auto& lods = encoded->info.lods;
        EXPECT_GT(lods.size(), 1u);
        for (std::size_t k = 1; k < lods.size(); ++k) {
            if (lods[k].refinement || lods[k].restores_input || lods[k].vertices >= 256)
                continue;
            EXPECT_GE(lods[k].vertices - lods[k - 1].vertices, 6u) << "LOD " << k;
        }
    }
    auto large = encode(io::synthetic::bumpy_sphere(5, 4), plain);
    ASSERT_TRUE(large.ok());
    ASSERT_GT(large->info.lods.back().vertices, 4096u);
    bool small_step = false;
    for (std::size_t k = 1; k < large->info.lods.size(); ++k)
        small_step =
            small_step || large->info.lods[k].vertices - large->info.lods[k - 1].vertices < 6;
    EXPECT_TRUE(small_step) << "the large sphere should keep a step of fewer than 6 vertices";
}

TEST(CodecRoundTrip, OpenSurfacesDecimateTheirBoundariesToo) {
    // A 40 x 30 quad grid has 140 boundary vertices; with boundary centres (format 10) the base
    // mesh keeps a small part of them, and every LOD still decodes (expect_round_trip).
    const NamedMesh grid{"quad grid 40 x 30", io::synthetic::quad_grid(40, 30)};
    auto encoded = encode(grid.mesh);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    EXPECT_LT(encoded->info.lods.front().vertices, 140u / 4);
    expect_round_trip(grid, {});
    const NamedMesh holes{"grid with holes", io::synthetic::grid_with_holes(30, 4)};
    expect_round_trip(holes, {});
    // A strip of triangles, whose border vertices' patch faces have other hole edges (format
    // 11 says which one the centre goes back to): its base mesh keeps fewer than 1 in 20 of its
    // vertices (26 of 404 when only a face with one hole edge may take a centre back).
    const NamedMesh strip{"triangle strip 100 x 3",
                          triangulate(io::synthetic::quad_grid(100, 3), Triangulation::fan)};
    auto strip_encoded = encode(strip.mesh);
    ASSERT_TRUE(strip_encoded.ok()) << strip_encoded.error().message;
    EXPECT_LT(strip_encoded->info.lods.front().vertices, strip.mesh.vertex_count() / 20)
        << strip_encoded->info.lods.front().vertices;
    expect_round_trip(strip, {});
}

TEST(CodecRoundTrip, ChordVerticesAndEarsComeBackInEveryLod) {
    // Meshes of 4,096 vertices or more remove vertices of two edges as chords in their coarse
    // steps (format 13); on a boundary, as ears. These two have both: every LOD must decode to
    // a valid surface with the LOD table's counts, and the whole stream to the input.
    for (const NamedMesh& input :
         {NamedMesh{"split quad grid 60 x 40",
                    io::synthetic::split_edges(io::synthetic::quad_grid(60, 40))},
          NamedMesh{"split hexagon patch 30",
                    io::synthetic::split_edges(io::synthetic::hexagon_patch(30))}}) {
        SCOPED_TRACE(input.name);
        auto encoded = encode(input.mesh);
        ASSERT_TRUE(encoded.ok()) << encoded.error().message;
        EXPECT_GT(encoded->stats.chord_vertices, encoded->stats.ear_vertices);
        if (input.name == "split hexagon patch 30") {
            EXPECT_GT(encoded->stats.ear_vertices, 0u);
        }
        expect_round_trip(input, {});
    }
}

TEST(CodecRoundTrip, AdaptiveQuantizationInterleavesRefinementLods) {
    // At 16 bits Lee's rule wants far fewer bits for the coarse LODs.
    EncodeOptions options;
    options.bits = 16;
    options.adaptive_quantization = true;
    const Mesh mesh = io::synthetic::bumpy_sphere(3, 11);
    auto encoded = encode(mesh, options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const auto& lods = encoded->info.lods;
    int refinements = 0;
    for (std::size_t k = 1; k < lods.size(); ++k) {
        if (!lods[k].refinement)
            continue;
        ++refinements;
        EXPECT_EQ(lods[k].vertices, lods[k - 1].vertices);
        EXPECT_EQ(lods[k].faces, lods[k - 1].faces);
    }
    EXPECT_GT(refinements, 0);
    EXPECT_FALSE(lods[0].refinement);
    expect_round_trip({"bumpy sphere, adaptive quantization", mesh}, options);

    options.adaptive_quantization = false;
    auto plain = encode(mesh, options);
    ASSERT_TRUE(plain.ok());
    for (const LodInfo& lod : plain->info.lods)
        EXPECT_FALSE(lod.refinement);
}

TEST(CodecRoundTrip, SameInputGivesSameBytes) {
    const Mesh mesh = io::synthetic::mixed_degree_surface(12);
    auto a = encode(mesh);
    auto b = encode(mesh);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->bytes, b->bytes);
}

TEST(CodecRoundTrip, EmptyMeshAndPointCloud) {
    Mesh empty;
    expect_round_trip({"empty", empty}, {});
    Mesh points;
    points.positions = {{0, 0, 0}, {1, 2, 3}, {-1, 0.5, 2}};
    expect_round_trip({"points", points}, {});
}

TEST(CodecRoundTrip, RejectsInvalidInputBeforeEncoding) {
    Mesh out_of_range;
    out_of_range.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    out_of_range.add_face({0, 1, 3});
    auto r = encode(out_of_range);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::invalid_mesh);

    EncodeOptions bad;
    bad.bits = 3;
    auto b = encode(io::synthetic::tetrahedron(), bad);
    ASSERT_FALSE(b.ok());
    EXPECT_EQ(b.error().code, ErrorCode::invalid_argument);
}

}  // namespace
}  // namespace pmc::codec
