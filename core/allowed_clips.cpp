#include "allowed_clips.h"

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

std::vector<std::uint8_t> AllowedClips::dense_flags(const SegmentIndex& index) const {
    if (every_clip_) return {};
    std::vector<std::uint8_t> flags(index.clip_count(), 0);
    for (std::int64_t id : clip_ids_)
        if (const auto dense = index.clip_number(id)) flags[*dense] = 1;
    return flags;
}

}  // namespace posesketch
