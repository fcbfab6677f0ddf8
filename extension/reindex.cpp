#include "reindex.h"

#include <cmath>
#include <stdexcept>

#include "base/excerpt.h"
#include "clip_writer.h"
#include "database.h"
#include "features/frame_encoding.h"
#include "index/segment_index.h"
#include "index_images.h"
#include "ingest/clip_pipeline.h"
#include "sql_text.h"
#include "statement.h"
#include "transaction.h"

namespace posesketch {

namespace {

struct IndexedClip {
    std::int64_t clip_id;
    long frame_count;
    double frame_time;
    UpAxis up;
};

std::vector<IndexedClip> indexed_clips(sqlite3* db) {
    Statement query(db, sql::kIndexedClips);
    std::vector<IndexedClip> clips;
    while (query.step()) {
        const std::int64_t clip_id = query.column_int64(0);
        const auto up = up_axis_from_name(query.column_text(3));
        if (!up) throw SchemaError("clip " + std::to_string(clip_id) + " has a skeleton with up_axis " +
                                   quoted_excerpt(query.column_text(3)));
        // Checked before they are counted or divided by: a tampered row is an
        // error, never arithmetic on whatever it holds.
        const std::int64_t frames = query.column_int64(1);
        if (frames < 0 || frames > std::int64_t(kMaxFrameNumber) + 1)
            throw SchemaError("clip " + std::to_string(clip_id) + " has frame_count " + std::to_string(frames) +
                              " (0 to " + std::to_string(std::int64_t(kMaxFrameNumber) + 1) + ")");
        const double frame_time = query.column_double(2);
        if (!(frame_time > 0.0 && std::isfinite(frame_time)))
            throw SchemaError("clip " + std::to_string(clip_id) + " has frame_time " + query.column_text(2) +
                              " (a positive number of seconds)");
        clips.push_back({clip_id, static_cast<long>(frames), frame_time, *up});
    }
    return clips;
}

long reindex_in_transaction(sqlite3* db, const IndexConfig& config) {
    exec_sql(db, sql::kDeleteIndex);
    Statement vectors(db, sql::kVectorsOfClip, true);
    Statement insert_keys = prepare_frame_keys_insert(db);
    Statement insert_segments = prepare_segment_insert(db);

    long total = 0;
    for (const IndexedClip& clip : indexed_clips(db)) {
        ClipIndexer index(config, clip.up, clip.frame_time,
                          [&](const Segment& s) { insert_segment(insert_segments, clip.clip_id, s); });
        vectors.bind(1, clip.clip_id);
        long expected = 0;
        while (vectors.step()) {
            const std::int64_t frame = vectors.column_int64(0);
            // Segments are runs of consecutive frames; a gap would join runs
            // that an import keeps apart.
            if (frame != expected) {
                vectors.reset();
                throw SchemaError("frame_vectors of clip " + std::to_string(clip.clip_id) + " lack frame " +
                                  std::to_string(expected));
            }
            index.add_frame(decode_vectors(vectors.column_blob(1), vectors.column_bytes(1)),
                            [&](const std::array<PartKey, kPartCount>& keys) {
                                insert_frame_keys(insert_keys, clip.clip_id, frame, keys);
                            });
            ++expected;
        }
        if (expected != clip.frame_count)
            throw SchemaError("clip " + std::to_string(clip.clip_id) + " has " + std::to_string(clip.frame_count) +
                              " frames but " + std::to_string(expected) + " frame_vectors");
        index.finish();
        total += expected;
    }
    write_index_config(db, config);
    // After the settings, whose write moves the stamp too.
    rewrite_index_images(db);
    return total;
}

}  // namespace

long reindex(sqlite3* db, const std::string& changes_json) {
    check_schema(db);
    const IndexConfig config = apply_index_config_json(read_index_config(db), changes_json);
    ensure_index_stamp(db);
    ensure_index_images(db);
    Transaction transaction(db, "posesketch_reindex");
    const long frames = reindex_in_transaction(db, config);
    transaction.commit();
    return frames;
}

}  // namespace posesketch
