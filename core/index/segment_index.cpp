#include "index/segment_index.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "index/combination_index.h"
#include "index/inconsistent_index.h"

namespace posesketch {

SegmentIndex::SegmentIndex() = default;
SegmentIndex::~SegmentIndex() = default;

void SegmentIndex::add(Part part, PartKey key, std::int64_t clip_id, long start_frame, long end_frame,
                       const std::uint16_t* directions) {
    if (finished_) throw std::logic_error("SegmentIndex::add after finish()");
    if (start_frame < 0 || end_frame < 0 || start_frame > kMaxFrameNumber || end_frame > kMaxFrameNumber)
        throw std::invalid_argument("segment of clip " + std::to_string(clip_id) + " has frames " +
                                    std::to_string(start_frame) + ".." + std::to_string(end_frame) + " outside [0, " +
                                    std::to_string(kMaxFrameNumber) + "]");
    std::size_t offset = kNone;
    if (directions && end_frame >= start_frame) {
        offset = pending_directions_.size();
        pending_directions_.insert(pending_directions_.end(), directions,
                                   directions + 2 * static_cast<std::size_t>(end_frame - start_frame + 1));
    }
    pending_[static_cast<int>(part)].push_back(
        {clip_id, static_cast<std::int32_t>(start_frame), static_cast<std::int32_t>(end_frame), key, offset});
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
                throw InconsistentIndex(std::string("index is inconsistent: a ") + name + " segment of clip " +
                                        std::to_string(s.clip_id) + " ends (frame " + std::to_string(s.end_frame) +
                                        ") before it starts (frame " + std::to_string(s.start_frame) + ")");
            if (i > 0 && list[i - 1].clip_id == s.clip_id && s.start_frame <= list[i - 1].end_frame)
                throw InconsistentIndex(std::string("index is inconsistent: ") + name + " segments of clip " +
                                        std::to_string(s.clip_id) + " overlap at frames " +
                                        std::to_string(s.start_frame) + ".." +
                                        std::to_string(std::min(s.end_frame, list[i - 1].end_frame)));
            while (clip_ids_[clip] != s.clip_id) starts[++clip] = static_cast<std::uint32_t>(out.size());
            std::array<AngleArc, 2> arcs{};  // whole circles
            if (s.directions != kNone)
                for (int b = 0; b < 2; ++b)
                    arcs[b] = arc_of_cells(pending_directions_.data() + s.directions + b,
                                           static_cast<std::size_t>(s.end_frame - s.start_frame + 1), 2);
            out.push_back({s.start_frame, s.end_frame, s.key, arcs});
        }
        while (clip < clip_ids_.size()) starts[++clip] = static_cast<std::uint32_t>(out.size());
    }
    lay_out_directions();
    for (auto& list : pending_) std::vector<Pending>().swap(list);
    std::vector<DirectionCell>().swap(pending_directions_);
    finished_ = true;
}

void SegmentIndex::lay_out_directions() {
    // A clip's frames: as many as its last segment of any part reaches. Its
    // directions are complete when every part's segments cover them all.
    const std::size_t clips = clip_ids_.size();
    std::vector<std::int32_t> frames(clips, 0);
    std::vector<std::array<std::int64_t, kPartCount>> covered(clips);
    directed_.assign(clips, 1);
    for (int p = 0; p < kPartCount; ++p)
        for (std::size_t c = 0; c < clips; ++c) {
            covered[c][p] = 0;
            for (auto i = clip_starts_[p][c]; i < clip_starts_[p][c + 1]; ++i) {
                const IndexedSegment& s = segments_[p][i];
                frames[c] = std::max(frames[c], s.end_frame + 1);
                covered[c][p] += std::int64_t(s.end_frame) - s.start_frame + 1;
                if (pending_[p][i].directions == kNone) directed_[c] = 0;
            }
        }
    for (std::size_t c = 0; c < clips; ++c)
        for (int p = 0; p < kPartCount; ++p)
            if (covered[c][p] != frames[c]) directed_[c] = 0;  // segments are disjoint: a gap
    clip_frames_.assign(clips + 1, 0);
    for (std::size_t c = 0; c < clips; ++c)
        clip_frames_[c + 1] = clip_frames_[c] + (directed_[c] ? static_cast<std::size_t>(frames[c]) : 0);
    frame_directions_.assign(clip_frames_[clips] * kBoneCount, 0);
    for (int p = 0; p < kPartCount; ++p) {
        const auto bones = part_bones(static_cast<Part>(p));
        for (std::size_t c = 0; c < clips; ++c) {
            if (!directed_[c]) continue;
            for (auto i = clip_starts_[p][c]; i < clip_starts_[p][c + 1]; ++i) {
                const Pending& s = pending_[p][i];
                const DirectionCell* from = pending_directions_.data() + s.directions;
                for (std::int32_t f = s.start_frame; f <= s.end_frame; ++f, from += 2) {
                    DirectionCell* row = frame_directions_.data() + (clip_frames_[c] + std::size_t(f)) * kBoneCount;
                    row[static_cast<int>(bones[0])] = from[0];
                    row[static_cast<int>(bones[1])] = from[1];
                }
            }
        }
    }
}

std::optional<std::uint32_t> SegmentIndex::clip_number(std::int64_t clip_id) const {
    const auto it = std::lower_bound(clip_ids_.begin(), clip_ids_.end(), clip_id);
    if (it == clip_ids_.end() || *it != clip_id) return std::nullopt;
    return static_cast<std::uint32_t>(it - clip_ids_.begin());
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
    if (parts == 0 || parts >= kPartSets)
        throw std::invalid_argument("SegmentIndex::combinations: bad part set " + std::to_string(parts));
    // Searches on many threads share one index: once a set is built, reading
    // it takes one acquire load, no lock.
    if (const CombinationIndex* built = built_[parts].load(std::memory_order_acquire)) return *built;
    std::lock_guard<std::mutex> lock(building_[parts]);
    auto& slot = combinations_[parts];
    if (!slot) {
        slot = std::make_unique<CombinationIndex>(*this, parts);
        built_[parts].store(slot.get(), std::memory_order_release);
    }
    return *slot;
}

std::size_t SegmentIndex::memory_bytes() const {
    std::size_t bytes = clip_ids_.capacity() * sizeof(std::int64_t) + frame_directions_.capacity() * sizeof(DirectionCell) +
                        clip_frames_.capacity() * sizeof(std::size_t) + directed_.capacity();
    for (int p = 0; p < kPartCount; ++p)
        bytes += segments_[p].capacity() * sizeof(IndexedSegment) +
                 clip_starts_[p].capacity() * sizeof(std::uint32_t);
    for (const auto& built : built_)
        if (const CombinationIndex* c = built.load(std::memory_order_acquire)) bytes += c->memory_bytes();
    return bytes;
}

}  // namespace posesketch
