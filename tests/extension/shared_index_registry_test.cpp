// SharedIndexRegistry on its own: one load per key however many threads ask
// at once, a failed load left to the next asker, an index no one holds let go
// and loaded again, keys apart by file and by stamp.
#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "shared_index_registry.h"

namespace posesketch {
namespace {

// Keys of a file no test database has, so that other tests' indexes never mix in.
SharedIndexKey key(std::int64_t stamp, std::uint64_t inode = 1) { return {{~0ull, inode}, stamp}; }

std::shared_ptr<const LoadedIndex> empty_index() {
    auto segments = std::make_shared<SegmentIndex>();
    segments->finish();
    auto loaded = std::make_shared<LoadedIndex>();
    loaded->segments = segments;
    return loaded;
}

// A loader that counts its calls.
struct CountingLoader {
    int loads = 0;
    SharedIndexRegistry::Loader loader() {
        return [this] {
            ++loads;
            return empty_index();
        };
    }
};

TEST(SharedIndexRegistry, ThreadsAskingAtOnceShareOneLoad) {
    auto& registry = SharedIndexRegistry::process();
    std::atomic<int> loads{0};
    std::vector<std::shared_ptr<const LoadedIndex>> got(8);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < got.size(); ++i)
        threads.emplace_back([&, i] {
            got[i] = registry.find_or_load(key(1), [&] {
                ++loads;
                // Slow enough that every other thread asks while it runs.
                std::this_thread::sleep_for(std::chrono::milliseconds(200));
                return empty_index();
            });
        });
    for (auto& t : threads) t.join();
    EXPECT_EQ(loads.load(), 1);
    for (const auto& index : got) EXPECT_EQ(index, got[0]);
}

TEST(SharedIndexRegistry, AFailedLoadIsLeftToTheNextAsker) {
    auto& registry = SharedIndexRegistry::process();
    EXPECT_THROW(registry.find_or_load(key(2), []() -> std::shared_ptr<const LoadedIndex> {
        throw std::runtime_error("disk on fire");
    }),
                 std::runtime_error);
    CountingLoader counting;
    const auto index = registry.find_or_load(key(2), counting.loader());
    EXPECT_EQ(counting.loads, 1);
    EXPECT_NE(index, nullptr);
}

TEST(SharedIndexRegistry, AnIndexNoOneHoldsIsLetGoAndLoadedAgain) {
    auto& registry = SharedIndexRegistry::process();
    CountingLoader counting;
    const auto load = counting.loader();
    const std::size_t held_before = registry.held_count();
    auto first = registry.find_or_load(key(3), load);
    std::weak_ptr<const LoadedIndex> watch = first;
    EXPECT_EQ(registry.find_or_load(key(3), load), first);
    EXPECT_EQ(registry.held_count(), held_before + 1);
    first.reset();
    EXPECT_TRUE(watch.expired());  // the registry itself keeps nothing alive
    EXPECT_EQ(registry.held_count(), held_before);
    registry.find_or_load(key(3), load);
    EXPECT_EQ(counting.loads, 2);
}

TEST(SharedIndexRegistry, KeysDifferByFileAndByStamp) {
    auto& registry = SharedIndexRegistry::process();
    CountingLoader counting;
    const auto load = counting.loader();
    const auto a = registry.find_or_load(key(4, 1), load);
    const auto b = registry.find_or_load(key(5, 1), load);
    const auto c = registry.find_or_load(key(4, 2), load);
    EXPECT_EQ(counting.loads, 3);
    EXPECT_NE(a, b);
    EXPECT_NE(a, c);
    EXPECT_EQ(registry.find_or_load(key(4, 1), load), a);
    EXPECT_EQ(counting.loads, 3);
}

}  // namespace
}  // namespace posesketch
