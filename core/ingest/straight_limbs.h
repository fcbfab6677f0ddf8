// A check of the rig mapping over a whole clip: an arm or a leg whose two
// bones stay in line in (nearly) every frame. No real elbow or knee stays
// straight through a take, but two pieces of one bone do (a forearm split
// into lowerarm01 -> lowerarm02 mapped as upper arm and forearm), and the
// index would look sound. Such a clip is imported as it is, with a warning
// naming the joints, so that the mapping can be checked (or overridden).
//
// Thresholds, from the shared corpus: a limb counts as straight in a frame
// when its bones are within 0.5° of each other, and is reported when it is
// straight in at least 99% of the frames of a clip of 10 frames or more.
// Locked knees and elbows are real (Bandai Namco's solver holds them at
// exactly 0° in up to 85% of a clip's frames), but no clip of the corpus
// comes near 99%; pieces of one bone stay within float rounding of 0°.
// Shorter clips are single poses (a rest pose, a T-pose) and are not judged.
#pragma once

#include <array>
#include <vector>

#include "base/clip_warning.h"
#include "bvh/skeleton.h"
#include "features/body_frame.h"
#include "rig/rig_mapping.h"

namespace posesketch {

class StraightLimbCheck {
public:
    static constexpr double kMaxAngleDeg = 0.5;
    static constexpr double kMinShare = 0.99;
    static constexpr long kMinFrames = 10;

    void add_frame(const BoneFrame& frame);
    // A straight_limb warning per limb straight in at least kMinShare of the
    // frames, naming its joints in skeleton (mapping: indices into it).
    void report(const Skeleton& skeleton, const RigMapping& mapping, std::vector<ClipWarning>& warnings) const;

    long frames() const { return frames_; }
    // Frames in which limb (right arm, left arm, right leg, left leg) was straight.
    long straight_frames(int limb) const { return straight_[limb]; }

private:
    long frames_ = 0;
    std::array<long, 4> straight_{};
};

}  // namespace posesketch
