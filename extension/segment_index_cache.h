// The segments of a connection's main database held in memory for
// sketch_search (core/segment_index.h), read once and reused until the
// database changes.
//
// A change is seen through the database's stamp (database_stamp.h), read
// while a statement holds the read transaction the search then runs in, so
// that the segments read belong to the same snapshot as the stamp checked.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "database_stamp.h"
#include "index_config.h"
#include "segment_index.h"
#include "sqlite_api.h"
#include "statement.h"

namespace posesketch {

// Every row of the segments table. Throws std::runtime_error for a row that
// names no part, SqliteError when the table cannot be read.
std::shared_ptr<const SegmentIndex> load_segment_index(sqlite3* db);

class SegmentIndexCache {
public:
    explicit SegmentIndexCache(sqlite3* db) : db_(db) {}

    // Opens the read transaction the search runs in (kept until release())
    // and makes index() and config() current. Throws SchemaError when the
    // database has no posesketch schema.
    void acquire();
    void release();

    const SegmentIndex& index() const { return *index_; }
    const IndexConfig& config() const { return config_; }
    // Bumped on every reload: anything derived from the database (clip
    // details) must be dropped when it changes.
    std::uint64_t generation() const { return generation_; }
    std::uint64_t loads() const { return loads_; }

private:
    sqlite3* db_;
    std::optional<Statement> snapshot_;
    std::optional<DatabaseStamp> stamp_;
    std::shared_ptr<const SegmentIndex> index_;
    IndexConfig config_;
    std::uint64_t generation_ = 0;
    std::uint64_t loads_ = 0;
};

// Holds a cache acquired for one scope.
class AcquiredIndex {
public:
    explicit AcquiredIndex(SegmentIndexCache& cache) : cache_(cache) { cache_.acquire(); }
    ~AcquiredIndex() { cache_.release(); }
    AcquiredIndex(const AcquiredIndex&) = delete;
    AcquiredIndex& operator=(const AcquiredIndex&) = delete;

private:
    SegmentIndexCache& cache_;
};

}  // namespace posesketch
