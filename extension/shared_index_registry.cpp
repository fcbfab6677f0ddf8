#include "shared_index_registry.h"

namespace posesketch {

SharedIndexRegistry& SharedIndexRegistry::process() {
    static SharedIndexRegistry* registry = new SharedIndexRegistry;
    return *registry;
}

std::shared_ptr<const LoadedIndex> SharedIndexRegistry::find_or_load(const SharedIndexKey& key, const Loader& load) {
    std::unique_lock<std::mutex> lock(mutex_);
    // Indexes no one holds any more leave their slots behind: few, swept here.
    for (auto it = slots_.begin(); it != slots_.end();)
        it = !it->second.loading && it->second.index.expired() && !(it->first == key) ? slots_.erase(it) : std::next(it);
    // Looked up again after every wait: while this thread waits, a sweep by
    // another may erase the slot once its load is done and let go.
    for (;;) {
        Slot& slot = slots_[key];
        if (auto held = slot.index.lock()) return held;
        if (!slot.loading) break;
        loaded_.wait(lock);
    }
    slots_[key].loading = true;  // a loading slot is never swept
    lock.unlock();
    std::shared_ptr<const LoadedIndex> index;
    try {
        index = load();
    } catch (...) {
        lock.lock();
        slots_[key].loading = false;
        loaded_.notify_all();
        throw;
    }
    lock.lock();
    Slot& slot = slots_[key];
    slot.index = index;
    slot.loading = false;
    loaded_.notify_all();
    return index;
}

std::size_t SharedIndexRegistry::held_count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (const auto& [key, slot] : slots_)
        if (!slot.index.expired()) ++n;
    return n;
}

}  // namespace posesketch
