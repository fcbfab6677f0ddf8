#include "clip_writer.h"

#include <algorithm>
#include <cstring>
#include <future>
#include <tuple>

#include "features/frame_encoding.h"
#include "index/segment_index_image.h"
#include "index_images.h"
#include "sql_text.h"

namespace posesketch {

namespace {

constexpr long kProgressEveryFrames = 4096;

constexpr int kSegmentColumns = 6;

// "prefix (?, ?, ?), (?, ?, ?), ..." with rows groups of columns parameters.
std::string insert_sql(const char* prefix, int columns, int rows) {
    std::string group = "(?";
    for (int c = 1; c < columns; ++c) group += ", ?";
    group += ")";
    std::string sql = prefix;
    for (int r = 0; r < rows; ++r) sql += (r ? ", " : "") + group;
    return sql;
}

// Roles are stored as comma-separated names, in role order.
std::string join_roles(const std::vector<Role>& roles) {
    std::string text;
    for (Role r : roles) {
        if (!text.empty()) text += ',';
        text += role_name(r);
    }
    return text;
}

// The main schema's triggers off for as long as it lives, when they were on.
// SQLite expires every prepared statement of the connection when the setting
// changes (they are compiled with or without the triggers), and each is
// prepared again at its next use; a statement already running runs on.
class MainTriggersOff {
public:
    explicit MainTriggersOff(sqlite3* db) : db_(db) {
        int enabled = 0;
        sqlite3_db_config(db_, SQLITE_DBCONFIG_ENABLE_TRIGGER, -1, &enabled);
        if (enabled) turned_off_ = sqlite3_db_config(db_, SQLITE_DBCONFIG_ENABLE_TRIGGER, 0, &enabled) == SQLITE_OK;
    }
    ~MainTriggersOff() {
        int enabled = 0;
        if (turned_off_) sqlite3_db_config(db_, SQLITE_DBCONFIG_ENABLE_TRIGGER, 1, &enabled);
    }
    MainTriggersOff(const MainTriggersOff&) = delete;
    MainTriggersOff& operator=(const MainTriggersOff&) = delete;

private:
    sqlite3* db_;
    bool turned_off_ = false;
};

}  // namespace

Statement prepare_frame_keys_insert(sqlite3* db) {
    return Statement(db, insert_sql(sql::kInsertFrameKeysPrefix, 2 + kPartCount, 1).c_str(), true);
}

void insert_frame_keys(Statement& insert, std::int64_t clip_id, std::int64_t frame,
                       const std::array<PartKey, kPartCount>& keys) {
    insert.bind(1, clip_id).bind(2, frame);
    for (int part = 0; part < kPartCount; ++part) insert.bind(3 + part, static_cast<std::int64_t>(keys[part]));
    insert.run();
}

Statement prepare_segment_insert(sqlite3* db) {
    return Statement(db, sql::kInsertSegment, true);
}

namespace {

// Binds one segment's row from parameter first on; its directions blob is
// bound in place and must outlive the statement's next step.
void bind_segment(Statement& insert, int first, std::int64_t clip_id, Part part, PartKey key, long start_frame,
                  long end_frame, const unsigned char* directions, std::size_t directions_size) {
    insert.bind(first, static_cast<std::int64_t>(part))
        .bind(first + 1, static_cast<std::int64_t>(key))
        .bind(first + 2, clip_id)
        .bind(first + 3, static_cast<std::int64_t>(start_frame))
        .bind(first + 4, static_cast<std::int64_t>(end_frame))
        .bind_static_blob(first + 5, directions, directions_size);
}

}  // namespace

void insert_segment(Statement& insert, std::int64_t clip_id, const Segment& segment) {
    thread_local std::vector<unsigned char> directions;
    encode_direction_cells(segment.directions, directions);
    bind_segment(insert, 1, clip_id, segment.part, segment.key, segment.start_frame, segment.end_frame,
                 directions.data(), directions.size());
    insert.run();
}

ClipWriter::ClipWriter(sqlite3* db)
    : db_(db),
      insert_frame_(db, insert_sql(sql::kInsertFramesPrefix, 3, 1).c_str(), true),
      insert_vectors_(db, insert_sql(sql::kInsertFrameVectorsPrefix, 3, 1).c_str(), true),
      insert_keys_(prepare_frame_keys_insert(db)),
      insert_frames_batch_(db, insert_sql(sql::kInsertFramesPrefix, 3, kRowsPerInsert).c_str(), true),
      insert_vectors_batch_(db, insert_sql(sql::kInsertFrameVectorsPrefix, 3, kRowsPerInsert).c_str(), true),
      insert_keys_batch_(db, insert_sql(sql::kInsertFrameKeysPrefix, 2 + kPartCount, kRowsPerInsert).c_str(), true),
      insert_segment_(prepare_segment_insert(db)),
      insert_segments_batch_(db, insert_sql(sql::kInsertSegmentsPrefix, kSegmentColumns, kSegmentRowsPerInsert).c_str(), true) {}

void ClipWriter::start(const ClipIdentity& identity) {
    identity_ = identity;
    skeleton_id_ = 0;
    frames_written_ = 0;
    channel_count_ = 0;
    pending_.clear();
    pending_bytes_.clear();
    segments_.clear();
    segment_bytes_.clear();
    clip_index_ = std::make_unique<SegmentIndex>();
    frame_time_ = 0.0;
}

std::int64_t ClipWriter::find_or_insert_skeleton(const Skeleton& skeleton, const RigMapping& mapping, UpAxis up_axis) {
    const std::string signature = skeleton.signature();
    const char* up = up_axis_name(up_axis);
    Statement find(db_, sql::kFindSkeleton);
    find.bind_text(1, signature).bind_text(2, up).bind_text(3, identity_.role_overrides_json);
    if (find.step()) {
        const std::int64_t id = find.column_int64(0);
        find.reset();
        return id;
    }

    Statement next_id(db_, sql::kNextSkeletonId);
    next_id.step();
    const std::int64_t id = next_id.column_int64(0);
    next_id.reset();

    const std::vector<Role> missing = mapping.missing();
    Statement insert(db_, sql::kInsertSkeleton);
    insert.bind(1, id).bind_text(2, signature).bind_text(3, up).bind_text(4, identity_.role_overrides_json);
    insert.bind(5, static_cast<std::int64_t>(skeleton.joints.size()));
    insert.bind(6, static_cast<std::int64_t>(skeleton.channel_count));
    insert.bind(7, static_cast<std::int64_t>(missing.empty() ? 1 : 0));
    if (missing.empty())
        insert.bind_null(8);
    else
        insert.bind_text(8, join_roles(missing));
    insert.run();

    // A joint may hold several roles (a rig whose neck is also the head's
    // parent, say); they are listed together.
    std::vector<std::vector<Role>> roles_of(skeleton.joints.size());
    for (int r = 0; r < kRoleCount; ++r) {
        const int j = mapping.joint[r];
        if (j >= 0 && static_cast<std::size_t>(j) < roles_of.size()) roles_of[j].push_back(static_cast<Role>(r));
    }
    Statement joint(db_, sql::kInsertJoint);
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
        const Joint& jt = skeleton.joints[j];
        joint.bind(1, id).bind(2, static_cast<std::int64_t>(j));
        if (jt.end_site)
            joint.bind_null(3);
        else
            joint.bind_text(3, jt.name);
        if (jt.parent < 0)
            joint.bind_null(4);
        else
            joint.bind(4, static_cast<std::int64_t>(jt.parent));
        joint.bind(5, jt.offset.x).bind(6, jt.offset.y).bind(7, jt.offset.z);
        joint.bind_text(8, skeleton.channel_list(static_cast<int>(j)));
        joint.bind(9, static_cast<std::int64_t>(jt.first_channel));
        if (roles_of[j].empty())
            joint.bind_null(10);
        else
            joint.bind_text(10, join_roles(roles_of[j]));
        joint.run();
    }
    return id;
}

