#pragma once
// Storage for the codec's per-element arrays (halfedges, positions, marks), which reach
// hundreds of megabytes on meshes of millions of faces. Large blocks are aligned to 2 MiB and
// marked for transparent huge pages: the kernel then maps them 2 MiB at a time instead of
// faulting in 4 KiB pages one by one, which measured as a fifth of encode time on a
// 1M-face mesh (see the note on issue #4). Small blocks use the ordinary allocator. Contents
// and behaviour are exactly those of std::vector; only where the memory comes from differs.
// Sanitizer builds take every block from the ordinary allocator, so that AddressSanitizer
// keeps guarding the arrays a hostile stream could make the decoder overrun.

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

namespace pmc::codec {

inline constexpr std::size_t k_huge_page = std::size_t{2} << 20;
// Blocks below this come from the ordinary allocator.
inline constexpr std::size_t k_small_limit = std::size_t{1} << 20;
// Freed large blocks, up to this many bytes in all, are kept (resident) for the next large
// allocations in the process, so an encode does not fault in afresh what the previous pass,
// or the previous mesh, just released. Measured on the 1M-face meshes of pmc bench: see the
// note on issue #4.
inline constexpr std::size_t k_large_block_cache_bytes = std::size_t{512} << 20;

// A 2 MiB-aligned block of `bytes` (a multiple of 2 MiB) marked for huge pages, taken from the
// process-wide cache (block_cache.hpp) when a kept block is large enough; otherwise a fresh
// mapping whose head is made of the kept blocks' pages, moved there by the kernel.
// release_large_block() gives it back to the cache; release_cached_memory() (codec.hpp)
// empties the cache. Thread-safe. Throws std::bad_alloc.
void* allocate_large_block(std::size_t bytes);
void release_large_block(void* p, std::size_t bytes) noexcept;
// Whether this build keeps freed blocks at all (not under sanitizers, Linux only).
bool large_block_cache_enabled() noexcept;

inline std::size_t large_block_bytes(std::size_t bytes) {
    return (bytes + k_huge_page - 1) / k_huge_page * k_huge_page;
}

template <typename T>
struct LargeArrayAllocator {
    using value_type = T;

    LargeArrayAllocator() = default;
    template <typename U>
    LargeArrayAllocator(const LargeArrayAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        if (n > SIZE_MAX / sizeof(T))
            throw std::bad_array_new_length();
        const std::size_t bytes = n * sizeof(T);
        if (bytes < k_small_limit)
            return std::allocator<T>().allocate(n);
        return static_cast<T*>(allocate_large_block(large_block_bytes(bytes)));
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (n * sizeof(T) < k_small_limit) {
            std::allocator<T>().deallocate(p, n);
            return;
        }
        release_large_block(p, large_block_bytes(n * sizeof(T)));
    }

    template <typename U>
    bool operator==(const LargeArrayAllocator<U>&) const noexcept {
        return true;
    }
};

template <typename T>
using LargeVector = std::vector<T, LargeArrayAllocator<T>>;

}  // namespace pmc::codec
