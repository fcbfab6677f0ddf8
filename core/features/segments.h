// Segments (METHOD §3): maximal runs of consecutive frames of one clip in which
// one part keeps one key, each with the cells of its bones' projected
// directions frame by frame (features/direction_cells.h). Built as frames stream in; runs
// shorter than the configured minimum duration are dropped.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "features/direction_cells.h"
#include "features/part_keys.h"
#include "rig/roles.h"

namespace posesketch {

struct Segment {
    Part part;
    PartKey key;
    long start_frame;  // 0-based
    long end_frame;    // inclusive
    // Per frame, the direction cells of the part's two bones (part_bones
    // order, features/direction_cells.h); empty when the frames' directions were not given.
    std::vector<DirectionCell> directions;
};

class SegmentBuilder {
public:
    using Sink = std::function<void(const Segment&)>;
    // min_frames: runs with fewer frames are dropped (1 keeps everything).
    SegmentBuilder(long min_frames, Sink sink);
    // cells: each bone's direction cell on this frame (frame_direction_cells);
    // without them the segments carry none.
    void add_frame(const std::array<PartKey, kPartCount>& keys,
                   const std::array<DirectionCell, kBoneCount>* cells = nullptr);
    // Emits the open runs. Call once after the last frame.
    void finish();

private:
    long min_frames_;
    Sink sink_;
    long frame_ = 0;
    std::array<PartKey, kPartCount> key_{};
    std::array<long, kPartCount> start_{};
    std::array<std::vector<DirectionCell>, kPartCount> directions_;
    bool directed_ = false;  // every frame so far came with directions
    void emit(int part, long end_frame);
};

// Frames a run must have to last at least min_seconds at this frame time.
long min_segment_frames(double min_seconds, double frame_time);

}  // namespace posesketch
