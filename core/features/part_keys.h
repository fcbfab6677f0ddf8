// Quantized part keys (METHOD §3): H = (floor(θ1/a), floor(φ1/b), floor(θ2/c),
// floor(φ2/d)), packed into one integer of four 9-bit cells, θ1 highest, so
// that SQL can read a key without the extension:
//   key >> 27, (key >> 18) & 511, (key >> 9) & 511, key & 511.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "features/body_frame.h"
#include "features/index_config.h"
#include "rig/roles.h"

namespace posesketch {

using PartKey = std::int64_t;
using KeyCells = std::array<int, 4>;  // θ1, φ1, θ2, φ2 cells

PartKey pack_key(const KeyCells& cells);
KeyCells unpack_key(PartKey key);
// "2,1,0,1"
std::string key_text(PartKey key);

int horizontal_cell_count(double cell_deg);
int vertical_cell_count(double cell_deg);
// The θ cell of an angle; the polar cell (= horizontal_cell_count) when the
// cap is on and φ lies within it of a pole.
int horizontal_cell(double theta_deg, double phi_deg, double cell_deg, double polar_cap_deg);
int vertical_cell(double phi_deg, double cell_deg);

// With the part's own cells and polar cap (config.polar_cap_for(part)).
PartKey part_key(Part part, const BoneAngles& angles, const IndexConfig& config);
std::array<PartKey, kPartCount> frame_keys(const BoneAngles& angles, const IndexConfig& config);

}  // namespace posesketch
