#include "segment_index_cache.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "database.h"
#include "frame_encoding.h"

namespace posesketch {

std::shared_ptr<const SegmentIndex> load_segment_index(sqlite3* db) {
    auto index = std::make_shared<SegmentIndex>();
    Statement rows(db, "SELECT part, key, clip_id, start_frame, end_frame, directions FROM segments");
    std::vector<std::uint16_t> directions;
    while (rows.step()) {
        const std::int64_t part = rows.column_int64(0);
        if (part < 0 || part >= kPartCount) {
            const std::int64_t clip = rows.column_int64(2);
            rows.reset();
            throw std::runtime_error("index is inconsistent: a segment of clip " + std::to_string(clip) +
                                     " has part " + std::to_string(part) + "; rebuild the index");
        }
        const std::int64_t clip = rows.column_int64(2);
        const long start = static_cast<long>(rows.column_int64(3)), end = static_cast<long>(rows.column_int64(4));
        // Two direction cells a frame; anything else would misplace every bound.
        const long bytes = static_cast<long>(rows.column_bytes(5));
        if (end >= start && bytes != 4 * (end - start + 1)) {
            rows.reset();
            throw std::runtime_error("index is inconsistent: a segment of clip " + std::to_string(clip) + " (frames " +
                                     std::to_string(start) + ".." + std::to_string(end) + ") has " +
                                     std::to_string(bytes) + " bytes of directions, not " +
                                     std::to_string(4 * (end - start + 1)) + "; rebuild the index");
        }
        decode_direction_cells(rows.column_blob(5), static_cast<std::size_t>(bytes), directions);
        index->add(static_cast<Part>(part), rows.column_int64(1), clip, start, end, directions.data());
    }
    index->finish();
    return index;
}

void SegmentIndexCache::acquire() {
    if (!snapshot_) {
        check_schema(db_);  // the clear message for a database without the tables
        // Always one row, so that the read transaction stays open until release().
        snapshot_.emplace(db_, "SELECT (SELECT value FROM posesketch_meta WHERE key = 'index_config')", true);
    }
    if (!snapshot_->step()) throw std::logic_error("segment index snapshot statement returned no row");
    try {
        // Without a data version nothing tells a change: the cache is never trusted.
        const std::optional<DatabaseStamp> now = DatabaseStamp::now(db_);
        if (index_ && now && stamp_ && *stamp_ == *now) return;
        check_schema(db_);
        IndexConfig config = read_index_config(db_);
        index_ = load_segment_index(db_);
        config_ = config;
        stamp_ = now;
        ++generation_;
        ++loads_;
    } catch (...) {
        index_.reset();
        stamp_.reset();
        snapshot_->reset();
        throw;
    }
}

void SegmentIndexCache::release() {
    if (snapshot_) snapshot_->reset();
}

}  // namespace posesketch
