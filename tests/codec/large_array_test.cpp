// LargeVector's storage: large blocks are 2 MiB-aligned, come back from the block cache with
// the contents std::vector promises (never the previous user's), and a block handed out in
// part leaves the rest usable and separate.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include "large_array.hpp"
#include "pmc/codec/codec.hpp"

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

#if defined(__linux__)
// How many of the pages of [p, p + bytes) are resident.
std::size_t resident_pages(const void* p, std::size_t bytes) {
    const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    std::vector<unsigned char> in_core((bytes + page - 1) / page);
    if (mincore(const_cast<void*>(p), bytes, in_core.data()) != 0)
        return SIZE_MAX;
    return static_cast<std::size_t>(std::count_if(in_core.begin(), in_core.end(),
                                                  [](unsigned char c) { return (c & 1) != 0; }));
}

TEST(LargeArray, ALargerRequestReusesTheKeptPages) {
    if (!large_block_cache_enabled())
        GTEST_SKIP() << "this build keeps no freed blocks";
    const std::size_t mib = std::size_t{1} << 20;
    const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    release_cached_memory();  // what earlier tests left would be glued in first
    // Two released blocks, with a live one between them that must not be disturbed.
    auto* small = new LargeVector<std::uint8_t>(6 * mib, 1);
    LargeVector<std::uint8_t> live(4 * mib, 5);
    auto* medium = new LargeVector<std::uint8_t>(10 * mib, 2);
    delete small;
    delete medium;
    for (int round = 0; round < 2; ++round) {
        // Larger than either kept block: its head is their 16 MiB of pages, already resident
        // before anything is written; the rest is not. The second round gets the glued block
        // back (it spans several kernel mappings) and must glue it again into a larger one.
        const std::size_t bytes = (round == 0 ? 30 : 40) * mib;
        LargeVector<std::uint8_t> big;
        big.reserve(bytes);
        ASSERT_TRUE(aligned(big.data()));
        const std::size_t kept = round == 0 ? 16 * mib : 30 * mib;
        EXPECT_EQ(resident_pages(big.data(), kept), kept / page);
        EXPECT_EQ(resident_pages(big.data() + kept, bytes - kept), 0u);
        big.assign(bytes, static_cast<std::uint8_t>(7 + round));
        EXPECT_TRUE(
            std::all_of(big.begin(), big.end(), [&](std::uint8_t x) { return x == 7 + round; }));
        EXPECT_TRUE(std::all_of(live.begin(), live.end(), [](std::uint8_t x) { return x == 5; }));
        if (round == 0) {
            // Keep only the 30 MiB block for round 1: a 2 MiB block could otherwise be left.
            LargeVector<std::uint8_t>().swap(big);
        }
    }
}
#endif

}  // namespace
}  // namespace pmc::codec
