#include "cell_boundary.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "plane_rotation.h"

namespace posesketch::quality {
namespace {

constexpr int kBisections = 20;

// The first angle in direction `sign` at which the cells differ from `base`.
double first_change(glm::dvec2 drawn, const BoneCells& cells, double cap,
                    const std::vector<std::array<int, 2>>& base, double sign, double limit_deg) {
    const auto differs = [&](double deg) {
        return candidate_cells(rotate(drawn, sign * deg), cells, cap, 0.0) != base;
    };
    // A drawing exactly on a boundary includes the cells of both sides, so
    // any turn at all changes them: distance 0.
    if (differs(1e-6)) return 0.0;
    double same = 0.0;
    for (double deg = kBoundaryScanStepDeg; deg <= limit_deg + kBoundaryScanStepDeg;
         deg += kBoundaryScanStepDeg) {
        if (!differs(deg)) {
            same = deg;
            continue;
        }
        double changed = deg;
        for (int i = 0; i < kBisections; ++i) {
            const double mid = 0.5 * (same + changed);
            (differs(mid) ? changed : same) = mid;
        }
        return changed;
    }
    return std::numeric_limits<double>::infinity();
}

}  // namespace

double boundary_distance_deg(glm::dvec2 drawn, const BoneCells& cells, double polar_cap_deg,
                             double limit_deg) {
    const auto base = candidate_cells(drawn, cells, polar_cap_deg, 0.0);
    const double ccw = first_change(drawn, cells, polar_cap_deg, base, 1.0, limit_deg);
    if (ccw == 0.0) return 0.0;
    return std::min(ccw, first_change(drawn, cells, polar_cap_deg, base, -1.0, std::min(ccw, limit_deg)));
}

std::array<double, kBoneCount> bone_boundary_distances_deg(const Sketch& sketch,
                                                           const IndexConfig& config,
                                                           double limit_deg) {
    std::array<double, kBoneCount> out;
    out.fill(std::numeric_limits<double>::infinity());
    for (int p = 0; p < kPartCount; ++p) {
        const auto bones = part_bones(static_cast<Part>(p));
        for (int i = 0; i < 2; ++i) {
            if (const auto drawn = sketch.bone(bones[i]))
                out[static_cast<int>(bones[i])] = boundary_distance_deg(
                    *drawn, config.cells[p][i], config.polar_cap_for(static_cast<Part>(p)), limit_deg);
        }
    }
    return out;
}

double sketch_boundary_distance_deg(const Sketch& sketch, const IndexConfig& config,
                                    double limit_deg) {
    const auto distances = bone_boundary_distances_deg(sketch, config, limit_deg);
    return *std::min_element(distances.begin(), distances.end());
}

const char* boundary_bin_name(BoundaryBin bin) {
    switch (bin) {
        case BoundaryBin::under_5: return "<5°";
        case BoundaryBin::from_5_to_15: return "5–15°";
        case BoundaryBin::over_15: return ">15°";
    }
    return "?";
}

BoundaryBin boundary_bin(double distance_deg) {
    if (distance_deg < 5.0) return BoundaryBin::under_5;
    if (distance_deg <= 15.0) return BoundaryBin::from_5_to_15;
    return BoundaryBin::over_15;
}

}  // namespace posesketch::quality
