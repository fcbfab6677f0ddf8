// The keys a drawing allows, part by part (METHOD §4): the first step of
// every search, and what every later step asks "may this part hold this key?".
#pragma once

#include <algorithm>
#include <array>
#include <vector>

#include "features/index_config.h"
#include "features/part_keys.h"
#include "query/sketch.h"
#include "rig/roles.h"

namespace posesketch {

struct CandidateKeys {
    PartMask drawn = 0;                                 // the parts the sketch constrains
    std::array<std::vector<PartKey>, kPartCount> keys;  // per part, sorted; empty for undrawn parts

    // Per part, its keys, or null for an undrawn part (CombinationIndex::matching).
    std::array<const std::vector<PartKey>*, kPartCount> per_part() const {
        std::array<const std::vector<PartKey>*, kPartCount> out{};
        for (int p = 0; p < kPartCount; ++p)
            if (drawn & (1u << p)) out[p] = &keys[p];
        return out;
    }
    bool allows(int part, PartKey key) const {
        return std::binary_search(keys[part].begin(), keys[part].end(), key);
    }
};

// Every constrained part's candidate keys at the tolerance, seen from the
// view (the front by default). Throws std::invalid_argument when the sketch
// constrains no part.
CandidateKeys candidate_keys_of(const Sketch& sketch, const IndexConfig& config, double tolerance_deg,
                                const SketchView& view = {});

}  // namespace posesketch
