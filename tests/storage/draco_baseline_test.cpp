#include "pmc/storage/draco_baseline.hpp"

#include <gtest/gtest.h>

#include "pmc/io/synthetic.hpp"

namespace pmc::storage {
namespace {

TEST(DracoBaseline, MeasuresPolygonMeshesByTriangulatingThem) {
    const Mesh quads = io::synthetic::quad_torus(16, 12);
    auto size = draco_compressed_size(quads, 12, k_draco_default_level);
    ASSERT_TRUE(size.ok()) << size.error().message;
    EXPECT_GT(size->bytes, 0u);
    // Far below the raw positions (12 bytes a vertex) and fan triangles.
    EXPECT_LT(size->bytes, quads.vertex_count() * 12);
    EXPECT_GE(size->encode_seconds, 0.0);
    EXPECT_GE(size->decode_seconds, 0.0);
}

TEST(DracoBaseline, FewerBitsGiveFewerBytes) {
    const Mesh sphere = io::synthetic::triangle_sphere(3);
    const auto coarse = draco_compressed_size(sphere, 8);
    const auto fine = draco_compressed_size(sphere, 16);
    ASSERT_TRUE(coarse.ok() && fine.ok());
    EXPECT_LT(coarse->bytes, fine->bytes);
}

TEST(DracoBaseline, RejectsBadArguments) {
    const Mesh mesh = io::synthetic::tetrahedron();
    EXPECT_EQ(draco_compressed_size(mesh, 0).error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(draco_compressed_size(mesh, 12, 11).error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(draco_compressed_size(Mesh{}, 12).error().code, ErrorCode::invalid_argument);
}

}  // namespace
}  // namespace pmc::storage
