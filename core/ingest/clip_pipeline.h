// The one ingest path: parse a BVH stream, solve kinematics, extract the bone
// vectors, key every part and cut segments, and hand each result to a sink.
// posesketch-load and bvh_import() both run this; only their sinks differ
// (the SQLite writer, or a queue feeding it from another thread). What the
// reader and the pipeline accept with a warning reaches the sink in the
// clip's summary, so that every ingest path reports the same warnings.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/byte_source.h"
#include "base/clip_warning.h"
#include "bvh/bvh_reader.h"
#include "bvh/skeleton.h"
#include "features/body_frame.h"
#include "features/direction_cells.h"
#include "features/index_config.h"
#include "features/part_keys.h"
#include "features/segments.h"
#include "rig/rig_mapping.h"

namespace posesketch {

struct ClipOptions {
    std::optional<UpAxis> up;  // forced; nullopt: told from the skeleton (up_axis_detection.h)
    RoleOverrides role_overrides;
    IndexConfig index;
    BvhLimits limits;
};

struct ClipSummary {
    std::string sha256;        // of the bytes read
    std::uint64_t byte_size = 0;
    long frame_count = 0;
    bool indexed = false;      // every role mapped: vectors, keys and segments produced
    // The reader's (in file order), then the pipeline's (up axis, straight limbs).
    std::vector<ClipWarning> warnings;
};

class ClipSink {
public:
    virtual ~ClipSink() = default;
    // up: the axis the features use, forced or detected.
    virtual void begin_clip(const Skeleton& skeleton, const RigMapping& mapping, const MotionHeader& motion,
                            UpAxis up) = 0;
    // features and keys are null when the skeleton is not indexed.
    virtual void frame(long index, const double* values, const BoneFrame* features,
                       const std::array<PartKey, kPartCount>* keys) = 0;
    virtual void segment(const Segment& segment) = 0;
    // Called last, only when the whole clip parsed without error. A BvhError
    // thrown before it means: discard everything this clip sent.
    virtual void end_clip(const ClipSummary& summary) = 0;
};

// A clip's index as its frames' bone vectors arrive in order: each frame's
// part keys, and the segments they make. An import and a re-index both key
// frames through it, so that re-indexing gives what importing afresh would.
class ClipIndexer {
public:
    ClipIndexer(const IndexConfig& config, UpAxis up, double frame_time, SegmentBuilder::Sink segment_sink);

    // Hands the frame's keys to on_keys before they extend the segments, so
    // that a frame reaches its sink before the segment its keys close.
    template <typename OnKeys>
    void add_frame(const BoneFrame& features, OnKeys&& on_keys) {
        const std::array<PartKey, kPartCount> keys = frame_keys(compute_angles(features, up_), config_);
        on_keys(keys);
        const std::array<DirectionCell, kBoneCount> cells = frame_direction_cells(features, up_);
        segments_.add_frame(keys, &cells);
    }
    // Emits the open runs. Call once after the last frame.
    void finish() { segments_.finish(); }

private:
    IndexConfig config_;
    UpAxis up_;
    SegmentBuilder segments_;
};

// Throws BvhError (bad input) or std::invalid_argument (bad role override).
ClipSummary process_clip(ByteSource& source, const std::string& display_path,
                         const ClipOptions& options, ClipSink& sink);

}  // namespace posesketch
