#include "segment_index.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "combination_index.h"

namespace posesketch {

SegmentIndex::SegmentIndex() = default;
SegmentIndex::~SegmentIndex() = default;

void SegmentIndex::add(Part part, PartKey key, std::int64_t clip_id, long start_frame, long end_frame) {
    if (finished_) throw std::logic_error("SegmentIndex::add after finish()");
    constexpr long kMost = std::numeric_limits<std::int32_t>::max();
    if (start_frame < 0 || end_frame < 0 || start_frame > kMost || end_frame > kMost)
        throw std::invalid_argument("segment of clip " + std::to_string(clip_id) + " has frames " +
                                    std::to_string(start_frame) + ".." + std::to_string(end_frame) +
                                    " outside [0, 2^31)");
    pending_[static_cast<int>(part)].push_back(
        {clip_id, static_cast<std::int32_t>(start_frame), static_cast<std::int32_t>(end_frame), key});
}

void SegmentIndex::finish() {
    if (finished_) return;
    // Each part's list in time order; its clips then come in runs, so the
    // clip numbering needs only the first of each run, not every segment.
    for (auto& list : pending_) {
        std::sort(list.begin(), list.end(), [](const Pending& a, const Pending& b) {
            return a.clip_id != b.clip_id ? a.clip_id < b.clip_id : a.start_frame < b.start_frame;
        });
        for (std::size_t i = 0; i < list.size(); ++i)
            if (i == 0 || list[i].clip_id != list[i - 1].clip_id) clip_ids_.push_back(list[i].clip_id);
    }
    std::sort(clip_ids_.begin(), clip_ids_.end());
    clip_ids_.erase(std::unique(clip_ids_.begin(), clip_ids_.end()), clip_ids_.end());
    clip_ids_.shrink_to_fit();

    for (int p = 0; p < kPartCount; ++p) {
        auto& list = pending_[p];
        const char* name = part_name(static_cast<Part>(p));
        auto& out = segments_[p];
        auto& starts = clip_starts_[p];
        out.reserve(list.size());
        starts.assign(clip_ids_.size() + 1, 0);
        std::size_t clip = 0;
        for (std::size_t i = 0; i < list.size(); ++i) {
            const Pending& s = list[i];
            if (s.end_frame < s.start_frame)
                throw std::runtime_error(std::string("index is inconsistent: a ") + name + " segment of clip " +
                                         std::to_string(s.clip_id) + " ends (frame " +
                                         std::to_string(s.end_frame) + ") before it starts (frame " +
                                         std::to_string(s.start_frame) + "); rebuild the index");
            if (i > 0 && list[i - 1].clip_id == s.clip_id && s.start_frame <= list[i - 1].end_frame)
                throw std::runtime_error(std::string("index is inconsistent: ") + name + " segments of clip " +
                                         std::to_string(s.clip_id) + " overlap at frames " +
                                         std::to_string(s.start_frame) + ".." +
                                         std::to_string(std::min(s.end_frame, list[i - 1].end_frame)) +
                                         "; rebuild the index");
            while (clip_ids_[clip] != s.clip_id) starts[++clip] = static_cast<std::uint32_t>(out.size());
            out.push_back({s.start_frame, s.end_frame, s.key});
        }
        while (clip < clip_ids_.size()) starts[++clip] = static_cast<std::uint32_t>(out.size());
        std::vector<Pending>().swap(list);
    }
    finished_ = true;
}

std::size_t SegmentIndex::segment_count() const {
    std::size_t n = 0;
    for (const auto& s : segments_) n += s.size();
    return n;
}

const IndexedSegment* SegmentIndex::begin(Part part, std::uint32_t clip) const {
    const int p = static_cast<int>(part);
    return segments_[p].data() + clip_starts_[p][clip];
}

const IndexedSegment* SegmentIndex::end(Part part, std::uint32_t clip) const {
    const int p = static_cast<int>(part);
    return segments_[p].data() + clip_starts_[p][clip + 1];
}

const CombinationIndex& SegmentIndex::combinations(PartMask parts) const {
    if (!finished_) throw std::logic_error("SegmentIndex::combinations before finish()");
    if (parts == 0 || parts >= (1u << kPartCount))
        throw std::invalid_argument("SegmentIndex::combinations: bad part set " + std::to_string(parts));
    std::lock_guard<std::mutex> lock(combinations_mutex_);
    auto& slot = combinations_[parts];
    if (!slot) slot = std::make_unique<CombinationIndex>(*this, parts);
    return *slot;
}

std::size_t SegmentIndex::memory_bytes() const {
    std::size_t bytes = clip_ids_.capacity() * sizeof(std::int64_t);
    for (int p = 0; p < kPartCount; ++p)
        bytes += segments_[p].capacity() * sizeof(IndexedSegment) +
                 clip_starts_[p].capacity() * sizeof(std::uint32_t);
    std::lock_guard<std::mutex> lock(combinations_mutex_);
    for (const auto& c : combinations_)
        if (c) bytes += c->memory_bytes();
    return bytes;
}

}  // namespace posesketch
