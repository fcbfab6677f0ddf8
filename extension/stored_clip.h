// A clip read back from the database: its skeleton as imported (names,
// offsets, channel lists and orders, End Sites), the rig mapping and up axis
// it was indexed with, and its frames' stored channel values and features.
// What bvh_export writes out and the picture functions draw.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "bvh/skeleton.h"
#include "database_stamp.h"
#include "features/body_frame.h"
#include "features/kinematics.h"
#include "pictures/figure_pose.h"
#include "rig/rig_mapping.h"
#include "sqlite_api.h"
#include "statement.h"

namespace posesketch {

// A request the database cannot answer as asked: an unknown clip, a frame
// outside it, a skeleton without the roles a figure needs. what() is the
// message for the user, without the function's name.
class ClipRequestError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

struct StoredClip {
    std::int64_t clip_id = 0;
    std::string name;
    long frame_count = 0;
    double frame_time = 0.0;
    std::int64_t skeleton_id = 0;
    Skeleton skeleton;
    RigMapping mapping;  // as stored in joints.role
    UpAxis up = UpAxis::y;
    bool indexed = false;
    std::string missing_roles;  // "left_knee,left_ankle" when not indexed

    // "clip 7 ('walk')", for messages.
    std::string label() const;
    // Throws ClipRequestError unless 0 <= frame < frame_count.
    void check_frame(long frame) const;
    // Throws ClipRequestError unless first <= last, both inside the clip.
    void check_range(long first, long last) const;
    // Throws ClipRequestError when the skeleton is not indexed: `what` needs
    // every role ("has no figure to draw").
    void require_indexed(const std::string& what) const;
};

// Throws ClipRequestError for a clip the database does not have,
// SchemaError without a posesketch schema, std::runtime_error for a
// skeleton whose stored rows are damaged.
StoredClip load_clip(sqlite3* db, std::int64_t clip_id);

// The clips a connection's functions have read, kept while the database does
// not change (database_stamp.h), so that a page drawing many results of one
// search reads each skeleton once. Call from inside a statement, whose read
// transaction the clip then belongs to.
class ClipCache {
public:
    // load_clip's clip, from the cache when the database has not changed.
    std::shared_ptr<const StoredClip> clip(sqlite3* db, std::int64_t clip_id);

private:
    // Then it starts again: about 10 KB a clip of a hundred joints.
    static constexpr std::size_t kMostClips = 1024;
    std::optional<DatabaseStamp> stamp_;
    std::unordered_map<std::int64_t, std::shared_ptr<const StoredClip>> clips_;
};

// Registers a scalar function whose calls share `cache` (one per connection:
// sqlite3_user_data holds it until the function goes).
using ScalarFunction = void (*)(sqlite3_context*, int, sqlite3_value**);
int create_clip_function(sqlite3* db, const char* name, int args, int flags, ScalarFunction function,
                         const std::shared_ptr<ClipCache>& cache);
// The cache of a function registered so.
ClipCache& clip_cache(sqlite3_context* ctx);

// The figure of one frame of an indexed clip, from its stored channel values
// (kinematics) and its stored features. Uses scratch space: one per thread.
class FigureReader {
public:
    FigureReader(sqlite3* db, const StoredClip& clip);

    // Call with a frame checked to be inside the clip.
    FigurePose figure(long frame);

private:
    const StoredClip& clip_;
    ForwardKinematics kinematics_;
    Statement frame_;
    std::vector<glm::dvec3> world_;
};

}  // namespace posesketch
