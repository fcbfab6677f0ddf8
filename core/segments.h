// Segments (METHOD §3): maximal runs of consecutive frames of one clip in which
// one part keeps one key. Built as frames stream in; runs shorter than the
// configured minimum duration are dropped.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "part_keys.h"
#include "roles.h"

namespace posesketch {

struct Segment {
    Part part;
    PartKey key;
    long start_frame;  // 0-based
    long end_frame;    // inclusive
};

class SegmentBuilder {
public:
    using Sink = std::function<void(const Segment&)>;
    // min_frames: runs with fewer frames are dropped (1 keeps everything).
    SegmentBuilder(long min_frames, Sink sink);
    void add_frame(const std::array<PartKey, kPartCount>& keys);
    // Emits the open runs. Call once after the last frame.
    void finish();

private:
    long min_frames_;
    Sink sink_;
    long frame_ = 0;
    std::array<PartKey, kPartCount> key_{};
    std::array<long, kPartCount> start_{};
};

// Frames a run must have to last at least min_seconds at this frame time.
long min_segment_frames(double min_seconds, double frame_time);

}  // namespace posesketch
