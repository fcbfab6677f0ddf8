// The segments of each database held in memory once per process, whatever
// the number of connections and threads reading it (a server's workers, a
// web application's connection pool): 144 MB at 1M frames, 839 MB at 10M, so
// a copy per connection would multiply a server's memory by its threads.
//
// An index is known by the database file it came from (device and inode) and
// the database's index stamp (posesketch_meta 'index_stamp', which the
// schema's triggers move on with every committed change of the segments or
// the index settings): two connections that read the same stamp from the same
// file read the same index. The registry only points at the indexes
// (std::weak_ptr): the connections hold them, and an index is freed when the
// last connection holding it lets it go. A file's identity cannot be reused
// while an index of it is held, since its holder keeps the file open.
//
// Only committed states are shared: segment_index_cache.h never asks for a
// stamp read inside a write transaction, whose rows another connection cannot
// see and whose stamp a rollback may give to other rows later.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

#include "features/index_config.h"
#include "index/segment_index.h"

namespace posesketch {

// An index with the settings it was built with: what a search needs.
struct LoadedIndex {
    std::shared_ptr<const SegmentIndex> segments;
    IndexConfig config;
};

struct DatabaseFileId {
    std::uint64_t device = 0;
    std::uint64_t inode = 0;
    bool operator==(const DatabaseFileId& o) const { return device == o.device && inode == o.inode; }
};

struct SharedIndexKey {
    DatabaseFileId file;
    std::int64_t stamp = 0;
    bool operator==(const SharedIndexKey& o) const { return file == o.file && stamp == o.stamp; }
    bool operator<(const SharedIndexKey& o) const {
        return std::tie(file.device, file.inode, stamp) < std::tie(o.file.device, o.file.inode, o.stamp);
    }
};

class SharedIndexRegistry {
public:
    using Loader = std::function<std::shared_ptr<const LoadedIndex>()>;

    // The one of this process, never destroyed (connections may still search
    // while static objects are destroyed at exit).
    static SharedIndexRegistry& process();

    // The index of `key` that some connection holds, else what load()
    // returns, which then becomes the one for `key`. One load per key at a
    // time: a thread that asks while another loads waits for that load
    // instead of making a second copy; if the load fails, it loads itself.
    // No lock is held while load() runs. Whatever load() throws is thrown.
    std::shared_ptr<const LoadedIndex> find_or_load(const SharedIndexKey& key, const Loader& load);

    // Keys whose index is held by some connection.
    std::size_t held_count() const;

private:
    SharedIndexRegistry() = default;

    struct Slot {
        std::weak_ptr<const LoadedIndex> index;
        bool loading = false;
    };

    mutable std::mutex mutex_;
    std::condition_variable loaded_;
    std::map<SharedIndexKey, Slot> slots_;
};

}  // namespace posesketch
