#include "stored_clip.h"

#include <string_view>

#include "database.h"
#include "features/frame_encoding.h"
#include "index/inconsistent_index.h"
#include "sql_text.h"

namespace posesketch {

namespace {

// The joints of a skeleton back from their rows; the checks are those of a
// file's hierarchy that the writer and the kinematics rely on, so that a
// damaged row is reported, not exported or drawn wrongly.
void read_joints(sqlite3* db, StoredClip& clip, long channel_count) {
    Statement rows(db, sql::kJointsOfSkeleton);
    rows.bind(1, clip.skeleton_id);
    const std::string where = "skeleton " + std::to_string(clip.skeleton_id) + " of " + clip.label();
    Skeleton& skeleton = clip.skeleton;
    while (rows.step()) {
        const long index = static_cast<long>(skeleton.joints.size());
        if (rows.column_int64(0) != index)
            throw std::runtime_error(where + ": joint rows do not number 0, 1, 2, ... (joint " + std::to_string(index) +
                                     " is missing)");
        Joint joint;
        joint.end_site = rows.column_is_null(1);
        if (!joint.end_site) joint.name = rows.column_text(1);
        joint.parent = rows.column_is_null(2) ? -1 : static_cast<int>(rows.column_int64(2));
        if (joint.parent < -1 || joint.parent >= index || (index > 0) != (joint.parent >= 0))
            throw std::runtime_error(where + ": joint " + std::to_string(index) + " has a parent that does not come before it");
        joint.offset = {rows.column_double(3), rows.column_double(4), rows.column_double(5)};
        const std::string channels = rows.column_text(6);
        std::size_t at = 0;
        while (at < channels.size()) {
            const std::size_t end = std::min(channels.find(' ', at), channels.size());
            if (end > at) {
                const auto channel = channel_from_name(std::string_view(channels).substr(at, end - at));
                if (!channel)
                    throw std::runtime_error(where + ": joint " + std::to_string(index) + " has an unknown channel in '" +
                                             channels + "'");
                joint.channels.push_back(*channel);
            }
            at = end + 1;
        }
        joint.first_channel = static_cast<int>(rows.column_int64(7));
        if (joint.first_channel != skeleton.channel_count)
            throw std::runtime_error(where + ": joint " + std::to_string(index) +
                                     "'s channels do not follow the joint before it");
        skeleton.channel_count += static_cast<int>(joint.channels.size());
        if (!rows.column_is_null(8)) {
            const std::string roles = rows.column_text(8);
            for (std::size_t from = 0; from <= roles.size();) {
                const std::size_t end = std::min(roles.find(',', from), roles.size());
                const auto role = role_from_name(std::string_view(roles).substr(from, end - from));
                if (!role)
                    throw std::runtime_error(where + ": joint " + std::to_string(index) + " has an unknown role in '" +
                                             roles + "'");
                clip.mapping.joint[static_cast<int>(*role)] = static_cast<int>(index);
                from = end + 1;
            }
        }
        skeleton.joints.push_back(std::move(joint));
    }
    if (skeleton.joints.empty()) throw std::runtime_error(where + " has no joint rows");
    if (skeleton.channel_count != channel_count)
        throw std::runtime_error(where + ": its joints have " + std::to_string(skeleton.channel_count) +
                                 " channels, the skeleton row says " + std::to_string(channel_count));
}

}  // namespace

std::string StoredClip::label() const { return "clip " + std::to_string(clip_id) + " ('" + name + "')"; }

void StoredClip::check_frame(long frame) const {
    if (frame >= 0 && frame < frame_count) return;
    throw ClipRequestError("frame " + std::to_string(frame) + " is outside " + label() +
                           (frame_count > 0 ? ", whose frames are 0 to " + std::to_string(frame_count - 1)
                                            : ", which has no frames"));
}

void StoredClip::check_range(long first, long last) const {
    if (first > last)
        throw ClipRequestError("first frame " + std::to_string(first) + " is after last frame " + std::to_string(last));
    check_frame(first);
    check_frame(last);
}

void StoredClip::require_indexed(const std::string& what) const {
    if (indexed) return;
    std::string roles;  // "a,b" as stored, "a, b" in a sentence
    for (char c : missing_roles) roles += c == ',' ? std::string(", ") : std::string(1, c);
    throw ClipRequestError(label() + " " + what + ": its skeleton is not indexed (no joint for " + roles +
                           "; see skeletons.missing_roles)");
}

StoredClip load_clip(sqlite3* db, std::int64_t clip_id) {
    check_schema(db);
    Statement row(db, sql::kStoredClip);
    row.bind(1, clip_id);
    if (!row.step()) throw ClipRequestError("no clip " + std::to_string(clip_id) + " in this database");
    StoredClip clip;
    clip.clip_id = clip_id;
    clip.name = row.column_text(0);
    clip.frame_count = static_cast<long>(row.column_int64(1));
    clip.frame_time = row.column_double(2);
    clip.skeleton_id = row.column_int64(3);
    const auto up = up_axis_from_name(row.column_text(4));
    clip.indexed = row.column_int64(5) != 0;
    clip.missing_roles = row.column_text(6);
    const long channel_count = static_cast<long>(row.column_int64(7));
    row.reset();
    if (!up) throw std::runtime_error(clip.label() + " has an unknown up axis");
    clip.up = *up;
    read_joints(db, clip, channel_count);
    if (clip.indexed && !clip.mapping.complete())
        throw std::runtime_error(clip.label() + " is indexed but its joints map no joint for " +
                                 clip.mapping.missing_text());
    return clip;
}

std::shared_ptr<const StoredClip> ClipCache::clip(sqlite3* db, std::int64_t clip_id) {
    const std::optional<DatabaseStamp> now = DatabaseStamp::now(db);
    if (!now || !stamp_ || !(*now == *stamp_) || clips_.size() >= kMostClips) clips_.clear();
    stamp_ = now;
    const auto found = clips_.find(clip_id);
    if (found != clips_.end()) return found->second;
    auto clip = std::make_shared<const StoredClip>(load_clip(db, clip_id));
    if (now) clips_.emplace(clip_id, clip);
    return clip;
}

namespace {

void delete_cache_handle(void* handle) { delete static_cast<std::shared_ptr<ClipCache>*>(handle); }

}  // namespace

int create_clip_function(sqlite3* db, const char* name, int args, int flags, ScalarFunction function,
                         const std::shared_ptr<ClipCache>& cache) {
    // SQLite calls the destructor itself when the registration fails.
    return sqlite3_create_function_v2(db, name, args, flags, new std::shared_ptr<ClipCache>(cache), function, nullptr,
                                      nullptr, delete_cache_handle);
}

ClipCache& clip_cache(sqlite3_context* ctx) { return **static_cast<std::shared_ptr<ClipCache>*>(sqlite3_user_data(ctx)); }

FigureReader::FigureReader(sqlite3* db, const StoredClip& clip)
    : clip_(clip),
      kinematics_(clip.skeleton),
      frame_(db, sql::kFrameAndVectors) {}

FigurePose FigureReader::figure(long frame) {
    frame_.bind(1, clip_.clip_id).bind(2, static_cast<std::int64_t>(frame));
    if (!frame_.step())
        throw std::runtime_error(clip_.label() + " has no stored row for frame " + std::to_string(frame));
    const std::vector<double> values = decode_channels(frame_.column_blob(0), frame_.column_bytes(0));
    if (frame_.column_is_null(1)) {
        frame_.reset();
        throw InconsistentIndex(clip_.label() + " has no frame vectors for frame " + std::to_string(frame));
    }
    const BoneFrame features = decode_vectors(frame_.column_blob(1), frame_.column_bytes(1));
    frame_.reset();
    if (static_cast<long>(values.size()) != clip_.skeleton.channel_count)
        throw std::runtime_error(clip_.label() + " frame " + std::to_string(frame) + " holds " +
                                 std::to_string(values.size()) + " channel values, its skeleton has " +
                                 std::to_string(clip_.skeleton.channel_count));
    kinematics_.solve(values.data(), world_);
    return figure_pose(clip_.mapping, world_, features, clip_.up);
}

}  // namespace posesketch
