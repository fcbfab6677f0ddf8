// The demo clips: short, smooth motions whose names say what a sketch of them
// should find (METHOD's angle conventions decide what "arms raised" or "to the
// right" means), made from nothing but code.
#pragma once

#include <vector>

#include "demo_pose.h"

namespace posesketch::demo {

constexpr double kDemoFrameTime = 1.0 / 30.0;

struct DemoClip {
    const char* name;         // also the file name, without .bvh
    const char* description;  // one line, for the program's output
    double seconds;
    PoseSpec (*pose)(double t);  // t in seconds from the clip's start
};

// In the order the program writes them.
const std::vector<DemoClip>& demo_clips();

// Frames a clip has at kDemoFrameTime, the first at t = 0.
long demo_frame_count(const DemoClip& clip);

}  // namespace posesketch::demo
