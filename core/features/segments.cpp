#include "features/segments.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>


namespace posesketch {

SegmentBuilder::SegmentBuilder(long min_frames, Sink sink)
    : min_frames_(min_frames < 1 ? 1 : min_frames), sink_(std::move(sink)) {}

void SegmentBuilder::emit(int part, long end_frame) {
    if (end_frame - start_[part] + 1 < min_frames_) return;
    Segment s{static_cast<Part>(part), key_[part], start_[part], end_frame, {}};
    if (directed_) s.directions.swap(directions_[part]);
    sink_(s);
}

void SegmentBuilder::add_frame(const std::array<PartKey, kPartCount>& keys,
                               const std::array<DirectionCell, kBoneCount>* cells) {
    directed_ = (frame_ == 0 || directed_) && cells != nullptr;
    for (int p = 0; p < kPartCount; ++p) {
        if (frame_ == 0 || keys[p] != key_[p]) {
            if (frame_ > 0) emit(p, frame_ - 1);
            key_[p] = keys[p];
            start_[p] = frame_;
            directions_[p].clear();
        }
        if (directed_)
            for (Bone b : part_bones(static_cast<Part>(p)))
                directions_[p].push_back((*cells)[static_cast<int>(b)]);
    }
    ++frame_;
}

void SegmentBuilder::finish() {
    if (frame_ > 0)
        for (int p = 0; p < kPartCount; ++p) emit(p, frame_ - 1);
    // Ready for the next clip; a second finish() emits nothing.
    frame_ = 0;
}

long min_segment_frames(double min_seconds, double frame_time) {
    if (std::isnan(min_seconds)) throw std::invalid_argument("minimum segment duration is not a number");
    if (min_seconds <= 0.0) return 1;
    if (!(frame_time > 0.0) || !std::isfinite(frame_time))
        throw std::invalid_argument("frame time must be a positive number of seconds, got " +
                                    std::to_string(frame_time));
    // BVH files write the frame time rounded (0.0333333 for 1/30 s), so a
    // duration that is a whole number of frames comes out a few millionths
    // over it; one part in 10^4 of slack absorbs that, so 0.1 s at 30 fps is
    // 3 frames and not 4.
    constexpr double kRelativeSlack = 1e-4;
    double frames = std::ceil(min_seconds / frame_time * (1.0 - kRelativeSlack));
    constexpr double kMostFrames = 1e15;  // beyond any clip; keeps the conversion defined
    if (!(frames < kMostFrames)) return static_cast<long>(kMostFrames);
    return frames < 1.0 ? 1 : static_cast<long>(frames);
}

}  // namespace posesketch
