// The clips a search may return: every clip, or the clip_ids a query names
// (sketch_search's `clip_id = ?` and `clip_id IN (...)` constraints). The
// search applies it while it selects, so that its limit counts only allowed
// clips; anything that runs a search (a sequence of drawings too) takes one.
#pragma once

#include <cstdint>
#include <vector>

#include "index/segment_index.h"

namespace posesketch {

class AllowedClips {
public:
    // Every clip.
    AllowedClips() = default;
    // Only these (in any order, repeats allowed; none at all allows nothing).
    static AllowedClips only(std::vector<std::int64_t> clip_ids);

    bool every_clip() const { return every_clip_; }
    bool allows(std::int64_t clip_id) const;
    const std::vector<std::int64_t>& clip_ids() const { return clip_ids_; }  // when not every_clip

private:
    bool every_clip_ = true;
    std::vector<std::int64_t> clip_ids_;  // sorted, unique
};

// The same by an index's dense clip numbers, as the search's inner loops ask
// it: one flag a clip, none at all for every clip.
class DenseClipFilter {
public:
    DenseClipFilter() = default;  // every clip
    DenseClipFilter(const AllowedClips& allowed, const SegmentIndex& index);

    bool every_clip() const { return flags_.empty(); }
    bool allows(std::uint32_t clip) const { return flags_.empty() || flags_[clip] != 0; }

private:
    std::vector<std::uint8_t> flags_;
};

}  // namespace posesketch
