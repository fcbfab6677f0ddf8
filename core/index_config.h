// The index's settings (METHOD §3): cell sizes per part and bone, the minimum
// segment duration, and the optional polar cap for near-vertical bones. They
// are stored in the database, never compiled into a search.
#pragma once

#include <array>
#include <string>

#include "roles.h"

namespace posesketch {

struct BoneCells {
    double horizontal_deg = 90.0;  // a (or c): width of a θ cell
    double vertical_deg = 90.0;    // b (or d): height of a φ cell
};

inline bool operator==(const BoneCells& x, const BoneCells& y) {
    return x.horizontal_deg == y.horizontal_deg && x.vertical_deg == y.vertical_deg;
}
inline bool operator!=(const BoneCells& x, const BoneCells& y) { return !(x == y); }

struct IndexConfig {
    // Per part, its two bones' cells: {a, b} for the first, {c, d} for the second.
    std::array<std::array<BoneCells, 2>, kPartCount> cells{};
    // Segments shorter than this are not stored (METHOD §3; the paper tried 0–0.5 s).
    double min_segment_seconds = 0.0;
    // 0 = off (the paper). When > 0, a bone within this many degrees of straight
    // up or down gets the "polar" horizontal cell (number = cells around), in
    // which θ is not split: its θ is noise there.
    double polar_cap_deg = 0.0;

    // Canonical JSON, the form stored in the database:
    // {"cells":{"right_arm":{"horizontal_deg":[90,90],"vertical_deg":[90,90]},...},
    //  "min_segment_seconds":0,"polar_cap_deg":0}
    std::string to_json() const;
};

inline bool operator==(const IndexConfig& x, const IndexConfig& y) {
    return x.cells == y.cells && x.min_segment_seconds == y.min_segment_seconds &&
           x.polar_cap_deg == y.polar_cap_deg;
}
inline bool operator!=(const IndexConfig& x, const IndexConfig& y) { return !(x == y); }

// Applies a JSON object of changes onto base. Accepts per part either one
// number for both bones ({"torso": {"vertical_deg": 30}}) or a pair, the key
// "all" for every part, plus "min_segment_seconds" and "polar_cap_deg".
// Cell sizes must lie in [1, 360] (horizontal) or [1, 180] (vertical); a size
// that does not divide the circle evenly leaves a narrower last cell.
// Throws std::invalid_argument naming the problem.
IndexConfig apply_index_config_json(const IndexConfig& base, const std::string& json_text);

}  // namespace posesketch