void ClipWriter::begin_clip(const Skeleton& skeleton, const RigMapping& mapping, const MotionHeader& motion,
                            UpAxis up) {
    channel_count_ = skeleton.channel_count;
    frame_time_ = motion.frame_time;
    skeleton_id_ = find_or_insert_skeleton(skeleton, mapping, up);
}

void ClipWriter::frame(long index, const double* values, const BoneFrame* features,
                       const std::array<PartKey, kPartCount>* keys) {
    // Encoded straight into the pending bytes, not through a scratch copy.
    const std::size_t channels_offset = pending_bytes_.size();
    append_channels(values, channel_count_, pending_bytes_);
    unsigned char vectors[kVectorBlobSize];
    const bool indexed = features && keys;
    if (indexed) encode_vectors(*features, vectors);
    add_pending(index, channels_offset, indexed ? vectors : nullptr, keys);
}

void ClipWriter::encoded_frame(long index, std::string_view channels, const unsigned char* vectors,
                               const std::array<PartKey, kPartCount>* keys) {
    const std::size_t channels_offset = pending_bytes_.size();
    pending_bytes_.append(channels);
    add_pending(index, channels_offset, vectors, keys);
}

void ClipWriter::add_pending(long index, std::size_t channels_offset, const unsigned char* vectors,
                             const std::array<PartKey, kPartCount>* keys) {
    PendingFrame& pending = pending_.emplace_back();
    pending.frame = index;
    pending.channels_offset = channels_offset;
    pending.channels_size = pending_bytes_.size() - channels_offset;
    pending.indexed = vectors && keys;
    if (pending.indexed) {
        std::memcpy(pending.vectors, vectors, kVectorBlobSize);
        pending.keys = *keys;
    }
    if (pending_.size() == static_cast<std::size_t>(kRowsPerInsert)) write_pending();
    ++frames_written_;
    if (progress_ && frames_written_ % kProgressEveryFrames == 0) progress_(frames_written_);
}

