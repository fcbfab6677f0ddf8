// The frame of a run closest to a drawing, by the shape score from direction
// cells (query/shape_score.h), and the same distance over unrounded bone
// vectors that it stands for. Pure functions, but for those that read a
// run's frames through a FrameSource.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "features/body_frame.h"
#include "features/direction_cells.h"
#include "query/search_options.h"
#include "query/shape_score.h"
#include "query/sketch.h"

namespace posesketch {

class SegmentIndex;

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
// (frame_direction_cells). Throws InconsistentIndex naming the clip and
// frames when the source does not return all of them.
ShapeFit closest_frame(const DrawingCells& drawing, FrameSource& frames, std::int64_t clip_id, long start_frame,
                       long end_frame, std::vector<BoneFrame>& buffer);

// The same for a clip of `index` (dense number): from the cells it holds for
// the clip, and through the frames only for a clip it holds none of
// (SegmentIndex::has_directions); nullopt as closest_frame_within.
std::optional<ShapeFit> closest_indexed_frame(const DrawingCells& drawing, const SegmentIndex& index,
                                              FrameSource& frames, std::uint32_t clip, long start_frame,
                                              long end_frame, std::vector<BoneFrame>& buffer, ScoreUnits enough);

// The same by clip_id, with no limit. Throws InconsistentIndex for a clip
// the index holds no segment of.
ShapeFit closest_frame(const DrawingCells& drawing, const SegmentIndex& index, FrameSource& frames,
                       std::int64_t clip_id, long start_frame, long end_frame, std::vector<BoneFrame>& buffer);

}  // namespace posesketch
