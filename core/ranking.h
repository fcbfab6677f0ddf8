// Ordering search results (METHOD §5), and the shape distance between a drawing
// and a frame. Pure functions, but for the one that reads a run's frames.
//
// RankMode::paper, the paper's ranking: more matched parts first (full matches
// before partial ones); within the same number of parts, frequency descending
// (more common poses first), then duration descending (longer first).
// RankMode::shape: more matched parts first, then the shape score ascending
// (closest to the drawing first). Both break ties by (clip_id, start_frame).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "body_frame.h"
#include "search.h"
#include "shape_bounds.h"
#include "sketch.h"

namespace posesketch {

// Whether a ranks strictly before b.
bool ranks_before(const SearchResult& a, const SearchResult& b, RankMode mode);

// Sorts by ranks_before and numbers the results 1, 2, ...
void rank_results(std::vector<SearchResult>& results, RankMode mode);

// Mean over the drawn bones (every bone whose two joints are drawn) of the
// angle in degrees, in [0, 180], between the drawn 2D bone and the frame's
// bone projected on the body's frontal plane (spanned by left = up × r and
// up). A bone that projects to a point (pointing straight at or away from the
// viewer) counts as 90 degrees: it is as far from every drawing.
double shape_distance(const Sketch& sketch, const BoneFrame& frame, UpAxis up);

struct ShapeFit {
    long best_frame = 0;  // frame number (first_frame + index of the closest frame)
    double score = 0.0;   // its shape_distance
};

// The frame of a run closest to the drawing; the earliest one on ties.
// frames must not be empty.
ShapeFit best_shape_fit(const Sketch& sketch, const std::vector<BoneFrame>& frames,
                        long first_frame, UpAxis up);

// The same over frames [start_frame, end_frame] of a clip, read through a
// FrameSource into `buffer` (reused between calls). Throws std::runtime_error
// naming the clip and frames when the source does not return all of them
// (the index is inconsistent).
ShapeFit best_shape_fit(const Sketch& sketch, FrameSource& frames, std::int64_t clip_id,
                        long start_frame, long end_frame, std::vector<BoneFrame>& buffer);

// The same fit when the frames' direction cells are known (`cells`:
// kBoneCount a frame, from start_frame on, as SegmentIndex::directions
// gives them), reading only the frames whose bound (shape_bounds.h) can still
// reach the best score seen or `enough`, closest bound first. Returns what
// the form above returns, or nullopt when the run's best score is above
// `enough` (it cannot make the cut), reading as few frames as it can either
// way: usually one range, the frames whose bound lies within the bounds'
// slack of the lowest. Throws like the form above when a frame is missing.
std::optional<ShapeFit> bounded_shape_fit(const Sketch& sketch, const DrawingBounds& bounds, FrameSource& frames,
                                          std::int64_t clip_id, long start_frame, long end_frame,
                                          const DirectionCell* cells, double enough, std::vector<BoneFrame>& buffer);

// The closest frame of frames [start_frame, end_frame] of a clip:
// bounded_shape_fit where `index` holds the clip's direction cells,
// best_shape_fit otherwise; nullopt when its score is above `enough`.
std::optional<ShapeFit> closest_frame(const Sketch& sketch, const DrawingBounds& bounds, const SegmentIndex& index,
                                      FrameSource& frames, std::int64_t clip_id, long start_frame, long end_frame,
                                      double enough, std::vector<BoneFrame>& buffer);

}  // namespace posesketch