void ClipWriter::write_pending() {
    bool all_indexed = true;
    for (const PendingFrame& p : pending_) all_indexed = all_indexed && p.indexed;
    if (pending_.size() != static_cast<std::size_t>(kRowsPerInsert) || !all_indexed) {
        write_pending_one_by_one();
        return;
    }
    const std::int64_t clip = identity_.clip_id;
    // The blobs are bound in place: pending_bytes_ no longer grows until the rows are written.
    for (int r = 0; r < kRowsPerInsert; ++r) {
        const PendingFrame& p = pending_[r];
        insert_frames_batch_.bind(3 * r + 1, clip).bind(3 * r + 2, p.frame);
        insert_frames_batch_.bind_static_blob(3 * r + 3, pending_bytes_.data() + p.channels_offset, p.channels_size);
        insert_vectors_batch_.bind(3 * r + 1, clip).bind(3 * r + 2, p.frame);
        insert_vectors_batch_.bind_static_blob(3 * r + 3, p.vectors, kVectorBlobSize);
        const int k = (2 + kPartCount) * r;
        insert_keys_batch_.bind(k + 1, clip).bind(k + 2, p.frame);
        for (int part = 0; part < kPartCount; ++part)
            insert_keys_batch_.bind(k + 3 + part, static_cast<std::int64_t>(p.keys[part]));
    }
    insert_frames_batch_.run();
    insert_vectors_batch_.run();
    insert_keys_batch_.run();
    pending_.clear();
    pending_bytes_.clear();
}

void ClipWriter::write_pending_one_by_one() {
    const std::int64_t clip = identity_.clip_id;
    for (const PendingFrame& p : pending_) {
        insert_frame_.bind(1, clip).bind(2, p.frame);
        insert_frame_.bind_static_blob(3, pending_bytes_.data() + p.channels_offset, p.channels_size);
        insert_frame_.run();
        if (!p.indexed) continue;
        insert_vectors_.bind(1, clip).bind(2, p.frame).bind_static_blob(3, p.vectors, kVectorBlobSize);
        insert_vectors_.run();
        insert_frame_keys(insert_keys_, clip, p.frame, p.keys);
    }
    pending_.clear();
    pending_bytes_.clear();
}

void ClipWriter::segment(const Segment& segment) {
    clip_index_->add(segment.part, segment.key, identity_.clip_id, segment.start_frame, segment.end_frame,
                     segment.directions.empty() ? nullptr : segment.directions.data());
    const std::size_t offset = segment_bytes_.size();
    append_direction_cells(segment.directions, segment_bytes_);
    segments_.push_back(PendingSegment{segment.part, segment.key, segment.start_frame, segment.end_frame, offset,
                                       segment_bytes_.size() - offset});
}

