// The allocator of the in-memory index's large arrays (docs/search-bench.md,
// "Cold start"): a new connection's first search fills tens of megabytes of
// them, once, and frees them with the index.
//
// Two things made that cost more than the work itself. Through malloc, an
// array of megabytes comes either from memory the process freed before (an
// earlier connection's index) or fresh from the kernel, page by page, a page
// fault a 4 KiB page; which one depends on malloc's thresholds and on what
// was freed before, so a process that opens a connection per request saw its
// first search take 90 or 200 ms, at random. And value-initialised arrays
// (vector::resize, assign(n, 0)) were zeroed and then overwritten.
//
// So an array of at least kLargeArrayBytes is mapped straight from the kernel
// at a 2 MiB boundary and advised into transparent huge pages (Linux's
// MADV_HUGEPAGE; the default "madvise" mode gives them only to memory that
// asks), its tail rounded up to a whole huge page: one fault and one page
// clear per 2 MiB instead of 512 (at the price of memory: up to a huge page
// more an array, large_array_allocator.cpp), the
// same cost whatever the process freed before, and unmapped when freed, so
// nothing lingers. Smaller arrays go through operator new as before, and so
// do large ones where the kernel offers no huge pages (not Linux, or
// transparent huge pages "never"): mapped on their own, they would then be
// faulted in 4 KiB at a time on every allocation.
//
// And construct() without arguments default-initialises: a vector<T,
// LargeArrayAllocator<T>>'s resize(n) leaves trivial elements unwritten (the
// kernel's pages are zero anyway; reused ones are not), for arrays that are
// written whole right after. Code that needs zeros says so (assign(n, 0)).
#pragma once

#include <cstddef>
#include <new>
#include <utility>
#include <vector>

namespace posesketch {

// Arrays from this size on are mapped on their own (huge pages).
constexpr std::size_t kLargeArrayBytes = std::size_t(1) << 20;

// Whether arrays of kLargeArrayBytes and more are mapped on their own in
// huge pages here (read once from the kernel's settings).
bool large_arrays_in_huge_pages();

// Raw memory of at least `bytes`, aligned for any type; large_free with the
// same size gives it back.
void* large_alloc(std::size_t bytes);
void large_free(void* p, std::size_t bytes) noexcept;

template <class T>
struct LargeArrayAllocator {
    using value_type = T;

    LargeArrayAllocator() noexcept = default;
    template <class U>
    LargeArrayAllocator(const LargeArrayAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
        return static_cast<T*>(large_alloc(n * sizeof(T)));
    }
    void deallocate(T* p, std::size_t n) noexcept { large_free(p, n * sizeof(T)); }

    // Default-initialises: no zero fill for an element about to be written.
    template <class U>
    void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U)) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }

    template <class U>
    bool operator==(const LargeArrayAllocator<U>&) const noexcept { return true; }
    template <class U>
    bool operator!=(const LargeArrayAllocator<U>&) const noexcept { return false; }
};

// A vector of the index's large arrays.
template <class T>
using LargeArray = std::vector<T, LargeArrayAllocator<T>>;

}  // namespace posesketch
