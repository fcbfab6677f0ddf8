// The clips a search may return: every clip, or the clip_ids a query names
// (sketch_search's `clip_id = ?` and `clip_id IN (...)` constraints). The
// search applies it while it selects, so that its limit counts only allowed
// clips; anything that runs a search (a sequence of drawings too) takes one.
#pragma once

#include <cstdint>
#include <vector>

#include "segment_index.h"

namespace posesketch {

class AllowedClips {
public:
    // Every clip.
    AllowedClips() = default;
    // Only these (in any order, repeats allowed; none at all allows nothing).
    static AllowedClips only(std::vector<std::int64_t> clip_ids);

    bool every_clip() const { return every_clip_; }
    bool allows(std::int64_t clip_id) const;
    // By the index's dense clip numbers: one flag a clip, empty for every clip.
    std::vector<std::uint8_t> dense_flags(const SegmentIndex& index) const;

private:
    bool every_clip_ = true;
    std::vector<std::int64_t> clip_ids_;  // sorted, unique
};

}  // namespace posesketch
