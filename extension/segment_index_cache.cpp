#include "segment_index_cache.h"

#include <sys/stat.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "database.h"
#include "features/frame_encoding.h"
#include "index/inconsistent_index.h"
#include "index_images.h"
#include "sql_text.h"

namespace posesketch {

namespace {

std::atomic<std::uint64_t> index_loads{0};

// The main database's file, by device and inode: the same file under another
// name (a link, a relative path) is the same database. Read once per
// connection, near its first search; nullopt for a database in memory.
std::optional<DatabaseFileId> main_file_id(sqlite3* db) {
    const char* name = sqlite3_db_filename(db, "main");
    if (!name || !*name) return std::nullopt;
    struct stat st {};
    if (::stat(name, &st) != 0) return std::nullopt;
    return DatabaseFileId{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}

}  // namespace

std::shared_ptr<const SegmentIndex> load_segment_index(sqlite3* db) {
    auto index = std::make_shared<SegmentIndex>();
    Statement rows(db, sql::kAllSegments);
    std::vector<std::uint16_t> directions;
    while (rows.step()) {
        const std::int64_t part = rows.column_int64(0);
        if (part < 0 || part >= kPartCount) {
            const std::int64_t clip = rows.column_int64(2);
            rows.reset();
            throw InconsistentIndex("index is inconsistent: a segment of clip " + std::to_string(clip) + " has part " +
                                    std::to_string(part));
        }
        const std::int64_t clip = rows.column_int64(2);
        // Checked before any arithmetic on them: a tampered row (an end frame
        // near 2^31 or 2^63) would overflow it.
        const std::int64_t start = rows.column_int64(3), end = rows.column_int64(4);
        if (start < 0 || end < start || end > kMaxFrameNumber) {
            rows.reset();
            throw InconsistentIndex("index is inconsistent: a " + std::string(part_name(static_cast<Part>(part))) +
                                    " segment of clip " + std::to_string(clip) + " has frames " +
                                    std::to_string(start) + ".." + std::to_string(end) + " (a segment runs from 0 <= " +
                                    "start <= end <= " + std::to_string(kMaxFrameNumber) + ")");
        }
        // Two direction cells a frame; anything else would misplace every bound.
        const std::int64_t bytes = rows.column_bytes(5);
        if (bytes != 4 * (end - start + 1)) {
            rows.reset();
            throw InconsistentIndex("index is inconsistent: a segment of clip " + std::to_string(clip) + " (frames " +
                                    std::to_string(start) + ".." + std::to_string(end) + ") has " +
                                    std::to_string(bytes) + " bytes of directions, not " +
                                    std::to_string(4 * (end - start + 1)));
        }
        decode_direction_cells(rows.column_blob(5), static_cast<std::size_t>(bytes), directions);
        index->add(static_cast<Part>(part), rows.column_int64(1), clip, static_cast<long>(start), static_cast<long>(end),
                   directions.data());
    }
    index->finish();
    return index;
}

std::uint64_t segment_index_loads() { return index_loads.load(std::memory_order_relaxed); }

std::shared_ptr<const LoadedIndex> SegmentIndexCache::load() {
    check_schema(db_);
    auto loaded = std::make_shared<LoadedIndex>();
    loaded->config = read_index_config(db_);
    // The images when they are current and whole, else every segment row.
    loaded->segments = load_index_from_images(db_);
    if (!loaded->segments) loaded->segments = load_segment_index(db_);
    ++loads_;
    index_loads.fetch_add(1, std::memory_order_relaxed);
    return loaded;
}

void SegmentIndexCache::acquire() {
    if (!snapshot_) {
        check_schema(db_);  // the clear message for a database without the tables
        // Always one row, so that the read transaction stays open until release().
        snapshot_.emplace(db_, sql::kReadIndexStamp, true);
    }
    if (!file_checked_) {
        file_ = main_file_id(db_);
        file_checked_ = true;
    }
    if (!snapshot_->step()) throw std::logic_error("segment index snapshot statement returned no row");
    try {
        // Without a data version nothing tells a change: no own copy is ever trusted.
        const std::optional<DatabaseStamp> now = DatabaseStamp::now(db_);
        if (!now || !seen_ || !(*seen_ == *now)) ++generation_;
        seen_ = now;

        const bool writing = sqlite3_txn_state(db_, "main") == SQLITE_TXN_WRITE;
        const bool stamped = sqlite3_column_type(snapshot_->get(), 0) == SQLITE_INTEGER;
        if (stamped && !writing && file_) {
            const SharedIndexKey key{*file_, snapshot_->column_int64(0)};
            if (held_ && shared_key_ == key) return;
            held_ = SharedIndexRegistry::process().find_or_load(key, [this] { return load(); });
            shared_key_ = key;
            private_stamp_.reset();
            ++generation_;
            return;
        }
        if (held_ && now && private_stamp_ && *private_stamp_ == *now) return;
        held_.reset();  // let a shared one go before loading another
        shared_key_.reset();
        held_ = load();
        private_stamp_ = now;
        ++generation_;
    } catch (...) {
        held_.reset();
        shared_key_.reset();
        private_stamp_.reset();
        snapshot_->reset();
        throw;
    }
}

void SegmentIndexCache::release() {
    if (snapshot_) snapshot_->reset();
}

}  // namespace posesketch
