// LargeVector's storage: large blocks are 2 MiB-aligned, come back from the block cache with
// the contents std::vector promises (never the previous user's), and a block handed out in
// part leaves the rest usable and separate.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "large_array.hpp"

namespace pmc::codec {
namespace {

bool aligned(const void* p) {
    return reinterpret_cast<std::uintptr_t>(p) % k_huge_page == 0;
}

TEST(LargeArray, ReusedBlocksStartAsStdVectorSays) {
    const std::size_t n = (std::size_t{24} << 20) / sizeof(std::uint32_t);
    {
        LargeVector<std::uint32_t> dirty(n, 0xDEADBEEFu);
        ASSERT_TRUE(aligned(dirty.data()));
    }
    // The block just released is the best fit for these: they must still read as new.
    LargeVector<std::uint32_t> zeroed(n);
    ASSERT_TRUE(aligned(zeroed.data()));
    EXPECT_TRUE(std::all_of(zeroed.begin(), zeroed.end(), [](std::uint32_t x) { return x == 0; }));
    LargeVector<std::uint32_t> filled(n / 2, 7u);
    EXPECT_TRUE(std::all_of(filled.begin(), filled.end(), [](std::uint32_t x) { return x == 7; }));
}

TEST(LargeArray, PartsOfOneReleasedBlockAreSeparateAndWritable) {
    { LargeVector<std::uint8_t> big(std::size_t{64} << 20, 1); }
    const std::size_t part = std::size_t{16} << 20;
    LargeVector<std::uint8_t> a(part, 2), b(part, 3), c(part, 4);
    for (const auto* v : {&a, &b, &c}) {
        ASSERT_TRUE(aligned(v->data()));
    }
    // No two overlap: each still holds its own fill after all three were written.
    EXPECT_TRUE(std::all_of(a.begin(), a.end(), [](std::uint8_t x) { return x == 2; }));
    EXPECT_TRUE(std::all_of(b.begin(), b.end(), [](std::uint8_t x) { return x == 3; }));
    EXPECT_TRUE(std::all_of(c.begin(), c.end(), [](std::uint8_t x) { return x == 4; }));
}

TEST(LargeArray, MoreThanTheCacheHoldsStillAllocatesAndFrees) {
    // Three blocks that together exceed the cache: releasing them must unmap the excess, and
    // allocating again must still work. Reserved, not filled: only the pages written are
    // faulted in.
    const std::size_t half = k_large_block_cache_bytes / 2;
    for (int round = 0; round < 2; ++round) {
        LargeVector<std::uint8_t> x, y, z;
        for (auto* v : {&x, &y, &z}) {
            v->reserve(half);
            ASSERT_TRUE(aligned(v->data()));
            v->assign(4096, static_cast<std::uint8_t>(round + 1));
        }
        EXPECT_EQ(x.back() + y.back() + z.back(), 3 * (round + 1));
        EXPECT_NE(x.data(), y.data());
        EXPECT_NE(y.data(), z.data());
    }
}

}  // namespace
}  // namespace pmc::codec