void ClipWriter::write_segments() {
    // One clip: (part, key, start_frame) is the primary key's order.
    std::sort(segments_.begin(), segments_.end(), [](const PendingSegment& a, const PendingSegment& b) {
        return std::tie(a.part, a.key, a.start_frame) < std::tie(b.part, b.key, b.start_frame);
    });
    const std::int64_t clip = identity_.clip_id;
    const auto bind_row = [&](Statement& insert, int first, std::size_t i) {
        const PendingSegment& s = segments_[i];
        bind_segment(insert, first, clip, s.part, s.key, s.start_frame, s.end_frame,
                     segment_bytes_.data() + s.directions_offset, s.directions_size);
    };
    std::size_t i = 0;
    for (; i + kSegmentRowsPerInsert <= segments_.size(); i += kSegmentRowsPerInsert) {
        for (int r = 0; r < kSegmentRowsPerInsert; ++r) bind_row(insert_segments_batch_, 1 + kSegmentColumns * r, i + r);
        insert_segments_batch_.run();
    }
    for (; i < segments_.size(); ++i) {
        bind_row(insert_segment_, 1, i);
        insert_segment_.run();
    }
    segments_.clear();
    segment_bytes_.clear();
}

void ClipWriter::end_clip(const ClipSummary& summary) {
    write_pending_one_by_one();
    // A long clip's image is made on a thread of its own while its segments
    // are written (on the 60 MB file, 21 ms of 60 beside them), a short one's
    // here: a thread costs more than it saves below a few thousand segments.
    // The bytes are the same either way.
    const auto make_image = [this] {
        clip_index_->finish();
        return clip_index_->clip_count() ? encode_clip_image(*clip_index_, 0) : std::string();
    };
    std::future<std::string> image;
    if (segments_.size() >= kSegmentsForImageThread) image = std::async(std::launch::async, make_image);
    if (segments_.size() >= kSegmentsForOneStamp) {
        {
            const MainTriggersOff off(db_);
            write_segments();
        }
        exec_sql(db_, sql::kMoveIndexStamp);
    } else {
        write_segments();
    }
    const std::string bytes = image.valid() ? image.get() : make_image();
    if (!bytes.empty()) store_index_image(db_, identity_.clip_id, bytes);
    Statement insert(db_, sql::kInsertClip);
    insert.bind(1, identity_.clip_id).bind_text(2, identity_.name).bind_text(3, identity_.source_path);
    insert.bind_text(4, summary.sha256).bind(5, static_cast<std::int64_t>(summary.byte_size));
    insert.bind(6, static_cast<std::int64_t>(summary.frame_count)).bind(7, frame_time_).bind(8, skeleton_id_);
    insert.run();
    if (!summary.warnings.empty()) {
        Statement warning(db_, sql::kInsertClipWarning);
        for (std::size_t i = 0; i < summary.warnings.size(); ++i) {
            const ClipWarning& w = summary.warnings[i];
            warning.bind(1, identity_.clip_id).bind(2, static_cast<std::int64_t>(i)).bind_text(3, warning_kind_name(w.kind));
            if (w.line > 0)
                warning.bind(4, static_cast<std::int64_t>(w.line));
            else
                warning.bind_null(4);
            warning.bind_text(5, w.message);
            warning.run();
        }
    }
    if (progress_) progress_(frames_written_);
}

void ClipWriter::delete_clip(std::int64_t clip_id) {
    std::int64_t skeleton = 0;
    {
        Statement find(db_, sql::kSkeletonOfClip);
        find.bind(1, clip_id);
        if (find.step()) skeleton = find.column_int64(0);
        find.reset();
    }
    for (const char* sql : sql::kDeleteClipRows) {
        Statement remove(db_, sql);
        remove.bind(1, clip_id);
        remove.run();
    }
    Statement used(db_, sql::kSkeletonInUse);
    used.bind(1, skeleton);
    const bool still_used = used.step();
    used.reset();
    // The clip being written may already share it (a replace found at the end).
    if (!still_used && skeleton != skeleton_id_) {
        for (const char* sql : sql::kDeleteSkeletonRows) {
            Statement remove(db_, sql);
            remove.bind(1, skeleton);
            remove.run();
        }
    }
}

}  // namespace posesketch
