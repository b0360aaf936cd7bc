// Meshes that are not 2-manifold surfaces (synthetic::odd_meshes(): bow-ties, edges of 3 and 4
// faces, a Mobius strip, flipped and duplicate faces, degenerate faces, lines and points): the
// full stream restores each exactly, every LOD before the restore LOD decodes to a valid
// 2-manifold with its table's counts, and the cut itself (surface_cut.hpp) is checked on the
// cases whose answer is known.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "mesh_compare.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/synthetic.hpp"
#include "surface_cut.hpp"

namespace pmc::codec {
namespace {

using io::synthetic::NamedMesh;

const Mesh& odd_mesh(const std::string& name) {
    static const std::vector<NamedMesh> meshes = io::synthetic::odd_meshes();
    for (const NamedMesh& m : meshes) {
        if (m.name == name)
            return m.mesh;
    }
    ADD_FAILURE() << "no odd mesh " << name;
    return meshes.front().mesh;
}

void expect_restored(const NamedMesh& input, const EncodeOptions& options) {
    SCOPED_TRACE(input.name);
    ASSERT_FALSE(validate_mesh(input.mesh).ok() && input.mesh.line_count() == 0 &&
                 input.mesh.point_indices.empty())
        << "an odd mesh that is a surface";
    auto encoded = encode(input.mesh, options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const StreamInfo& info = encoded->info;
    ASSERT_GE(info.lods.size(), 2u);
    EXPECT_TRUE(info.lods.back().restores_input);
    EXPECT_EQ(info.vertices, input.mesh.vertex_count());
    EXPECT_EQ(info.faces, input.mesh.face_count());
    EXPECT_EQ(info.lods.back().vertices, input.mesh.vertex_count());
    EXPECT_EQ(info.lods.back().faces, input.mesh.face_count());

    auto full = decode(encoded->bytes);
    ASSERT_TRUE(full.ok()) << full.error().message;
    EXPECT_TRUE(full->complete);
    EXPECT_TRUE(test::same_mesh_exactly(input.mesh, full->mesh, encoded->vertex_order, info.step));

    for (std::size_t k = 0; k + 1 < info.lods.size(); ++k) {
        SCOPED_TRACE("LOD " + std::to_string(k));
        EXPECT_FALSE(info.lods[k].restores_input);
        auto lod = decode(std::span(encoded->bytes).first(info.lods[k].byte_end));
        ASSERT_TRUE(lod.ok()) << lod.error().message;
        EXPECT_EQ(lod->lod, k);
        EXPECT_EQ(lod->mesh.vertex_count(), info.lods[k].vertices);
        EXPECT_EQ(lod->mesh.face_count(), info.lods[k].faces);
        EXPECT_TRUE(test::is_valid_manifold(lod->mesh));
        EXPECT_EQ(lod->mesh.line_count(), 0u);
        EXPECT_TRUE(lod->mesh.point_indices.empty());
    }
    // One byte short of the full stream gives the cut surface, every vertex copy included.
    auto surface = decode(std::span(encoded->bytes).first(encoded->bytes.size() - 1));
    ASSERT_TRUE(surface.ok()) << surface.error().message;
    EXPECT_EQ(surface->lod + 2, info.lods.size());
    EXPECT_EQ(surface->mesh.vertex_count(),
              input.mesh.vertex_count() + encoded->stats.stitched_vertices);
}

TEST(CutAndStitch, EveryOddMeshRoundTripsWithDefaultOptions) {
    for (const NamedMesh& m : io::synthetic::odd_meshes())
        expect_restored(m, {});
}

TEST(CutAndStitch, EveryOddMeshRoundTripsWithEveryToolOff) {
    EncodeOptions options;
    options.bits = 10;
    options.lifting = false;
    options.curvature_prediction = false;
    options.connectivity_prediction = false;
    options.error_driven_decimation = false;
    options.measure_distortion = false;
    for (const NamedMesh& m : io::synthetic::odd_meshes())
        expect_restored(m, options);
}

TEST(CutAndStitch, AdaptiveQuantizationKeepsTheStitchesOnOneGrid) {
    EncodeOptions options;
    options.adaptive_quantization = true;
    for (const NamedMesh& m : io::synthetic::odd_meshes())
        expect_restored(m, options);
}

// A manifold input has no restore LOD: its stream is what it was before the cut existed.
TEST(CutAndStitch, ManifoldInputHasNoRestoreLod) {
    for (const NamedMesh& m : io::synthetic::test_families()) {
        auto encoded = encode(m.mesh);
        ASSERT_TRUE(encoded.ok()) << m.name;
        for (const LodInfo& lod : encoded->info.lods)
            EXPECT_FALSE(lod.restores_input) << m.name;
        EXPECT_EQ(encoded->stats.restore_bytes, 0u) << m.name;
    }
}

TEST(CutAndStitch, BowTieVertexGetsOneCopy) {
    const SurfaceCut cut = cut_surface(odd_mesh("bowtie_tetrahedra"));
    EXPECT_TRUE(test::is_valid_manifold(cut.surface));
    ASSERT_EQ(cut.copy_of.size(), 1u);
    EXPECT_EQ(cut.copy_of[0], 0u);
    EXPECT_EQ(cut.cut_edges, 0u);
    EXPECT_TRUE(cut.loose_faces.empty());
}

TEST(CutAndStitch, EdgeOfFourFacesIsCutAndItsEndsSplit) {
    const Mesh& input = odd_mesh("joined_tetrahedra");
    const SurfaceCut cut = cut_surface(input);
    EXPECT_TRUE(test::is_valid_manifold(cut.surface));
    EXPECT_EQ(cut.cut_edges, 1u);
    std::vector<std::uint32_t> copies = cut.copy_of;
    std::sort(copies.begin(), copies.end());
    EXPECT_EQ(copies, (std::vector<std::uint32_t>{0, 1}));
    EXPECT_EQ(cut.surface.face_count(), input.face_count());
    EXPECT_EQ(cut.detached_faces, 0u);
}

TEST(CutAndStitch, BookPagesBecomeSeparateSurfaces) {
    for (const char* name : {"book_3", "book_4"}) {
        const Mesh& input = odd_mesh(name);
        const SurfaceCut cut = cut_surface(input);
        EXPECT_TRUE(test::is_valid_manifold(cut.surface)) << name;
        EXPECT_EQ(cut.cut_edges, 1u) << name;
        // Each page but the first gets its own copy of both ends of the shared edge.
        EXPECT_EQ(cut.copy_of.size(), 2 * (input.face_count() - 1)) << name;
    }
}

TEST(CutAndStitch, MobiusStripIsCutAlongOneEdgeAndKeepsItsFaceCycles) {
    const Mesh& input = odd_mesh("mobius_strip_9");
    const SurfaceCut cut = cut_surface(input);
    EXPECT_TRUE(test::is_valid_manifold(cut.surface));
    EXPECT_EQ(cut.cut_edges, 1u);
    EXPECT_EQ(cut.copy_of.size(), 2u);
    ASSERT_EQ(cut.surface.face_count(), input.face_count());
    for (std::size_t f = 0; f < input.face_count(); ++f) {  // each as given, or reversed
        const bool flipped =
            std::binary_search(cut.flipped_faces.begin(), cut.flipped_faces.end(), f);
        const auto got = cut.surface.face(f);
        std::vector<std::uint32_t> want(input.face(f).begin(), input.face(f).end());
        if (flipped)
            std::reverse(want.begin(), want.end());
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t i = 0; i < got.size(); ++i) {
            const std::uint32_t v =
                got[i] < input.vertex_count() ? got[i] : cut.copy_of[got[i] - input.vertex_count()];
            EXPECT_EQ(v, want[i]) << "face " << f;
        }
    }
}

// Faces given the wrong way round inside a consistent surface are flipped back, not cut:
// the grid stays one piece, and the restore LOD turns exactly those faces round again.
TEST(CutAndStitch, FlippedFacesAreTurnedRoundNotCut) {
    const Mesh& input = odd_mesh("flipped_grid");
    const SurfaceCut cut = cut_surface(input);
    EXPECT_TRUE(test::is_valid_manifold(cut.surface));
    EXPECT_EQ(cut.cut_edges, 0u);
    EXPECT_TRUE(cut.copy_of.empty());
    std::vector<std::uint32_t> reversed;  // odd_meshes.cpp: every seventh from face 3
    for (std::uint32_t f = 3; f < input.face_count(); f += 7)
        reversed.push_back(f);
    EXPECT_EQ(cut.flipped_faces, reversed);
    auto encoded = encode(input);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    EXPECT_EQ(encoded->stats.flipped_faces, reversed.size());
    EXPECT_EQ(encoded->stats.stitched_vertices, 0u);
}

TEST(CutAndStitch, FacesNoSurfaceHoldsStayOutOfIt) {
    const Mesh& input = odd_mesh("degenerate_faces");
    const SurfaceCut cut = cut_surface(input);
    EXPECT_TRUE(test::is_valid_manifold(cut.surface));
    EXPECT_EQ(cut.loose_faces, (std::vector<std::uint32_t>{4, 5, 6, 7, 8, 9}));
    EXPECT_EQ(cut.surface.face_count(), 4u);
    EXPECT_TRUE(cut.copy_of.empty());
}

TEST(CutAndStitch, RepeatedFacesStayOutAndLeaveTheSurfaceWhole) {
    const Mesh& input = odd_mesh("duplicate_faces");
    const SurfaceCut cut = cut_surface(input);
    EXPECT_TRUE(test::is_valid_manifold(cut.surface));
    const auto r = static_cast<std::uint32_t>(input.face_count() - 4);  // the first repeat
    using Pair = std::pair<std::uint32_t, std::uint32_t>;
    EXPECT_EQ(cut.repeated_faces,
              (std::vector<Pair>{{r, 3}, {r + 1, 7}, {r + 2, 11}, {r + 3, 11}}));
    EXPECT_TRUE(cut.loose_faces.empty());
    EXPECT_EQ(cut.surface_faces.size(), input.face_count() - 4);
    EXPECT_EQ(cut.cut_edges, 0u);
    EXPECT_TRUE(cut.copy_of.empty());
}

TEST(CutAndStitch, StitchesCostLittle) {
    auto encoded = encode(odd_mesh("odd_sphere"));
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const EncodeStats& s = encoded->stats;
    EXPECT_GT(s.stitched_vertices, 10u);
    EXPECT_GT(s.cut_edges, 10u);
    // A stitch is at most a few bits (restore_chunk.hpp), the whole restore LOD well under
    // 2% of the stream.
    EXPECT_LE(s.stitch_bytes, s.stitched_vertices);
    EXPECT_LT(50 * s.restore_bytes, encoded->bytes.size());
}

// A two-sided sheet (every face given again, reversed, as exporters of double-sided
// geometry write it): the surface is the sheet once, and each back costs well under a byte.
TEST(CutAndStitch, TwoSidedSheetCostsAFractionOfAByteABack) {
    Mesh sheet = io::synthetic::quad_grid(12, 10);
    const std::size_t faces = sheet.face_count();
    for (std::size_t f = 0; f < faces; ++f) {
        std::vector<std::uint32_t> back(sheet.face(f).rbegin(), sheet.face(f).rend());
        sheet.add_face(back);
    }
    auto encoded = encode(sheet);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    EXPECT_EQ(encoded->stats.loose_faces, faces);
    EXPECT_EQ(encoded->stats.cut_edges, 0u);
    EXPECT_LT(encoded->stats.restore_bytes, faces / 4);
    auto full = decode(encoded->bytes);
    ASSERT_TRUE(full.ok()) << full.error().message;
    EXPECT_TRUE(
        test::same_mesh_exactly(sheet, full->mesh, encoded->vertex_order, encoded->info.step));
}

TEST(CutAndStitch, GarbageIsStillRefused) {
    Mesh mesh = io::synthetic::tetrahedron();
    mesh.add_face({0, 1, 9});
    auto out_of_range = encode(mesh);
    ASSERT_FALSE(out_of_range.ok());
    EXPECT_EQ(out_of_range.error().code, ErrorCode::invalid_mesh);
    EXPECT_NE(out_of_range.error().message.find("out of range"), std::string::npos);

    Mesh line = io::synthetic::tetrahedron();
    line.add_line(std::vector<std::uint32_t>{0, 4});
    auto bad_line = encode(line);
    ASSERT_FALSE(bad_line.ok());
    EXPECT_NE(bad_line.error().message.find("line 0"), std::string::npos);

    Mesh point = io::synthetic::tetrahedron();
    point.point_indices = {7};
    auto bad_point = encode(point);
    ASSERT_FALSE(bad_point.ok());
    EXPECT_NE(bad_point.error().message.find("point 0"), std::string::npos);

    Mesh nan = io::synthetic::tetrahedron();
    nan.positions[2][1] = std::nan("");
    auto not_finite = encode(nan);
    ASSERT_FALSE(not_finite.ok());
    EXPECT_EQ(not_finite.error().code, ErrorCode::invalid_mesh);
}

// Exact positions (EncodeOptions::exact_positions): the full stream gives every input
// coordinate bit for bit, on surfaces (which then get a restore LOD of their own) and on odd
// meshes alike; the LODs before it stay on the grid, and the stored error of the last is 0.
TEST(CutAndStitch, ExactPositionsRestoreEveryCoordinateBitForBit) {
    std::vector<NamedMesh> meshes = io::synthetic::odd_meshes();
    for (NamedMesh& m : io::synthetic::test_families())
        meshes.push_back(std::move(m));
    EncodeOptions options;
    options.exact_positions = true;
    for (const NamedMesh& m : meshes) {
        SCOPED_TRACE(m.name);
        auto encoded = encode(m.mesh, options);
        ASSERT_TRUE(encoded.ok()) << encoded.error().message;
        const StreamInfo& info = encoded->info;
        EXPECT_TRUE(info.options.exact_positions);
        ASSERT_GE(info.lods.size(), 2u);
        EXPECT_TRUE(info.lods.back().restores_input);
        EXPECT_GT(encoded->stats.exact_bytes, 0u);
        auto full = decode(encoded->bytes);
        ASSERT_TRUE(full.ok()) << full.error().message;
        EXPECT_TRUE(test::same_mesh_exactly(m.mesh, full->mesh, encoded->vertex_order, info.step));
        for (std::size_t v = 0; v < full->mesh.vertex_count(); ++v) {
            const Vec3d& got = full->mesh.positions[v];
            const Vec3d& want = m.mesh.positions[encoded->vertex_order[v]];
            ASSERT_EQ(std::memcmp(got.data(), want.data(), sizeof got), 0) << "vertex " << v;
        }
        if (info.lods.back().distortion) {
            EXPECT_EQ(info.lods.back().distortion->rms, 0.0);
        }
        auto surface =
            decode(std::span(encoded->bytes).first(info.lods[info.lods.size() - 2].byte_end));
        ASSERT_TRUE(surface.ok()) << surface.error().message;
        EXPECT_TRUE(test::is_valid_manifold(surface->mesh));
    }
}

// The same mesh without the option has the stream it always had: no restore LOD on a surface.
TEST(CutAndStitch, ExactPositionsAreRecordedOnlyWhenAsked) {
    auto plain = encode(io::synthetic::quad_torus(8, 6));
    ASSERT_TRUE(plain.ok());
    EXPECT_FALSE(plain->info.options.exact_positions);
    EXPECT_FALSE(plain->info.lods.back().restores_input);
    auto full = decode(plain->bytes);
    ASSERT_TRUE(full.ok());
    EXPECT_FALSE(full->info.options.exact_positions);
}

}  // namespace
}  // namespace pmc::codec
