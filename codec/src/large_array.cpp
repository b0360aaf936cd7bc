#include "large_array.hpp"

#include "pmc/codec/codec.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#if defined(__SANITIZE_ADDRESS__)
#define PMC_LARGE_BLOCK_CACHE 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PMC_LARGE_BLOCK_CACHE 0
#endif
#endif
#if !defined(PMC_LARGE_BLOCK_CACHE)
#if defined(__linux__)
#define PMC_LARGE_BLOCK_CACHE 1
#else
#define PMC_LARGE_BLOCK_CACHE 0
#endif
#endif

namespace pmc::codec {

#if PMC_LARGE_BLOCK_CACHE
namespace {

// Freed blocks kept for reuse, best fit first. A block is a 2 MiB-aligned anonymous mapping
// (or the tail of one), so a larger block can be handed out in part and the rest kept.
class BlockCache {
  public:
    // A kept block of at least `bytes`, or nullptr when there is none.
    void* take(std::size_t bytes) {
        std::lock_guard<std::mutex> lock(m_mutex);
        std::size_t best = k_slots;
        for (std::size_t i = 0; i < m_count; ++i) {
            if (m_blocks[i].bytes >= bytes &&
                (best == k_slots || m_blocks[i].bytes < m_blocks[best].bytes))
                best = i;
        }
        if (best == k_slots)
            return nullptr;
        return take_head(best, bytes);
    }

    // Moves kept pages into the head of `fresh`, a new mapping of `bytes` that has no block
    // large enough for it, largest blocks first. The kernel moves page-table entries, not
    // bytes, so pages already resident are reused instead of faulted in and cleared again;
    // only what the kept blocks cannot cover stays to be faulted in. Without this, a workload
    // whose arrays change size from pass to pass (an encode: every LOD is smaller; a decode:
    // every LOD is larger) misses the cache on nearly every large allocation.
    void fill(void* fresh, std::size_t bytes) {
        std::lock_guard<std::mutex> lock(m_mutex);
        char* const dst = static_cast<char*>(fresh);
        std::size_t filled = 0;
        while (filled < bytes && m_count > 0) {
            std::size_t largest = 0;
            for (std::size_t i = 1; i < m_count; ++i) {
                if (m_blocks[i].bytes > m_blocks[largest].bytes)
                    largest = i;
            }
            const std::size_t part = std::min(m_blocks[largest].bytes, bytes - filled);
            void* src = take_head(largest, part);
            if (!move_pages(src, dst + filled, part))
                return;  // the rest of `fresh` is faulted in as usual
            filled += part;
        }
    }

    void give(void* p, std::size_t bytes) {
        std::lock_guard<std::mutex> lock(m_mutex);
        // Over the cap (or out of slots), the largest blocks go back to the kernel first:
        // that frees the most memory for the fewest blocks lost to reuse.
        while (m_count > 0 && (m_count == k_slots || m_cached + bytes > k_cap)) {
            std::size_t largest = 0;
            for (std::size_t i = 1; i < m_count; ++i) {
                if (m_blocks[i].bytes > m_blocks[largest].bytes)
                    largest = i;
            }
            if (m_count < k_slots && m_blocks[largest].bytes < bytes)
                break;  // the new block is the largest: it is the one to unmap
            munmap(m_blocks[largest].start, m_blocks[largest].bytes);
            m_cached -= m_blocks[largest].bytes;
            m_blocks[largest] = m_blocks[--m_count];
        }
        if (m_count == k_slots || m_cached + bytes > k_cap) {
            munmap(p, bytes);
            return;
        }
        m_blocks[m_count++] = {p, bytes};
        m_cached += bytes;
    }

    void clear() {
        std::lock_guard<std::mutex> lock(m_mutex);
        for (std::size_t i = 0; i < m_count; ++i)
            munmap(m_blocks[i].start, m_blocks[i].bytes);
        m_count = 0;
        m_cached = 0;
    }

