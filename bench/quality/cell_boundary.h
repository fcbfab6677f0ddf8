// How close a drawing lies to a cell boundary: the angle a drawn bone can turn
// in the drawing plane, either way, before the cells it stands for (at zero
// tolerance) change. With the default 90-degree cells that is its angle to the
// nearest axis of the drawing (dx = 0 or dy = 0); for other cell sizes it is
// found by stepping the direction and then bisecting the first change, so it
// works for whatever index configuration the database holds.
#pragma once

#include <array>
#include <limits>

#include <glm/vec2.hpp>

#include "features/index_config.h"
#include "query/sketch.h"

namespace posesketch::quality {

constexpr double kBoundaryScanStepDeg = 0.25;

// Degrees to the nearest change of candidate cells, to about 1e-6 degrees;
// +infinity when nothing changes within limit_deg.
double boundary_distance_deg(glm::dvec2 drawn, const BoneCells& cells, double polar_cap_deg,
                             double limit_deg);

// boundary_distance_deg of each drawn bone, in Bone order; +infinity for a
// bone not drawn or farther than limit_deg.
std::array<double, kBoneCount> bone_boundary_distances_deg(const Sketch& sketch,
                                                           const IndexConfig& config,
                                                           double limit_deg);

// The smallest boundary_distance_deg over every drawn bone of the sketch.
double sketch_boundary_distance_deg(const Sketch& sketch, const IndexConfig& config,
                                    double limit_deg);

enum class BoundaryBin { under_5, from_5_to_15, over_15 };
constexpr int kBoundaryBinCount = 3;
const char* boundary_bin_name(BoundaryBin bin);
// [0, 5) under_5, [5, 15] from_5_to_15, above 15 over_15.
BoundaryBin boundary_bin(double distance_deg);

}  // namespace posesketch::quality
