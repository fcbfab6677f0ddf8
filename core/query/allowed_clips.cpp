// Which clips a search may return (allowed_clips.h).
#include "query/allowed_clips.h"

#include <algorithm>

namespace posesketch {

AllowedClips AllowedClips::only(std::vector<std::int64_t> clip_ids) {
    AllowedClips a;
    a.every_clip_ = false;
    std::sort(clip_ids.begin(), clip_ids.end());
    clip_ids.erase(std::unique(clip_ids.begin(), clip_ids.end()), clip_ids.end());
    a.clip_ids_ = std::move(clip_ids);
    return a;
}

bool AllowedClips::allows(std::int64_t clip_id) const {
    return every_clip_ || std::binary_search(clip_ids_.begin(), clip_ids_.end(), clip_id);
}

DenseClipFilter::DenseClipFilter(const AllowedClips& allowed, const SegmentIndex& index) {
    if (allowed.every_clip()) return;
    // An index of no clips has nothing to allow; one flag keeps the filter on.
    flags_.assign(std::max<std::size_t>(index.clip_count(), 1), 0);
    for (std::int64_t id : allowed.clip_ids())
        if (const auto dense = index.clip_number(id)) flags_[*dense] = 1;
}

}  // namespace posesketch
