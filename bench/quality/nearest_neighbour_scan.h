// The baseline that needs no keys: every frame of the corpus scored against
// the drawing by the shape distance of ranking.h (mean over drawn bones of
// the 2D angle between the drawn bone and the frame's frontal-projected bone;
// a bone that projects to a point counts as 90 degrees), best first.
//
// It scans the features held in memory (the same float vectors an import
// stores in frame_vectors). Each frame's projected bone angles are computed
// once, so a query costs one subtraction per bone and frame.
#pragma once

#include <vector>

#include "corpus.h"
#include "quality_scores.h"
#include "query/sketch.h"

namespace posesketch::quality {

class NearestNeighbourScan {
public:
    // turn_deg: every frame's body turned by it about the up axis before it
    // is projected (query_generator.h), for drawings seen from another view.
    explicit NearestNeighbourScan(const Corpus& corpus, double turn_deg = 0.0);

    // The `count` closest frames that lie at least 0.25 s apart within a clip
    // (a closer frame of the same clip as one already taken is passed over),
    // as results of one frame each. Ties go to the earlier frame in corpus
    // order.
    std::vector<RankedResult> nearest(const Sketch& sketch, int count) const;

private:
    struct FrameRef {
        int clip;
        long frame;
    };
    std::vector<FrameRef> frames_;
    std::vector<long> clip_offset_;
    std::vector<long> window_;  // per clip, frames that make 0.25 s
    // Per frame, per bone: angle of the projection in degrees, NaN when the
    // bone projects to a point.
    std::vector<double> angle_;
};

}  // namespace posesketch::quality
