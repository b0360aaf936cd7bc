#include "block_cache.hpp"

#if defined(__linux__)

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>

#include "large_array.hpp"

namespace pmc::codec::detail {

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

void* BlockCache::take(std::size_t bytes) {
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

void BlockCache::fill(void* fresh, std::size_t bytes) {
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

void BlockCache::give(void* p, std::size_t bytes) {
    std::lock_guard<std::mutex> lock(m_mutex);
    // Over the cap (or out of slots), the largest blocks go back to the kernel first: that
    // frees the most memory for the fewest blocks lost to reuse.
    while (m_count > 0 && (m_count == k_slots || m_cached + bytes > m_cap)) {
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
    if (m_count == k_slots || m_cached + bytes > m_cap) {
        munmap(p, bytes);
        return;
    }
    m_blocks[m_count++] = {p, bytes};
    m_cached += bytes;
}

void BlockCache::clear() {
    std::lock_guard<std::mutex> lock(m_mutex);
    for (std::size_t i = 0; i < m_count; ++i)
        munmap(m_blocks[i].start, m_blocks[i].bytes);
    m_count = 0;
    m_cached = 0;
}

std::size_t BlockCache::kept_bytes() const {
    std::lock_guard<std::mutex> lock(m_mutex);
    return m_cached;
}

// Hands out the first `bytes` of block `i`, keeping the rest. Called with the lock held.
void* BlockCache::take_head(std::size_t i, std::size_t bytes) {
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

// Moves the pages of [src, src + bytes) to [dst, dst + bytes), replacing what was mapped there.
// A kept block can span several kernel mappings (blocks glued by fill() earlier), and one
// mremap() cannot cross them, so a refused move is retried huge page by huge page: every
// mapping boundary falls on one, since blocks are made of whole huge pages. On failure, the
// pages not moved are unmapped (they are no longer kept).
bool BlockCache::move_pages(void* src, char* dst, std::size_t bytes) {
    constexpr int flags = MREMAP_MAYMOVE | MREMAP_FIXED;
    if (mremap(src, bytes, bytes, flags, dst) != MAP_FAILED)
        return true;
    char* from = static_cast<char*>(src);
    for (std::size_t done = 0; done < bytes; done += k_huge_page) {
        if (mremap(from + done, k_huge_page, k_huge_page, flags, dst + done) == MAP_FAILED) {
            if (bytes - done > k_huge_page)
                munmap(from + done + k_huge_page, bytes - done - k_huge_page);
            munmap(from + done, k_huge_page);
            return false;
        }
    }
    return true;
}

}  // namespace pmc::codec::detail

#endif
