// LargeArrayAllocator: arrays below and above kLargeArrayBytes hold what is
// written to them through growth, copies and reuse; large ones start at a
// huge page boundary where the kernel offers huge pages; assign() still
// zeroes what it is asked to.
#include "base/large_array_allocator.h"

#include <cstdint>
#include <numeric>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

TEST(LargeArrayAllocator, ArraysOfEverySizeHoldWhatIsWritten) {
    for (std::size_t n : {std::size_t(1), std::size_t(1000), kLargeArrayBytes / 4 - 1, kLargeArrayBytes / 4,
                          std::size_t(3) << 20}) {
        LargeArray<std::uint32_t> a(n);  // not zeroed: written whole next
        std::iota(a.begin(), a.end(), 7u);
        for (std::size_t i = 0; i < n; i += 997) ASSERT_EQ(a[i], 7u + i) << n;
        ASSERT_EQ(a.back(), 7u + (n - 1));
        const LargeArray<std::uint32_t> copy = a;
        EXPECT_EQ(copy, a);
    }
}

TEST(LargeArrayAllocator, GrowingAcrossTheThresholdKeepsTheElements) {
    LargeArray<std::uint64_t> a;
    const std::size_t n = 3 * kLargeArrayBytes / sizeof(std::uint64_t);
    for (std::size_t i = 0; i < n; ++i) a.push_back(i * 3);
    ASSERT_EQ(a.size(), n);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(a[i], i * 3);
}

TEST(LargeArrayAllocator, LargeArraysStartAtAHugePageWhereTheKernelOffersThem) {
    if (!large_arrays_in_huge_pages()) GTEST_SKIP() << "no transparent huge pages here: large arrays use operator new";
    LargeArray<std::uint8_t> a(5 * kLargeArrayBytes / 2);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a.data()) % (std::uintptr_t(2) << 20), 0u);
    a.back() = 1;  // the end is mapped
    EXPECT_EQ(a.back(), 1);
}

TEST(LargeArrayAllocator, AssignZeroesReusedMemory) {
    const std::size_t n = 2 * kLargeArrayBytes;
    for (int round = 0; round < 3; ++round) {
        LargeArray<std::uint8_t> a(n);
        std::fill(a.begin(), a.end(), std::uint8_t(0xab));
        a.assign(n, 0);
        for (std::size_t i = 0; i < n; i += 4093) ASSERT_EQ(a[i], 0) << i;
        LargeArray<std::uint8_t> small(100);
        std::fill(small.begin(), small.end(), std::uint8_t(0xcd));
        small.assign(100, 0);
        for (std::uint8_t v : small) ASSERT_EQ(v, 0);
    }
}

}  // namespace
}  // namespace posesketch
