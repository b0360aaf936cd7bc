// The block cache behind LargeVector (block_cache.hpp), driven directly so that these run in
// every build, sanitizer builds included (where LargeVector itself keeps no blocks): best fit
// with splitting, the cap, and a miss that glues the kept pages into the new block.

#include <gtest/gtest.h>

#if defined(__linux__)

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "block_cache.hpp"
#include "large_array.hpp"
#include "pmc/codec/codec.hpp"

namespace pmc::codec::detail {
namespace {

constexpr std::size_t k_mib = std::size_t{1} << 20;

// A mapped block written with `fill` throughout (so it is resident), given to `cache`. Returns
// where it starts (nullptr, with a test failure, when the kernel refused the mapping).
char* kept_block(BlockCache& cache, std::size_t bytes, char fill) {
    auto* p = static_cast<char*>(map_block(bytes));
    if (p == nullptr) {
        ADD_FAILURE() << "mmap of " << bytes << " bytes failed";
        return nullptr;
    }
    std::memset(p, fill, bytes);
    cache.give(p, bytes);
    return p;
}

std::size_t resident_pages(const char* p, std::size_t bytes) {
    const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    std::vector<unsigned char> in_core((bytes + page - 1) / page);
    if (mincore(const_cast<char*>(p), bytes, in_core.data()) != 0)
        return SIZE_MAX;
    return static_cast<std::size_t>(std::count_if(in_core.begin(), in_core.end(),
                                                  [](unsigned char c) { return (c & 1) != 0; }));
}

bool aligned(const void* p) {
    return reinterpret_cast<std::uintptr_t>(p) % k_huge_page == 0;
}

bool all_equal(const char* p, std::size_t bytes, char value) {
    return std::all_of(p, p + bytes, [value](char c) { return c == value; });
}

TEST(BlockCache, BestFitSplitsTheBlockAndKeepsTheRest) {
    BlockCache cache(64 * k_mib);
    char* small = kept_block(cache, 4 * k_mib, 1);
    char* large = kept_block(cache, 8 * k_mib, 2);
    ASSERT_TRUE(small != nullptr && large != nullptr);
    EXPECT_EQ(cache.kept_bytes(), 12 * k_mib);
    // 6 MiB fits only the 8 MiB block: its head is handed out, its last 2 MiB kept.
    auto* six = static_cast<char*>(cache.take(6 * k_mib));
    EXPECT_EQ(six, large);
    EXPECT_EQ(cache.kept_bytes(), 6 * k_mib);
    // 2 MiB: the best fit is that 2 MiB tail, not the 4 MiB block.
    auto* two = static_cast<char*>(cache.take(2 * k_mib));
    EXPECT_EQ(two, large + 6 * k_mib);
    EXPECT_EQ(cache.take(6 * k_mib), nullptr);  // only the 4 MiB block is left
    EXPECT_EQ(cache.take(4 * k_mib), small);
    EXPECT_EQ(cache.kept_bytes(), 0u);
    munmap(large, 8 * k_mib);
    munmap(small, 4 * k_mib);
}

TEST(BlockCache, OverTheCapTheLargestBlocksGoBackFirst) {
    BlockCache cache(8 * k_mib);
    ASSERT_NE(kept_block(cache, 6 * k_mib, 1), nullptr);
    // 10 MiB would exceed the cap: the 6 MiB block is unmapped.
    ASSERT_NE(kept_block(cache, 4 * k_mib, 2), nullptr);
    EXPECT_EQ(cache.kept_bytes(), 4 * k_mib);
    EXPECT_EQ(cache.take(6 * k_mib), nullptr);
    // Larger than the cap on its own: unmapped at once.
    ASSERT_NE(kept_block(cache, 10 * k_mib, 3), nullptr);
    EXPECT_EQ(cache.kept_bytes(), 4 * k_mib);
    cache.clear();
    EXPECT_EQ(cache.kept_bytes(), 0u);
    EXPECT_EQ(cache.take(2 * k_mib), nullptr);
}

TEST(BlockCache, AMissGluesTheKeptPagesIntoTheNewBlock) {
    BlockCache cache(256 * k_mib);
    ASSERT_NE(kept_block(cache, 6 * k_mib, 1), nullptr);
    ASSERT_NE(kept_block(cache, 10 * k_mib, 2), nullptr);
    ASSERT_EQ(cache.take(30 * k_mib), nullptr);
    auto* glued = static_cast<char*>(map_block(30 * k_mib));
    ASSERT_NE(glued, nullptr);
    cache.fill(glued, 30 * k_mib);
    EXPECT_EQ(cache.kept_bytes(), 0u);
    // The pages moved, largest block first, contents and all; the rest is not faulted in.
    const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    EXPECT_EQ(resident_pages(glued, 16 * k_mib), 16 * k_mib / page);
    EXPECT_EQ(resident_pages(glued + 16 * k_mib, 14 * k_mib), 0u);
    EXPECT_TRUE(all_equal(glued, 10 * k_mib, 2));
    EXPECT_TRUE(all_equal(glued + 10 * k_mib, 6 * k_mib, 1));
    // The glued block spans several kernel mappings; gluing it again into a larger block must
    // still move every page (one mremap cannot cross mappings).
    std::memset(glued, 5, 30 * k_mib);
    cache.give(glued, 30 * k_mib);
    auto* larger = static_cast<char*>(map_block(40 * k_mib));
    ASSERT_NE(larger, nullptr);
    cache.fill(larger, 40 * k_mib);
    EXPECT_EQ(cache.kept_bytes(), 0u);
    EXPECT_EQ(resident_pages(larger, 30 * k_mib), 30 * k_mib / page);
    EXPECT_TRUE(all_equal(larger, 30 * k_mib, 5));
    std::memset(larger, 6, 40 * k_mib);  // the whole block is usable
    EXPECT_TRUE(all_equal(larger, 40 * k_mib, 6));
    munmap(larger, 40 * k_mib);
}

TEST(BlockCache, AFillLargerThanWhatIsKeptTakesPartOfABlock) {
    BlockCache cache(64 * k_mib);
    char* twelve = kept_block(cache, 12 * k_mib, 3);
    ASSERT_NE(twelve, nullptr);
    auto* eight = static_cast<char*>(map_block(8 * k_mib));
    ASSERT_NE(eight, nullptr);
    // fill() is only called after a miss, but must also cope with a kept block larger than
    // the request: it moves what is needed and keeps the rest.
    cache.fill(eight, 8 * k_mib);
    EXPECT_EQ(cache.kept_bytes(), 4 * k_mib);
    EXPECT_TRUE(all_equal(eight, 8 * k_mib, 3));
    EXPECT_EQ(cache.take(4 * k_mib), twelve + 8 * k_mib);
    munmap(eight, 8 * k_mib);
    munmap(twelve + 8 * k_mib, 4 * k_mib);
}

// The same through LargeVector, where the cache is compiled in (not under sanitizers).
TEST(LargeArray, ALargerRequestReusesTheKeptPages) {
    if (!large_block_cache_enabled())
        GTEST_SKIP() << "this build keeps no freed blocks";
    const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    release_cached_memory();  // what earlier tests left would be glued in first
    // Two released blocks, with a live one between them that must not be disturbed.
    auto* small = new LargeVector<std::uint8_t>(6 * k_mib, 1);
    LargeVector<std::uint8_t> live(4 * k_mib, 5);
    auto* medium = new LargeVector<std::uint8_t>(10 * k_mib, 2);
    delete small;
    delete medium;
    for (int round = 0; round < 2; ++round) {
        // Larger than either kept block: its head is their 16 MiB of pages, already resident
        // before anything is written; the rest is not. The second round gets the glued block
        // back (it spans several kernel mappings) and must glue it again into a larger one.
        const std::size_t bytes = (round == 0 ? 30 : 40) * k_mib;
        LargeVector<std::uint8_t> big;
        big.reserve(bytes);
        ASSERT_TRUE(aligned(big.data()));
        const std::size_t kept = round == 0 ? 16 * k_mib : 30 * k_mib;
        EXPECT_EQ(resident_pages(reinterpret_cast<const char*>(big.data()), kept), kept / page);
        EXPECT_EQ(resident_pages(reinterpret_cast<const char*>(big.data()) + kept, bytes - kept),
                  0u);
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

TEST(LargeArray, ReleaseCachedMemoryHandsTheKeptBlocksBack) {
    if (!large_block_cache_enabled())
        GTEST_SKIP() << "this build keeps no freed blocks";
    release_cached_memory();
    { LargeVector<std::uint8_t> used(8 * k_mib, 1); }  // kept, resident
    release_cached_memory();
    // Nothing is kept any more: the same request gets fresh pages, none of them resident.
    LargeVector<std::uint8_t> fresh;
    fresh.reserve(8 * k_mib);
    EXPECT_EQ(resident_pages(reinterpret_cast<const char*>(fresh.data()), 8 * k_mib), 0u);
}

}  // namespace
}  // namespace pmc::codec::detail

#endif
