// Meshes whose bounding box has no size: a single vertex, or faces whose points all coincide.
// With a zero-size box the quantization step used to fall back to 1, and every vertex decoded
// half a unit away from its input (issue #18, defect 9). They must decode exactly, at every bit
// depth, with and without adaptive quantization, wherever the point is (zero, tiny, huge).
// And the other end: a box wider than the largest double gave an infinite step, in a stream
// the decoder refused; a forged grid that overflows decoded to infinite coordinates.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "format.hpp"
#include "mesh_compare.hpp"
#include "pmc/codec/codec.hpp"
#include "pmc/codec/triangulate.hpp"
#include "pmc/codec/validate.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

Mesh single_vertex(const Vec3d& p) {
    Mesh mesh;
    mesh.positions = {p};
    mesh.face_offsets = {0};
    return mesh;
}

// A closed tetrahedron whose four corners are one point: valid connectivity, no extent.
Mesh collapsed_tetrahedron(const Vec3d& p) {
    Mesh mesh = io::synthetic::tetrahedron();
    for (Vec3d& q : mesh.positions)
        q = p;
    return mesh;
}

void expect_exact(const Mesh& mesh, const EncodeOptions& options, const std::string& what) {
    SCOPED_TRACE(what + ", bits " + std::to_string(options.bits) +
                 (options.adaptive_quantization ? ", adaptive" : ""));
    const auto encoded = encode(mesh, options);
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    const auto decoded = decode(encoded->bytes);
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    ASSERT_TRUE(decoded->complete);
    ASSERT_EQ(decoded->mesh.vertex_count(), mesh.vertex_count());
    EXPECT_EQ(decoded->mesh.face_offsets, mesh.face_offsets);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        for (int a = 0; a < 3; ++a) {
            // Bit for bit: the input is one point, the output must be that point.
            EXPECT_EQ(decoded->mesh.positions[v][a], mesh.positions[0][a])
                << "vertex " << v << " axis " << a;
        }
    }
}

const std::vector<Vec3d>& points() {
    static const std::vector<Vec3d> k_points = {
        {0, 0, 0},
        {1, 2, 3},
        {-0.1, 1e-300, 7.25},
        {1e15, -3e200, std::numeric_limits<double>::denorm_min()},
        {-0.0, 123456.789, -1e-12},
    };
    return k_points;
}

// Every point above, at every bit depth, with and without adaptive quantization.
void expect_exact_everywhere(Mesh (*make)(const Vec3d&), const std::string& what) {
    for (const Vec3d& p : points()) {
        for (int bits = k_min_bits; bits <= k_max_bits; ++bits) {
            for (const bool adaptive : {false, true}) {
                EncodeOptions options;
                options.bits = bits;
                options.adaptive_quantization = adaptive;
                expect_exact(make(p), options, what);
            }
        }
    }
}

TEST(DegenerateBoundingBox, ASingleVertexDecodesExactlyAtEveryBitDepth) {
    expect_exact_everywhere(single_vertex, "single vertex");
}

TEST(DegenerateBoundingBox, FacesWhosePointsAllCoincideDecodeExactlyAtEveryBitDepth) {
    expect_exact_everywhere(collapsed_tetrahedron, "collapsed tetrahedron");
}

// A box a few denormals wide divided to a step of zero: the encoder wrote a stream its own
// decoder refuses ("grid step is not positive"), after dividing by zero. Down there the
// precision is the denormals' own, so the check is that the stream decodes into the box.
TEST(DegenerateBoundingBox, ABoxOfAFewDenormalsStillGivesAStreamThatDecodes) {
    Mesh mesh = collapsed_tetrahedron({0, 0, 0});
    mesh.positions[3] = {5e-322, 0, -1e-322};
    for (int bits = k_min_bits; bits <= k_max_bits; ++bits) {
        EncodeOptions options;
        options.bits = bits;
        const auto encoded = encode(mesh, options);
        ASSERT_TRUE(encoded.ok()) << encoded.error().message;
        ASSERT_GT(encoded->info.step, 0) << bits;
        const auto decoded = decode(encoded->bytes);
        ASSERT_TRUE(decoded.ok()) << bits << ": " << decoded.error().message;
        const double step = encoded->info.step;
        for (const Vec3d& q : decoded->mesh.positions) {
            EXPECT_TRUE(q[0] >= -step && q[0] <= 5e-322 + step && q[1] >= -step && q[1] <= step &&
                        q[2] >= -1e-322 - step && q[2] <= step)
                << bits << ": " << q[0] << " " << q[1] << " " << q[2];
        }
    }
}

