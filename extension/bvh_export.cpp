#include "bvh_export.h"

#include <memory>
#include <sstream>

#include "bvh/bvh_writer.h"
#include "database.h"
#include "features/frame_encoding.h"
#include "sql_text.h"
#include "sql_translation.h"
#include "statement.h"
#include "stored_clip.h"

namespace posesketch {

long write_clip_bvh(sqlite3* db, std::int64_t clip_id, const std::optional<FrameRange>& range, std::ostream& out) {
    return write_clip_bvh(db, load_clip(db, clip_id), range, out);
}

long write_clip_bvh(sqlite3* db, const StoredClip& clip, const std::optional<FrameRange>& range, std::ostream& out) {
    const std::int64_t clip_id = clip.clip_id;
    long first = 0, last = clip.frame_count - 1;
    if (range) {
        clip.check_range(range->first, range->last);
        first = range->first;
        last = range->last;
    }
    const long count = last - first + 1;
    write_bvh_header(out, clip.skeleton, count, clip.frame_time);
    Statement frames(db, sql::kFramesOfClipBetween);
    frames.bind(1, clip_id).bind(2, static_cast<std::int64_t>(first)).bind(3, static_cast<std::int64_t>(last));
    long expected = first;
    while (frames.step()) {
        // A gap would shift every later frame onto the wrong time.
        if (frames.column_int64(0) != expected) {
            frames.reset();
            break;
        }
        const std::vector<double> values = decode_channels(frames.column_blob(1), frames.column_bytes(1));
        if (static_cast<long>(values.size()) != clip.skeleton.channel_count)
            throw std::runtime_error(clip.label() + " frame " + std::to_string(expected) + " holds " +
                                     std::to_string(values.size()) + " channel values, its skeleton has " +
                                     std::to_string(clip.skeleton.channel_count));
        write_bvh_frame(out, values.data(), static_cast<int>(values.size()));
        ++expected;
    }
    if (expected != last + 1)
        throw std::runtime_error(clip.label() + " has no stored row for frame " + std::to_string(expected));
    return count;
}

namespace {

constexpr const char* kName = "bvh_export";

// bvh_export(clip_id [, first_frame, last_frame]): the BVH text; NULL when
// any argument is NULL.
void bvh_export(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
    run_function(ctx, kName, [&] {
        const auto clip_id = integer_argument(argv[0], "clip_id");
        std::optional<long> first, last;
        if (argc == 3) {
            first = frame_argument(argv[1], "first_frame");
            last = frame_argument(argv[2], "last_frame");
        }
        if (!clip_id || (argc == 3 && (!first || !last))) {
            sqlite3_result_null(ctx);
            return;
        }
        std::optional<FrameRange> range;
        if (argc == 3) range = FrameRange{*first, *last};
        std::ostringstream text;
        sqlite3* db = sqlite3_context_db_handle(ctx);
        const std::shared_ptr<const StoredClip> clip = clip_cache(ctx).clip(db, *clip_id);
        write_clip_bvh(db, *clip, range, text);
        result_text(ctx, text.str());
    });
}

}  // namespace

int register_export_functions(sqlite3* db) {
    // It reads the posesketch tables only: safe wherever SQL may appear.
    const int flags = SQLITE_UTF8 | SQLITE_INNOCUOUS;
    const auto cache = std::make_shared<ClipCache>();
    int rc = create_clip_function(db, kName, 1, flags, bvh_export, cache);
    if (rc == SQLITE_OK) rc = create_clip_function(db, kName, 3, flags, bvh_export, cache);
    return rc;
}

}  // namespace posesketch
