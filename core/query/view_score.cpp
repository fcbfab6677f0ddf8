// The shape score of a frame seen from another view (view_score.h).
#include "query/view_score.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace posesketch {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Views are tried this far apart over the tolerance, then the best one again
// in finer steps around it.
constexpr double kCoarseStepDeg = 10.0;
constexpr double kFineStepDeg = 1.0;

// The angle between two directions given in radians, in degrees [0, 180].
double between_deg(double a, double b) {
    return std::fabs(std::remainder(a - b, 2.0 * kPi)) * 180.0 / kPi;
}

}  // namespace

ViewedDrawing::ViewedDrawing(const Sketch& sketch, double view_deg, double tolerance_deg)
    : view_deg_(view_deg), tolerance_deg_(tolerance_deg) {
    for (int b = 0; b < kBoneCount; ++b)
        if (const auto d = sketch.bone(static_cast<Bone>(b))) {
            bones_.push_back(b);
            drawn_.push_back(std::atan2(d->y, d->x));
        }
}

double ViewedDrawing::at_view(const double* left, const double* forward, const double* up, double view_deg) const {
    double c = std::cos(view_deg * kPi / 180.0), s = std::sin(view_deg * kPi / 180.0);
    // Exact at the quarter turns, so that a bone pointing along the axis the
    // view looks down is seen end-on, not as a rounding error's direction.
    if (std::fmod(view_deg, 90.0) == 0.0) {
        c = std::round(c);
        s = std::round(s);
    }
    double total = 0.0;
    for (std::size_t i = 0; i < bones_.size(); ++i) {
        const double x = c * left[i] - s * forward[i];
        total += x == 0.0 && up[i] == 0.0 ? 90.0 : between_deg(drawn_[i], std::atan2(up[i], x));
    }
    return bones_.empty() ? 0.0 : total / static_cast<double>(bones_.size());
}

ViewedDrawing::Fit ViewedDrawing::fit(const BoneFrame& frame, UpAxis up) const { return best(frame, up, true); }
ViewedDrawing::Fit ViewedDrawing::coarse_fit(const BoneFrame& frame, UpAxis up) const { return best(frame, up, false); }

ViewedDrawing::Fit ViewedDrawing::best(const BoneFrame& frame, UpAxis up_axis, bool refine) const {
    const glm::dvec3 up = up_axis == UpAxis::z ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
    glm::dvec3 forward(frame.root_vector);
    forward -= up * glm::dot(forward, up);
    const double length = glm::length(forward);
    forward = length > 0.0 ? forward / length : (up_axis == UpAxis::z ? glm::dvec3(0, -1, 0) : glm::dvec3(0, 0, 1));
    const glm::dvec3 left = glm::cross(up, forward);
    double l[kBoneCount], f[kBoneCount], u[kBoneCount];
    for (std::size_t i = 0; i < bones_.size(); ++i) {
        const glm::dvec3 v(frame.bones[bones_[i]]);
        l[i] = glm::dot(v, left);
        f[i] = glm::dot(v, forward);
        u[i] = glm::dot(v, up);
    }
    Fit best{at_view(l, f, u, view_deg_), view_deg_};
    if (tolerance_deg_ <= 0.0) return best;
    const auto try_view = [&](double v) {
        const double score = at_view(l, f, u, v);
        if (score < best.score) best = {score, v};
    };
    const double lo = view_deg_ - tolerance_deg_, hi = view_deg_ + tolerance_deg_;
    for (double v = lo; v < hi; v += kCoarseStepDeg) try_view(v);
    try_view(hi);
    if (!refine) return best;
    const double centre = best.view_deg;
    for (double v = std::max(lo, centre - kCoarseStepDeg); v <= std::min(hi, centre + kCoarseStepDeg); v += kFineStepDeg)
        try_view(v);
    return best;
}

}  // namespace posesketch
