// A random SegmentIndex with direction cells, for the index's tests: clips
// with keys from a small alphabet, cells that turn a little from frame to
// frame (now and then across the wrap, now and then none), and in some
// clips gaps where a short run left no segment (such a clip has no
// directions).
#pragma once

#include <memory>
#include <random>

#include "index/segment_index.h"

namespace posesketch::testing {

// `clips` clips of 1 to max_frames frames each, keys 1 to 3, ids increasing
// from 1 to 5 with gaps; finished.
std::shared_ptr<SegmentIndex> random_index_with_directions(std::mt19937& rng, int clips, long max_frames);

}  // namespace posesketch::testing
