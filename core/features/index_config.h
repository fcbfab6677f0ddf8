// The index's settings (METHOD §3): cell sizes per part and bone, the minimum
// segment duration, and the optional polar cap for near-vertical bones. They
// are stored in the database, never compiled into a search.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "rig/roles.h"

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
    // which θ is not split: its θ is noise there. This is the cap of every part
    // that has no cap of its own in part_polar_cap_deg.
    double polar_cap_deg = 0.0;
    // A part's own cap, by Part; unset = polar_cap_deg. A shared cap suits the
    // near-vertical torso but puts its edge where hanging arms and standing
    // legs sit (docs/index-stats.md), hence one per part.
    std::array<std::optional<double>, kPartCount> part_polar_cap_deg{};

    // The cap part_key and candidate_keys use for the part's two bones.
    double polar_cap_for(Part part) const {
        const auto& own = part_polar_cap_deg[static_cast<int>(part)];
        return own ? *own : polar_cap_deg;
    }

    // Canonical JSON, the form stored in the database:
    // {"cells":{"right_arm":{"horizontal_deg":[90,90],"vertical_deg":[90,90]},...},
    //  "min_segment_seconds":0,"polar_cap_deg":0}
    // The top-level "polar_cap_deg" is the cap most parts use (the smallest of
    // a tie); a part with another cap carries it in its cells entry:
    // "torso":{"horizontal_deg":[90,90],"vertical_deg":[90,90],"polar_cap_deg":15}.
    // So configs whose parts use the same caps are written alike, however
    // polar_cap_deg and part_polar_cap_deg were set.
    std::string to_json() const;
};

// Caps compare by what each part uses: polar_cap_deg on its own is only how
// they were written down.
inline bool operator==(const IndexConfig& x, const IndexConfig& y) {
    if (!(x.cells == y.cells && x.min_segment_seconds == y.min_segment_seconds)) return false;
    for (int p = 0; p < kPartCount; ++p)
        if (x.polar_cap_for(static_cast<Part>(p)) != y.polar_cap_for(static_cast<Part>(p))) return false;
    return true;
}
inline bool operator!=(const IndexConfig& x, const IndexConfig& y) { return !(x == y); }

// Applies a JSON object of changes onto base. Accepts per part either one
// number for both bones ({"torso": {"vertical_deg": 30}}) or a pair, and the
// part's own cap ({"torso": {"polar_cap_deg": 15}}); the key "all" for every
// part, plus "min_segment_seconds" and "polar_cap_deg". A top-level
// "polar_cap_deg", like "all": {"polar_cap_deg": ...}, sets the cap of every
// part, dropping the parts' own caps, before any named part's cap applies:
// {"polar_cap_deg": 0, "torso": {"polar_cap_deg": 15}} caps the torso only,
// whatever the base. Cell sizes must lie in [1, 360] (horizontal) or [1, 180]
// (vertical); a size that does not divide the circle evenly leaves a narrower
// last cell. Caps lie in [0, 45). Throws std::invalid_argument naming the
// problem.
IndexConfig apply_index_config_json(const IndexConfig& base, const std::string& json_text);

}  // namespace posesketch
