// The integer rotation into the local Frenet frame must be a bijection on integer vectors
// (exact inverse for every input) and must actually rotate: the normal component of a vector
// along the frame's normal carries (almost) all its length.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "frenet.hpp"

namespace pmc::codec {
namespace {

std::int32_t next_value(std::uint64_t& state, std::int32_t range) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::int32_t>((state >> 33) % (2u * range + 1)) - range;
}

TEST(IntegerRotation, InverseIsExactForManyFramesAndVectors) {
    std::uint64_t seed = 42;
    for (int frame = 0; frame < 300; ++frame) {
        const DVec3 edge{double(next_value(seed, 1000)), double(next_value(seed, 1000)),
                         double(next_value(seed, 1000))};
        const DVec3 normal{double(next_value(seed, 1000)), double(next_value(seed, 1000)),
                           double(next_value(seed, 1000))};
        const IntegerRotation r = frame_rotation(edge, normal);
        for (int i = 0; i < 200; ++i) {
            const std::int32_t range = i < 100 ? 50 : (1 << 24);
            const IVec3 v{next_value(seed, range), next_value(seed, range),
                          next_value(seed, range)};
            const IVec3 local = rotate_to_local(r, v);
            ASSERT_EQ(rotate_to_world(r, local), v) << "frame " << frame << " vector " << i;
        }
    }
}

TEST(IntegerRotation, DegenerateFramesAreTheIdentity) {
    const IVec3 v{3, -4, 5};
    EXPECT_EQ(rotate_to_local(frame_rotation({1, 0, 0}, {0, 0, 0}), v), v);
    EXPECT_EQ(rotate_to_local(frame_rotation({0, 0, 2}, {0, 0, 1}), v), v);
    EXPECT_EQ(rotate_to_local(frame_rotation({0, 0, 0}, {0, 0, 1}), v), v);
}

TEST(IntegerRotation, MapsTheFrameOntoTheAxes) {
    // Normal along (1, 1, 1), edge along (1, -1, 0): a vector along the normal becomes
    // (0, 0, |v|) up to rounding; one along the edge becomes (|v|, 0, 0).
    const IntegerRotation r = frame_rotation({1, -1, 0}, {1, 1, 1});
    const IVec3 n = rotate_to_local(r, {1000, 1000, 1000});
    EXPECT_NEAR(n[2], 1000 * std::sqrt(3.0), 2.0);
    EXPECT_LE(std::abs(n[0]) + std::abs(n[1]), 3);
    const IVec3 t = rotate_to_local(r, {1000, -1000, 0});
    EXPECT_NEAR(t[0], 1000 * std::sqrt(2.0), 2.0);
    EXPECT_LE(std::abs(t[1]) + std::abs(t[2]), 3);
}

TEST(IntegerRotation, HandlesHalfTurnsAndGimbalLock) {
    std::uint64_t seed = 3;
    const DVec3 frames[][2] = {{{-1, 0, 0}, {0, 0, -1}},
                               {{0, 1, 0}, {1, 0, 0}},
                               {{0, 0, 1}, {-1, 0, 0}},
                               {{-1, 0, 0}, {0, -1, 0}}};
    for (const auto& f : frames) {
        const IntegerRotation r = frame_rotation(f[0], f[1]);
        for (int i = 0; i < 500; ++i) {
            const IVec3 v{next_value(seed, 5000), next_value(seed, 5000), next_value(seed, 5000)};
            ASSERT_EQ(rotate_to_world(r, rotate_to_local(r, v)), v);
        }
    }
}

}  // namespace
}  // namespace pmc::codec
