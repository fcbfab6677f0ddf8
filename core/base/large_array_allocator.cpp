// Large arrays mapped on their own, in huge pages where offered (large_array_allocator.h).
#include "base/large_array_allocator.h"

#include <cstdint>
#include <fstream>
#include <string>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace posesketch {

#if defined(__linux__) && defined(MADV_HUGEPAGE)

namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;

// Whole huge pages: a mapping's tail shorter than one would take 4 KiB pages,
// a fault each. At most one huge page more than asked, in arrays of at
// least kLargeArrayBytes, and held whole once touched. At 1M frames in the
// search bench (one connection, the 55 drawings' combination indexes built):
// 195 MB held and 38 faults in a first search of 67 to 81 ms; rounding a
// tail up only where that adds at most half the array, 161 MB, 989 faults
// and 96 to 101 ms; never, 138 MB, 3,365 faults and twice as slow.
std::size_t mapped_bytes(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

// Whether the kernel gives huge pages to a mapping that asks ("[always]" or
// "[madvise]"). Without them a mapping of its own would be faulted in 4 KiB
// at a time on every allocation, where malloc may reuse memory: the arrays
// then go through operator new as the small ones do. A build without file
// access does not read the setting and maps them anyway.
bool huge_pages_offered() {
#if defined(POSESKETCH_NO_FILE_ACCESS)
    return true;
#else
    static const bool offered = [] {
        std::ifstream file("/sys/kernel/mm/transparent_hugepage/enabled");
        std::string modes;
        std::getline(file, modes);
        return modes.find("[always]") != std::string::npos || modes.find("[madvise]") != std::string::npos;
    }();
    return offered;
#endif
}

bool mapped_on_its_own(std::size_t bytes) { return bytes >= kLargeArrayBytes && huge_pages_offered(); }

}  // namespace

bool large_arrays_in_huge_pages() { return huge_pages_offered(); }

void* large_alloc(std::size_t bytes) {
    if (!mapped_on_its_own(bytes)) return ::operator new(bytes);
    const std::size_t size = mapped_bytes(bytes);
    if (size < bytes || size + kHugePage < size) throw std::bad_alloc();
    // One huge page more than needed, then the unaligned ends given back:
    // the kernel aligns a mapping to 4 KiB only.
    void* raw = ::mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (start + kHugePage - 1) & ~std::uintptr_t(kHugePage - 1);
    if (aligned > start) ::munmap(raw, aligned - start);
    const std::uintptr_t end = start + size + kHugePage;
    if (end > aligned + size) ::munmap(reinterpret_cast<void*>(aligned + size), end - (aligned + size));
    // Advice only: without huge pages the mapping works with normal ones.
    ::madvise(reinterpret_cast<void*>(aligned), size, MADV_HUGEPAGE);
    return reinterpret_cast<void*>(aligned);
}

void large_free(void* p, std::size_t bytes) noexcept {
    if (!p) return;
    if (!mapped_on_its_own(bytes)) {
        ::operator delete(p);
        return;
    }
    ::munmap(p, mapped_bytes(bytes));
}

#else

bool large_arrays_in_huge_pages() { return false; }
void* large_alloc(std::size_t bytes) { return ::operator new(bytes); }
void large_free(void* p, std::size_t) noexcept { ::operator delete(p); }

#endif

}  // namespace posesketch
