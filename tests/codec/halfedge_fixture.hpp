#pragma once
// Shared by the white-box codec tests: a synthetic mesh as the encoder's halfedge mesh, its
// coordinates scaled onto an integer grid (the scale only has to keep nearby vertices apart).

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "halfedge_mesh.hpp"
#include "pmc/codec/mesh.hpp"

namespace pmc::codec::test {

inline std::vector<IVec3> integer_positions(const Mesh& m) {
    std::vector<IVec3> positions;
    for (const Vec3d& p : m.positions) {
        positions.push_back({static_cast<std::int32_t>(p[0] * 4096),
                             static_cast<std::int32_t>(p[1] * 4096),
                             static_cast<std::int32_t>(p[2] * 4096)});
    }
    return positions;
}

inline HalfedgeMesh build_from(const Mesh& m) {
    auto hm = HalfedgeMesh::build(integer_positions(m), m.face_offsets, m.face_indices);
    EXPECT_TRUE(hm.ok());
    return std::move(*hm);
}

}  // namespace pmc::codec::test
