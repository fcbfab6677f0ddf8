// The segments of a connection's main database held in memory for
// sketch_search (core/index/segment_index.h): one copy per database per process,
// shared by every connection and thread that reads the same committed state
// (shared_index_registry.h), read again only when the database changed.
//
// Each search reads the database's index stamp (posesketch_meta
// 'index_stamp', moved on by the schema's triggers with every change of the
// segments or the index settings) inside the read transaction it then runs
// in, so the index it searches belongs to the snapshot it reads: a state
// another connection has already loaded, or the one this connection loads
// now from that snapshot and offers to the others.
//
// A connection with a write transaction open on its main database neither
// takes nor offers a shared index: its own uncommitted rows are in what it
// reads, and no one else may see them. It loads its own, kept while its
// database stamp (database_stamp.h: data version and own change count) stays
// as it was.
// So does a connection to a database without a stamp (one written only by an
// older posesketch, until the next import or reindex adds it) or without a
// file (in memory, temporary).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "database_stamp.h"
#include "features/index_config.h"
#include "index/segment_index.h"
#include "shared_index_registry.h"
#include "sqlite_api.h"
#include "statement.h"

namespace posesketch {

// Every row of the segments table. Throws InconsistentIndex for a row that
// names no part, SqliteError when the table cannot be read. (A connection's
// first search loads from the index images instead when they are current:
// index_images.h.)
std::shared_ptr<const SegmentIndex> load_segment_index(sqlite3* db);

// Loads of a segment index from a database by any connection of this
// process, shared or not: what sharing saves is seen here.
std::uint64_t segment_index_loads();

class SegmentIndexCache {
public:
    explicit SegmentIndexCache(sqlite3* db) : db_(db) {}

    // Opens the read transaction the search runs in (kept until release())
    // and makes index() and config() current. Throws SchemaError when the
    // database has no posesketch schema.
    void acquire();
    void release();

    const SegmentIndex& index() const { return *held_->segments; }
    const IndexConfig& config() const { return held_->config; }
    // Moves on whenever what this connection reads of the database may have
    // changed: anything derived from it (clip details) must then be dropped.
    std::uint64_t generation() const { return generation_; }
    // Indexes this connection loaded itself (not found shared).
    std::uint64_t loads() const { return loads_; }
    // The index held is the process's shared one (acquired at least once).
    bool shared() const { return shared_key_.has_value(); }

private:
    std::shared_ptr<const LoadedIndex> load();

    sqlite3* db_;
    std::optional<Statement> snapshot_;
    std::optional<DatabaseFileId> file_;  // nullopt: no file to share by
    bool file_checked_ = false;
    std::shared_ptr<const LoadedIndex> held_;
    std::optional<SharedIndexKey> shared_key_;      // set when held_ is the shared one
    std::optional<DatabaseStamp> private_stamp_;    // set when held_ is this connection's own
    std::optional<DatabaseStamp> seen_;             // last state seen, for generation()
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
