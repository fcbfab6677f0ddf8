// Ordering search results (METHOD §5), and the shape distance between a drawing
// and a frame. Pure functions, but for those that read a run's frames.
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
#include "segment_index.h"
#include "shape_score.h"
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
// viewer) counts as 90 degrees: it is as far from every drawing. The shape
// ranking scores the same mean from the frame's direction cells
// (shape_score.h), within 0.008° of this one over the unrounded vectors.
double shape_distance(const Sketch& sketch, const BoneFrame& frame, UpAxis up);

struct ShapeFit {
    long best_frame = 0;   // frame number
    ScoreUnits units = 0;  // its shape score, summed over the drawn bones (shape_score.h)
    double score = 0.0;    // the same as a mean angle in degrees
};

// The frame of frames [start_frame, end_frame] closest to the drawing by the
// shape score, from their direction cells (`cells`: kBoneCount a frame, from
// start_frame on, as SegmentIndex::directions gives them); the earliest one
// on ties. end_frame must not be before start_frame.
ShapeFit closest_frame(const DrawingCells& drawing, const DirectionCell* cells, long start_frame, long end_frame);

// The same, when only a score of at most `enough` matters: nullopt when every
// frame scores above it, found without finishing those frames' sums.
std::optional<ShapeFit> closest_frame_within(const DrawingCells& drawing, const DirectionCell* cells,
                                             long start_frame, long end_frame, ScoreUnits enough);

// The same over frames of a clip read through a FrameSource into `buffer`
// (reused between calls), their cells made as an import makes them
// (frame_direction_cells). Throws std::runtime_error naming the clip and
// frames when the source does not return all of them (the index is
// inconsistent).
ShapeFit closest_frame(const DrawingCells& drawing, FrameSource& frames, std::int64_t clip_id, long start_frame,
                       long end_frame, std::vector<BoneFrame>& buffer);

// The same for a clip of `index` (dense number): from the cells it holds for
// the clip, and through the frames only for a clip it holds none of
// (SegmentIndex::has_directions); nullopt as closest_frame_within.
std::optional<ShapeFit> closest_indexed_frame(const DrawingCells& drawing, const SegmentIndex& index,
                                              FrameSource& frames, std::uint32_t clip, long start_frame,
                                              long end_frame, std::vector<BoneFrame>& buffer, ScoreUnits enough);

// The same by clip_id, with no limit. Throws std::runtime_error for a clip
// the index holds no segment of.
ShapeFit closest_frame(const DrawingCells& drawing, const SegmentIndex& index, FrameSource& frames,
                       std::int64_t clip_id, long start_frame, long end_frame, std::vector<BoneFrame>& buffer);

}  // namespace posesketch
