#pragma once
// Storage for the codec's per-element arrays (halfedges, positions, marks), which reach
// hundreds of megabytes on meshes of millions of faces. Large blocks are aligned to 2 MiB and
// marked for transparent huge pages: the kernel then maps them 2 MiB at a time instead of
// faulting in 4 KiB pages one by one, which measured as a fifth of encode time on a
// 1M-face mesh (see the note on issue #4). Small blocks use the ordinary allocator. Contents
// and behaviour are exactly those of std::vector; only where the memory comes from differs.

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace pmc::codec {

inline constexpr std::size_t k_huge_page = std::size_t{2} << 20;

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
        if (bytes < 2 * k_huge_page)
            return std::allocator<T>().allocate(n);
        const std::size_t rounded = (bytes + k_huge_page - 1) / k_huge_page * k_huge_page;
        void* p = std::aligned_alloc(k_huge_page, rounded);
        if (p == nullptr)
            throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        (void)madvise(p, rounded, MADV_HUGEPAGE);  // a hint: failure just means 4 KiB pages
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (n * sizeof(T) < 2 * k_huge_page) {
            std::allocator<T>().deallocate(p, n);
            return;
        }
        std::free(p);
    }

    template <typename U>
    bool operator==(const LargeArrayAllocator<U>&) const noexcept {
        return true;
    }
};

template <typename T>
using LargeVector = std::vector<T, LargeArrayAllocator<T>>;

}  // namespace pmc::codec