TEST(DegenerateBoundingBox, EveryLodOfACollapsedMeshIsThePoint) {
    // A larger collapsed mesh, so that there are several LODs to cut the stream at.
    Mesh mesh = io::synthetic::quad_torus(12, 8);
    const Vec3d p{2.5, -1.0, 1e-7};
    for (Vec3d& q : mesh.positions)
        q = p;
    const auto encoded = encode(mesh, {});
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    for (const LodInfo& lod : encoded->info.lods) {
        const auto decoded = decode(std::span(encoded->bytes).first(lod.byte_end));
        ASSERT_TRUE(decoded.ok()) << decoded.error().message;
        for (const Vec3d& q : decoded->mesh.positions)
            EXPECT_TRUE(q[0] == p[0] && q[1] == p[1] && q[2] == p[2]);
    }
}

// The encoder made a step of infinity, in a stream its own decoder refused ("grid step is not
// positive"): a mesh archived that could never be restored.
TEST(HugeBoundingBox, ABoxWiderThanTheLargestDoubleRoundTrips) {
    constexpr double k_largest = std::numeric_limits<double>::max();
    Mesh mesh = io::synthetic::tetrahedron();
    mesh.positions = {
        {-k_largest, 0, 1e300}, {k_largest, 1, 0}, {0, -k_largest, 5}, {1, 2, k_largest}};
    for (int bits = k_min_bits; bits <= k_max_bits; ++bits) {
        for (const bool adaptive : {false, true}) {
            EncodeOptions options;
            options.bits = bits;
            options.adaptive_quantization = adaptive;
            const auto encoded = encode(mesh, options);
            ASSERT_TRUE(encoded.ok()) << encoded.error().message;
            ASSERT_TRUE(std::isfinite(encoded->info.step)) << bits;
            const auto decoded = decode(encoded->bytes);
            ASSERT_TRUE(decoded.ok()) << bits << ": " << decoded.error().message;
            EXPECT_TRUE(test::same_mesh_exactly(mesh, decoded->mesh, encoded->vertex_order,
                                                encoded->info.step))
                << bits;
        }
    }
}

// Polygons whose coordinates' squares overflow (beyond about 1e154): the distortion
// measurement's triangulation used to hang the encoder, and pmc decode --triangulate the
// decoder. Every LOD now encodes, decodes and triangulates into its polygons' triangles.
TEST(HugeBoundingBox, PolygonsBeyondTheRangeOfTheirSquaresEncodeAndTriangulate) {
    Mesh mesh = io::synthetic::quad_torus(8, 6);
    for (Vec3d& p : mesh.positions) {
        for (double& c : p)
            c *= 1e200;
    }
    const auto encoded = encode(mesh, {});
    ASSERT_TRUE(encoded.ok()) << encoded.error().message;
    ASSERT_GT(encoded->info.lods.size(), 1u);
    for (const auto& lod : encoded->info.lods) {
        const auto decoded = decode(std::span(encoded->bytes).first(lod.byte_end));
        ASSERT_TRUE(decoded.ok()) << decoded.error().message;
        const Mesh triangles = triangulate(decoded->mesh, Triangulation::surface);
        std::size_t expected = 0;
        for (std::size_t f = 0; f < decoded->mesh.face_count(); ++f)
            expected += decoded->mesh.face_degree(f) - 2;
        EXPECT_EQ(triangles.face_count(), expected);
    }
}

// Found by pmc_fuzz_decode: a header whose origin and step are finite, but whose nodes lie
// beyond the largest double, decoded to infinite coordinates, which is no valid mesh. Whatever
// such a forged header holds, a decoded mesh is finite.
TEST(HugeBoundingBox, AForgedGridThatOverflowsStillDecodesToFiniteCoordinates) {
    const auto encoded = encode(io::synthetic::quad_torus(8, 6), {});
    ASSERT_TRUE(encoded.ok());
    for (const double step : {1e305, 1e308, std::numeric_limits<double>::max()}) {
        auto header = read_header(encoded->bytes);
        ASSERT_TRUE(header.ok()) << header.error().message;
        header->min[0] = 1e308;
        header->min[1] = -1e308;
        header->step = step;
        std::vector<std::uint8_t> forged = write_header(*header);
        forged.insert(forged.end(),
                      encoded->bytes.begin() + static_cast<std::ptrdiff_t>(header->size),
                      encoded->bytes.end());
        const auto decoded = decode(forged);
        ASSERT_TRUE(decoded.ok()) << decoded.error().message;
        EXPECT_TRUE(test::is_valid_manifold(decoded->mesh)) << step;
        for (const Vec3d& p : decoded->mesh.positions)
            EXPECT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
    }
}

}  // namespace
}  // namespace pmc::codec
