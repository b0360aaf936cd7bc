#include "large_array.hpp"

#include <cstdlib>
#include <new>

#include "block_cache.hpp"
#include "pmc/codec/codec.hpp"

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

detail::BlockCache& cache() {
    // Never destroyed: blocks may be freed at exit, after static destructors have run.
    static auto* c = new detail::BlockCache(k_large_block_cache_bytes);
    return *c;
}

}  // namespace

void* allocate_large_block(std::size_t bytes) {
    if (void* p = cache().take(bytes))
        return p;
    void* p = detail::map_block(bytes);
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
