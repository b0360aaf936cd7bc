#pragma once
// The process-wide cache behind LargeVector's large blocks (large_array.hpp), Linux only: freed
// blocks stay mapped and resident for the next large allocations. Separate from the allocator
// so that tests can drive a cache of their own, in every build: sanitizer builds keep no blocks
// in LargeVector (AddressSanitizer must see the arrays), but still build and test this class.

#include <cstddef>
#include <mutex>

namespace pmc::codec::detail {

#if defined(__linux__)

// A fresh 2 MiB-aligned anonymous mapping of `bytes` (a multiple of 2 MiB), marked for huge
// pages; nullptr when the kernel refuses it.
void* map_block(std::size_t bytes);

// Freed blocks kept for reuse, best fit first, up to `cap` bytes in all. A block is a 2 MiB-
// aligned anonymous mapping (or a part of one), so a larger block can be handed out in part
// and the rest kept. Thread-safe.
class BlockCache {
  public:
    explicit BlockCache(std::size_t cap) : m_cap(cap) {}
    BlockCache(const BlockCache&) = delete;
    BlockCache& operator=(const BlockCache&) = delete;
    ~BlockCache() { clear(); }

    // A kept block of at least `bytes`, or nullptr when there is none.
    void* take(std::size_t bytes);
    // Moves kept pages into the head of `fresh`, a new mapping of `bytes` that no kept block
    // was large enough for, largest blocks first. The kernel moves page-table entries, not
    // bytes, so pages already resident are reused instead of faulted in and cleared again;
    // only what the kept blocks cannot cover is left to be faulted in. Without this, a
    // workload whose arrays change size from pass to pass (an encode: every LOD is smaller; a
    // decode: every LOD is larger) misses the cache on nearly every large allocation.
    void fill(void* fresh, std::size_t bytes);
    // Keeps a freed block; over the cap, the largest blocks go back to the kernel first.
    void give(void* p, std::size_t bytes);
    // Hands every kept block back to the kernel.
    void clear();
    std::size_t kept_bytes() const;

  private:
    struct Block {
        void* start;
        std::size_t bytes;
    };
    static constexpr std::size_t k_slots = 64;

    void* take_head(std::size_t i, std::size_t bytes);
    static bool move_pages(void* src, char* dst, std::size_t bytes);

    const std::size_t m_cap;
    mutable std::mutex m_mutex;
    Block m_blocks[k_slots] = {};
    std::size_t m_count = 0;
    std::size_t m_cached = 0;
};

#endif

}  // namespace pmc::codec::detail
