// How well a drawing's bone lengths fit a frame (issue 15's "what a short
// drawn bone says"): a drawn bone much shorter than the others points toward
// or away from the viewer, which its direction alone cannot tell. The fit
// compares each drawn bone's length, relative to the mean drawn bone, with
// the frame's same bone projected on the picture plane of the view, relative
// to the mean of those: the mean absolute difference, 0 for a drawing that is
// an exact projection at any scale. The shape ranking adds it, weighted, to
// its angle score (SearchOptions::length_weight_deg; query/search_passes.h).
//
// Measured on the quality benchmark before it was adopted (drawn lengths
// jittered ±40%): +2 to +13 points of hit@10 at every level
// (docs/quality-bench.md).
#pragma once

#include "features/body_frame.h"
#include "query/sketch.h"

namespace posesketch {

// view_deg as SearchOptions::view_deg (0 the front). 0 when the drawing has
// no bone of some length or the frame's drawn bones all project to points.
double length_mismatch(const Sketch& sketch, const BoneFrame& frame, UpAxis up, double view_deg);

}  // namespace posesketch
