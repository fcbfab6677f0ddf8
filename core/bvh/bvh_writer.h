// Writes BVH text: a skeleton's HIERARCHY, then MOTION rows. Numbers are
// written in their shortest round-trip form, so parse(write(x)) == x exactly;
// used to export frame ranges, to make the demo clips, and in tests.
#pragma once

#include <ostream>
#include <string>

#include "bvh/skeleton.h"

namespace posesketch {

// HIERARCHY ... MOTION, Frames:, Frame Time:. Indents with tabs.
void write_bvh_header(std::ostream& out, const Skeleton& skeleton, long frame_count,
                      double frame_time);
// One MOTION row of skeleton.channel_count values, space-separated, newline.
void write_bvh_frame(std::ostream& out, const double* values, int count);
// Shortest text that parses back to exactly v ("0", "-2.47945e-15", "90").
std::string format_number(double v);

}  // namespace posesketch
