// The base mesh chunk (base_mesh.hpp): both position predictions decode back to the mesh they
// coded, the chunk's mean bit telling the decoder which; and the encoder takes the cheaper
// unless told.

#include <gtest/gtest.h>

#include <vector>

#include "base_mesh.hpp"
#include "halfedge_fixture.hpp"
#include "pmc/io/synthetic.hpp"

namespace pmc::codec {
namespace {

std::vector<IVec3> live_positions(const HalfedgeMesh& mesh, std::span<const Index> order) {
    std::vector<IVec3> out;
    for (const Index v : order)
        out.push_back(mesh.position(v));
    return out;
}

TEST(BaseMesh, BothPositionPredictionsDecodeAndTheEncoderTakesTheCheaper) {
    int cases = 0;
    for (const Mesh& input : {io::synthetic::bumpy_sphere(1, 3), io::synthetic::quad_torus(6, 4),
                              io::synthetic::mixed_degree_surface(4)}) {
        const HalfedgeMesh mesh = test::build_from(input);
        const std::vector<Index> departures{mesh.face_halfedge(0)};
        std::size_t bytes[2] = {0, 0};
        for (const BasePositions rule :
             {BasePositions::previous_corner, BasePositions::neighbour_mean}) {
            SCOPED_TRACE(rule == BasePositions::neighbour_mean ? "mean" : "corner");
            const EncodedBaseMesh encoded = encode_base_mesh(
                mesh, departures, {}, Coincidences::none, BaseCoding::gates, {}, rule);
            bytes[rule == BasePositions::neighbour_mean] = encoded.bytes.size();
            const std::vector<IVec3> expected = live_positions(mesh, encoded.vertex_order);
            auto same = decode_base_mesh(encoded.bytes, input.vertex_count(), input.face_count(),
                                         Coincidences::none, BaseCoding::gates, true);
            ASSERT_TRUE(same.ok()) << same.error().message;
            std::vector<IVec3> decoded;
            for (Index v = 0; v < same->mesh.vertex_slots(); ++v)
                decoded.push_back(same->mesh.position(v));
            EXPECT_EQ(decoded, expected);
            // Without the bit (a version 10 chunk) the decoder misreads it.
            auto old = decode_base_mesh(encoded.bytes, input.vertex_count(), input.face_count(),
                                        Coincidences::none, BaseCoding::gates, false);
            if (old.ok()) {
                std::vector<IVec3> misread;
                for (Index v = 0; v < old->mesh.vertex_slots(); ++v)
                    misread.push_back(old->mesh.position(v));
                EXPECT_NE(misread, expected);
            }
        }
        EXPECT_NE(bytes[0], bytes[1]);
        const EncodedBaseMesh chosen = encode_base_mesh(mesh, departures, {}, Coincidences::none);
        EXPECT_EQ(chosen.bytes.size(), std::min(bytes[0], bytes[1]));
        ++cases;
    }
    EXPECT_EQ(cases, 3);
}

}  // namespace
}  // namespace pmc::codec
