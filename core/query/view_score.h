// The shape score of a frame against a drawing seen from another view
// (METHOD §7): the mean over the drawn bones of the angle between the drawn
// bone and the frame's bone projected on the view's picture plane
// (x = cos ψ · left − sin ψ · forward, y = up), the best over every view
// within the tolerance. A bone seen end-on counts 90° (as shape_distance).
//
// The direction cells an index holds are frontal projections, which keep no
// depth, so a search from another view scores from the frames' vectors.
#pragma once

#include <vector>

#include "features/body_frame.h"
#include "query/sketch.h"

namespace posesketch {

class ViewedDrawing {
public:
    ViewedDrawing(const Sketch& sketch, double view_deg, double tolerance_deg);

    // The score of one frame in degrees, and the view it was best from.
    struct Fit {
        double score = 0.0;
        double view_deg = 0.0;
    };
    Fit fit(const BoneFrame& frame, UpAxis up) const;
    // The same over views kCoarseStepDeg apart only: never below fit's score,
    // and cheap enough to sift every frame with before fit ranks the best.
    Fit coarse_fit(const BoneFrame& frame, UpAxis up) const;
    bool has_range() const { return tolerance_deg_ > 0.0; }

private:
    double at_view(const double* left, const double* forward, const double* up, double view_deg) const;
    Fit best(const BoneFrame& frame, UpAxis up, bool refine) const;

    std::vector<int> bones_;       // drawn bones
    std::vector<double> drawn_;    // their drawn angles, radians
    double view_deg_, tolerance_deg_;
};

}  // namespace posesketch
