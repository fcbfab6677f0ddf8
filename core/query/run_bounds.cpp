// Lower bounds on runs' shape scores (run_bounds.h).
#include "query/run_bounds.h"

#include <algorithm>

namespace posesketch {

RunBounds::RunBounds(const DrawingCells& drawing, const SegmentIndex& index) : drawing_(drawing), index_(index) {
    for (int i = 0; i < drawing_.count(); ++i)
        for (int p = 0; p < kPartCount; ++p) {
            const auto bones = part_bones(static_cast<Part>(p));
            for (int place = 0; place < 2; ++place)
                if (static_cast<int>(bones[place]) == drawing_.bone(i)) {
                    PartBones& b = part_bones_[p];
                    b.drawn[b.count] = i;
                    b.place[b.count] = place;
                    ++b.count;
                }
        }
}

RunBounds::ArcBones RunBounds::arc_bones(const CombinationIndex& combos) const {
    ArcBones bones;
    for (int i = 0; i < drawing_.count(); ++i)
        if (combos.has_arcs(drawing_.bone(i))) bones.drawn[bones.count++] = i;
    return bones;
}

void RunBounds::of_runs(const CombinationIndex& combos, const ArcBones& bones, const Combination& c, std::size_t n,
                        std::uint16_t* out) const {
    std::array<const std::uint8_t*, kBoneCount> starts{}, extents{};
    for (int j = 0; j < bones.count; ++j) {
        starts[j] = combos.arc_starts(c, drawing_.bone(bones.drawn[j]));
        extents[j] = combos.arc_extents(c, drawing_.bone(bones.drawn[j]));
    }
    drawing_.run_bounds(bones.drawn.data(), starts.data(), extents.data(), bones.count, n, out);
}

unsigned RunBounds::of_segments(int q, std::uint32_t clip, std::int32_t lo, std::int32_t hi) const {
    const PartBones& bones = part_bones_[q];
    const auto* first = index_.begin(static_cast<Part>(q), clip);
    const auto* last = index_.end(static_cast<Part>(q), clip);
    first = std::lower_bound(first, last, lo, [](const IndexedSegment& s, std::int32_t f) { return s.end_frame < f; });
    unsigned least = ~0u;
    std::int32_t next = lo;  // the first frame not yet seen in a segment
    for (; first != last && next <= hi; ++first) {
        if (first->start_frame > next) return 0;
        unsigned sum = 0;
        for (int j = 0; j < bones.count; ++j)
            sum += arc_distance(first->arcs[bones.place[j]], drawing_.arc_cell(bones.drawn[j]));
        least = std::min(least, sum);
        next = first->end_frame + 1;
    }
    return next > hi ? least : 0;
}

}  // namespace posesketch
