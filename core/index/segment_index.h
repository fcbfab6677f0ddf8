// The segments of a database held in memory for searching (METHOD §5): per
// part, every segment laid out clip by clip in time order, and, built on first
// use, the runs over which a set of parts keeps its keys, grouped by those
// keys (combination_index.h).
//
// The segments table answers "which segments have this key", one row at a
// time; a search needs "which runs have one of these key combinations" and
// "what does part q do in clip c around frames a..b". Holding both layouts in
// memory makes a search cost what its answer costs, not what the database
// holds. Clips are numbered densely in increasing clip_id order, so that the
// dense order is the clip_id order the ranking breaks ties by.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "base/large_array_allocator.h"
#include "features/direction_cells.h"
#include "features/part_keys.h"
#include "rig/roles.h"

namespace posesketch {

class CombinationIndex;  // index/combination_index.h, built from this index on demand
class SegmentIndexImageReader;  // index/segment_index_image.h, which writes and reads a clip's part as bytes

// The largest frame number an index holds: frame counts (end + 1) still fit
// 32 bits.
constexpr std::int32_t kMaxFrameNumber = 2147483646;

struct IndexedSegment {
    std::int32_t start_frame;
    std::int32_t end_frame;  // inclusive
    PartKey key;
    // The arcs of the part's two bones' direction cells over the segment's
    // frames (part_bones order, shape_score.h); whole circles without cells.
    std::array<AngleArc, 2> arcs;
};

class SegmentIndex {
public:
    SegmentIndex();
    ~SegmentIndex();
    SegmentIndex(const SegmentIndex&) = delete;
    SegmentIndex& operator=(const SegmentIndex&) = delete;

    // Adds one stored segment, in any order. Frames lie in [0, kMaxFrameNumber].
    // directions: the direction cells of the part's two bones on each of its
    // frames (Segment::directions, 2 a frame); a clip with a segment
    // given without them has no directions (has_directions).
    void add(Part part, PartKey key, std::int64_t clip_id, long start_frame, long end_frame,
             const std::uint16_t* directions = nullptr);
    // Lays the segments out; call once, after the last add(). Throws
    // InconsistentIndex naming the part, clip and frames when a segment ends
    // before it starts or two segments of one part overlap (the index is
    // broken), or std::invalid_argument for frames beyond 32 bits.
    void finish();

    std::size_t clip_count() const { return clip_ids_.size(); }
    std::int64_t clip_id(std::uint32_t clip) const { return clip_ids_[clip]; }
    // The dense number of a clip_id; nullopt for a clip without segments.
    std::optional<std::uint32_t> clip_number(std::int64_t clip_id) const;
    std::size_t segment_count() const;

    // The segments of one part in one clip (dense number), ordered by start.
    const IndexedSegment* begin(Part part, std::uint32_t clip) const;
    const IndexedSegment* end(Part part, std::uint32_t clip) const;
    // Per frame of a clip, the direction cells of the ten bones (Bone order),
    // for the shape score and its bounds (shape_score.h). Only for clips whose
    // every frame has a segment of every part (no minimum duration cut any
    // out) that came with its directions.
    bool has_directions(std::uint32_t clip) const { return directed_[clip] != 0; }
    const DirectionCell* directions(std::uint32_t clip, std::int32_t frame) const {
        return frame_directions_.data() + (clip_frames_[clip] + static_cast<std::size_t>(frame)) * kBoneCount;
    }

    // The runs of the parts in `parts` (non-empty), built on the first call
    // for that set and kept. Safe to call from several threads: a set already
    // built is read without a lock; a set being built makes the threads that
    // need it wait for it, and only them.
    const CombinationIndex& combinations(PartMask parts) const;

    // Bytes held, the combination indexes built so far included.
    std::size_t memory_bytes() const;

private:
    friend class SegmentIndexImageReader;
    friend std::string encode_clip_image(const SegmentIndex& index, std::uint32_t clip);
    void lay_out_directions();

    struct Pending {
        std::int64_t clip_id;
        std::int32_t start_frame, end_frame;
        PartKey key;
        std::size_t directions;  // offset into pending_directions_, or kNone
    };
    static constexpr std::size_t kNone = ~std::size_t(0);
    std::array<std::vector<Pending>, kPartCount> pending_;
    std::vector<DirectionCell> pending_directions_;
    std::vector<std::int64_t> clip_ids_;
    std::array<LargeArray<IndexedSegment>, kPartCount> segments_;
    std::vector<std::size_t> clip_frames_;         // first frame's row in frame_directions_, per clip
    std::vector<std::uint8_t> directed_;           // per clip: has_directions
    LargeArray<DirectionCell> frame_directions_;   // kBoneCount a frame
    std::array<std::vector<std::uint32_t>, kPartCount> clip_starts_;  // clip_count + 1 offsets
    static constexpr std::size_t kPartSets = 1u << kPartCount;
    mutable std::array<std::mutex, kPartSets> building_;  // per set: held while it is built
    mutable std::array<std::unique_ptr<CombinationIndex>, kPartSets> combinations_;  // written under building_
    mutable std::array<std::atomic<const CombinationIndex*>, kPartSets> built_{};     // published once built
    bool finished_ = false;
};

}  // namespace posesketch