  private:
    // Hands out the first `bytes` of block `i`, keeping the rest. Called with the lock held.
    void* take_head(std::size_t i, std::size_t bytes) {
        Block& b = m_blocks[i];
        void* p = b.start;
        m_cached -= bytes;
        if (b.bytes == bytes) {
            b = m_blocks[--m_count];
        } else {
            b.start = static_cast<char*>(b.start) + bytes;
            b.bytes -= bytes;
        }
        return p;
    }

    // Moves the pages of [src, src + bytes) to [dst, dst + bytes), replacing what was mapped
    // there. A kept block can span several kernel mappings (blocks glued by fill() earlier),
    // and one mremap() cannot cross them, so a refused move is retried huge page by huge page:
    // every mapping boundary falls on one, since blocks are made of whole huge pages. On
    // failure, the pages not moved are unmapped (they are no longer kept).
    static bool move_pages(void* src, char* dst, std::size_t bytes) {
        constexpr int flags = MREMAP_MAYMOVE | MREMAP_FIXED;
        if (mremap(src, bytes, bytes, flags, dst) != MAP_FAILED)
            return true;
        char* from = static_cast<char*>(src);
        for (std::size_t done = 0; done < bytes; done += k_huge_page) {
            if (mremap(from + done, k_huge_page, k_huge_page, flags, dst + done) == MAP_FAILED) {
                munmap(from + done + k_huge_page, bytes - done - k_huge_page);
                munmap(from + done, k_huge_page);
                return false;
            }
        }
        return true;
    }

    struct Block {
        void* start;
        std::size_t bytes;
    };
    static constexpr std::size_t k_slots = 64;
    static constexpr std::size_t k_cap = k_large_block_cache_bytes;
    std::mutex m_mutex;
    Block m_blocks[k_slots] = {};
    std::size_t m_count = 0;
    std::size_t m_cached = 0;
};

BlockCache& cache() {
    static BlockCache* c = new BlockCache;  // never destroyed: blocks may be freed at exit
    return *c;
}

// A fresh 2 MiB-aligned mapping of `bytes` (a multiple of 2 MiB), marked for huge pages.
void* map_block(std::size_t bytes) {
    const std::size_t span = bytes + k_huge_page;
    void* raw = mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED)
        return nullptr;
    const auto base = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (base + k_huge_page - 1) / k_huge_page * k_huge_page;
    if (aligned > base)
        munmap(raw, aligned - base);
    const std::uintptr_t end = base + span;
    if (end > aligned + bytes)
        munmap(reinterpret_cast<void*>(aligned + bytes), end - (aligned + bytes));
    void* p = reinterpret_cast<void*>(aligned);
#if defined(MADV_HUGEPAGE)
    (void)madvise(p, bytes, MADV_HUGEPAGE);  // a hint: failure just means 4 KiB pages
#endif
    return p;
}

}  // namespace

void* allocate_large_block(std::size_t bytes) {
    if (void* p = cache().take(bytes))
        return p;
    void* p = map_block(bytes);
    if (p == nullptr)
        throw std::bad_alloc();
    cache().fill(p, bytes);
    return p;
}

void release_large_block(void* p, std::size_t bytes) noexcept {
    cache().give(p, bytes);
}

void release_cached_memory() noexcept {
    cache().clear();
}

bool large_block_cache_enabled() noexcept {
    return true;
}

#else

void* allocate_large_block(std::size_t bytes) {
    void* p = std::aligned_alloc(k_huge_page, bytes);
    if (p == nullptr)
        throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    (void)madvise(p, bytes, MADV_HUGEPAGE);  // a hint: failure just means 4 KiB pages
#endif
    return p;
}

void release_large_block(void* p, std::size_t) noexcept {
    std::free(p);
}

void release_cached_memory() noexcept {}

bool large_block_cache_enabled() noexcept {
    return false;
}

#endif

}  // namespace pmc::codec
