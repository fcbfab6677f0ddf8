#include "features/part_keys.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace posesketch {

namespace {

constexpr int kCellBits = 9;
constexpr int kCellMask = (1 << kCellBits) - 1;

// Config sizes such as 360/7 are not exact in binary; without this slack
// ceil(360 / (360/7)) could come out 8 instead of 7.
constexpr double kCountSlack = 1e-9;

int cell_count(double span_deg, double cell_deg) {
    if (!(cell_deg > 0.0) || !std::isfinite(cell_deg))
        throw std::invalid_argument("cell size must be a positive number of degrees, got " +
                                    std::to_string(cell_deg));
    double count = std::ceil(span_deg / cell_deg - kCountSlack);
    if (count < 1.0) return 1;
    if (count > kCellMask) return kCellMask;
    return static_cast<int>(count);
}

// floor(angle / cell) within [0, count - 1]. Angles at or past the end (θ that
// rounded up to 360, φ = 180) belong to the last cell; NaN never converts to
// int (that would be undefined) and goes to cell 0.
int clamped_cell(double angle_deg, double cell_deg, int count) {
    double cell = std::floor(angle_deg / cell_deg);
    if (!(cell >= 0.0)) return 0;
    if (cell >= count - 1) return count - 1;
    return static_cast<int>(cell);
}

}  // namespace

PartKey pack_key(const KeyCells& cells) {
    PartKey key = 0;
    for (int cell : cells) {
        if (cell < 0 || cell > kCellMask)
            throw std::invalid_argument("key cell " + std::to_string(cell) + " is outside [0, 511]");
        key = (key << kCellBits) | cell;
    }
    return key;
}

KeyCells unpack_key(PartKey key) {
    KeyCells cells{};
    for (int i = 3; i >= 0; --i) {
        cells[i] = static_cast<int>(key & kCellMask);
        key >>= kCellBits;
    }
    return cells;
}

std::string key_text(PartKey key) {
    KeyCells cells = unpack_key(key);
    return std::to_string(cells[0]) + "," + std::to_string(cells[1]) + "," + std::to_string(cells[2]) + "," +
           std::to_string(cells[3]);
}

int horizontal_cell_count(double cell_deg) { return cell_count(360.0, cell_deg); }
int vertical_cell_count(double cell_deg) { return cell_count(180.0, cell_deg); }

int horizontal_cell(double theta_deg, double phi_deg, double cell_deg, double polar_cap_deg) {
    int count = horizontal_cell_count(cell_deg);
    if (polar_cap_deg > 0.0 && (phi_deg < polar_cap_deg || phi_deg > 180.0 - polar_cap_deg)) return count;
    // A θ a hair below 0 is the same direction as one a hair below 360.
    if (theta_deg < 0.0) theta_deg += 360.0;
    return clamped_cell(theta_deg, cell_deg, count);
}

int vertical_cell(double phi_deg, double cell_deg) {
    return clamped_cell(phi_deg, cell_deg, vertical_cell_count(cell_deg));
}

PartKey part_key(Part part, const BoneAngles& angles, const IndexConfig& config) {
    const auto bones = part_bones(part);
    const auto& part_cells = config.cells[static_cast<int>(part)];
    const double cap = config.polar_cap_for(part);
    KeyCells cells{};
    for (int i = 0; i < 2; ++i) {
        int bone = static_cast<int>(bones[i]);
        double theta = angles.horizontal_deg[bone];
        double phi = angles.vertical_deg[bone];
        cells[2 * i] = horizontal_cell(theta, phi, part_cells[i].horizontal_deg, cap);
        cells[2 * i + 1] = vertical_cell(phi, part_cells[i].vertical_deg);
    }
    return pack_key(cells);
}

std::array<PartKey, kPartCount> frame_keys(const BoneAngles& angles, const IndexConfig& config) {
    std::array<PartKey, kPartCount> keys{};
    for (int p = 0; p < kPartCount; ++p) keys[p] = part_key(static_cast<Part>(p), angles, config);
    return keys;
}

}  // namespace posesketch
