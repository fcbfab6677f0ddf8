// Time intersections of per-part segment lists (METHOD §5), clip by clip.
// These are the operations METHOD §5 names, on whole lists; the search itself
// reaches the same results through combination indexes (combination_index.h)
// without building the per-part lists, and uses only part_count from here.
//
// A MatchInterval is a run of frames of one clip together with the key each
// matched part has there. Every list handled here is sorted by (clip, start)
// and its intervals are disjoint; every function keeps both properties.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "part_keys.h"
#include "roles.h"
#include "search.h"

namespace posesketch {

using PartMask = unsigned;  // bit p set = Part p matched
constexpr PartMask part_bit(Part p) { return 1u << static_cast<int>(p); }
int part_count(PartMask mask);

struct MatchInterval {
    std::int64_t clip_id = 0;
    long start_frame = 0;
    long end_frame = 0;  // inclusive
    PartMask parts = 0;
    std::array<PartKey, kPartCount> keys{};  // meaningful only for parts in `parts`

    long frame_count() const { return end_frame - start_frame + 1; }
};

// The union of one part's lookups over its candidate keys, as MatchIntervals
// of that part. A part's segments never overlap (each frame has one key), so
// the union is a sorted merge; overlapping input means the index is broken
// and is reported as std::runtime_error naming the clip and frames.
std::vector<MatchInterval> union_of_segments(Part part, std::vector<ClipInterval> segments);

// Intersection in time: for every pair of intervals of the same clip that
// overlap, their common frames, carrying the parts and keys of both.
std::vector<MatchInterval> interval_join(const std::vector<MatchInterval>& a,
                                         const std::vector<MatchInterval>& b);

// Cuts the frames covered by any of the lists into maximal pieces over which
// the set of covering lists (and so the matched parts and their keys) does not
// change. Each frame lands in exactly one piece, so a frame is never reported
// twice with different sets of matched parts. The lists must cover disjoint
// parts (one list per part, or joins of disjoint parts).
std::vector<MatchInterval> overlay(const std::vector<const std::vector<MatchInterval>*>& lists);

}  // namespace posesketch
