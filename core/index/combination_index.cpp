// The runs of a set of parts, built in the phases its constructor names (combination_index.h).
#include "index/combination_index.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "index/segment_index.h"

namespace posesketch {
namespace {

using Keys = std::array<PartKey, kPartCount>;

struct KeysHash {
    std::size_t operator()(const Keys& k) const {
        std::uint64_t h = 0x9e3779b97f4a7c15ull;
        for (PartKey key : k) {
            h ^= static_cast<std::uint64_t>(key) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
            h *= 0xff51afd7ed558ccdull;
        }
        return static_cast<std::size_t>(h ^ (h >> 33));
    }
};

// Each distinct Keys numbered in order of first appearance: an open-addressed
// table of numbers into keys_of, for the join's one look-up a run.
class KeysNumbers {
public:
    explicit KeysNumbers(std::vector<Keys>& keys_of) : keys_of_(keys_of), slots_(1024, kEmpty) {}

    std::uint32_t number(const Keys& keys) {
        if (2 * (keys_of_.size() + 1) > slots_.size()) grow();
        for (std::size_t i = KeysHash{}(keys) & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1)) {
            const std::uint32_t slot = slots_[i];
            if (slot == kEmpty) {
                slots_[i] = static_cast<std::uint32_t>(keys_of_.size());
                keys_of_.push_back(keys);
                return slots_[i];
            }
            if (keys_of_[slot] == keys) return slot;
        }
    }

private:
    static constexpr std::uint32_t kEmpty = ~0u;
    void grow() {
        std::vector<std::uint32_t> slots(2 * slots_.size(), kEmpty);
        for (std::uint32_t n = 0; n < keys_of_.size(); ++n) {
            std::size_t i = KeysHash{}(keys_of_[n]) & (slots.size() - 1);
            while (slots[i] != kEmpty) i = (i + 1) & (slots.size() - 1);
            slots[i] = n;
        }
        slots_.swap(slots);
    }
    std::vector<Keys>& keys_of_;
    std::vector<std::uint32_t> slots_;
};

}  // namespace

// The runs of a set of parts over every clip, each tagged with its
// combination's number in order of first appearance.
struct CombinationIndex::JoinedRuns {
    std::vector<Keys> keys_of;  // per combination number
    LargeArray<CombinationRun> runs;
    LargeArray<std::uint32_t> combination_of;  // per run
};

// The time intersections of the members' segments, clip by clip: one sweep
// over each member's segments, advancing those that end first.
CombinationIndex::JoinedRuns CombinationIndex::join_segments(const SegmentIndex& segments,
                                                             const std::vector<Part>& members) {
    JoinedRuns joined;
    KeysNumbers numbers(joined.keys_of);
    const std::size_t n = members.size();
    // Each run ends where a member's segment ends, and each segment's end ends one run at most.
    std::size_t most = 0;
    if (segments.clip_count() > 0)
        for (Part part : members)
            most += segments.end(part, static_cast<std::uint32_t>(segments.clip_count() - 1)) - segments.begin(part, 0);
    joined.runs.reserve(most);
    joined.combination_of.reserve(most);
    std::array<const IndexedSegment*, kPartCount> at{}, stop{};
    for (std::uint32_t clip = 0; clip < segments.clip_count(); ++clip) {
        bool empty = false;
        for (std::size_t m = 0; m < n; ++m) {
            at[m] = segments.begin(members[m], clip);
            stop[m] = segments.end(members[m], clip);
            empty |= at[m] == stop[m];
        }
        if (empty) continue;
        for (;;) {
            std::int32_t lo = at[0]->start_frame, hi = at[0]->end_frame;
            for (std::size_t m = 1; m < n; ++m) {
                lo = std::max(lo, at[m]->start_frame);
                hi = std::min(hi, at[m]->end_frame);
            }
            if (lo <= hi) {
                Keys keys{};
                for (std::size_t m = 0; m < n; ++m) keys[static_cast<int>(members[m])] = at[m]->key;
                joined.runs.push_back({clip, lo, hi});
                joined.combination_of.push_back(numbers.number(keys));
            }
            // Segments ending at hi cannot meet anything later; at least one does.
            bool done = false;
            for (std::size_t m = 0; m < n; ++m)
                if (at[m]->end_frame == hi && ++at[m] == stop[m]) done = true;
            if (done) break;
        }
    }
    return joined;
}

CombinationIndex::CombinationIndex(const SegmentIndex& segments, PartMask parts) : segments_(segments), parts_(parts) {
    std::vector<Part> members;
    for (int p = 0; p < kPartCount; ++p)
        if (parts & (1u << p)) members.push_back(static_cast<Part>(p));
    if (members.empty()) throw std::invalid_argument("CombinationIndex: no parts");

    const JoinedRuns joined = join_segments(segments, members);
    const LargeArray<std::uint32_t> placed = order_combinations(joined);
    store_runs(members, joined.runs, placed);
    number_part_keys(members);
}

// Combinations in key order, each one's runs together, and within a
// combination longest first: fills combinations_ and returns the run numbers
// in their final places. The runs come joined clip by clip in time order, so
// a stable sort by length, then a stable counting sort by combination, puts
// each combination's runs in the paper's order among runs of one frequency
// (run_order.h's paper_before: longer, then earlier in the database) in
// linear time.
LargeArray<std::uint32_t> CombinationIndex::order_combinations(const JoinedRuns& joined) {
    const std::vector<Keys>& keys_of = joined.keys_of;
    const LargeArray<CombinationRun>& runs = joined.runs;
    std::vector<std::uint32_t> order(keys_of.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys_of[a] < keys_of[b]; });
    std::vector<std::uint32_t> position(keys_of.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) position[order[i]] = i;
    std::vector<std::uint32_t> first(keys_of.size() + 1, 0);
    for (std::uint32_t c : joined.combination_of) ++first[position[c] + 1];
    for (std::size_t i = 1; i < first.size(); ++i) first[i] += first[i - 1];
    combinations_.resize(keys_of.size());
    for (std::uint32_t i = 0; i < order.size(); ++i)
        combinations_[i] = {keys_of[order[i]], first[i], first[i + 1] - first[i], 0};
    // Longest first, stable: two passes of 16 bits over the complement of the
    // length (lengths fit 31 bits, kMaxFrameNumber).
    LargeArray<std::uint32_t> by_length(runs.size()), scratch(runs.size());  // not zeroed: written whole
    std::iota(by_length.begin(), by_length.end(), 0u);
    for (int shift = 0; shift < 32; shift += 16) {
        std::vector<std::uint32_t> count((1u << 16) + 1, 0);
        const auto digit = [&](std::uint32_t r) {
            return (~static_cast<std::uint32_t>(runs[r].frame_count()) >> shift) & 0xffffu;
        };
        for (std::uint32_t r : by_length) ++count[digit(r) + 1];
        for (std::size_t i = 1; i < count.size(); ++i) count[i] += count[i - 1];
        for (std::uint32_t r : by_length) scratch[count[digit(r)]++] = r;
        by_length.swap(scratch);
    }
    LargeArray<std::uint32_t> placed(runs.size());  // written whole: each run has one place
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::uint32_t r : by_length) placed[fill[position[joined.combination_of[r]]]++] = r;
    return placed;
}

// The runs in their places and each combination's shortest run; room for
// the arcs of the set's bones (computed on first use: compute_arcs).
void CombinationIndex::store_runs(const std::vector<Part>& members, const LargeArray<CombinationRun>& runs,
                                  const LargeArray<std::uint32_t>& placed) {
    const std::size_t n = runs.size();
    runs_.resize(n);  // not zeroed (LargeArray): written whole here
    // The reads are in random order: each is asked for well before it is needed.
    constexpr std::size_t kAhead = 16;
    for (std::size_t i = 0; i < n; ++i) {
        if (i + kAhead < n) __builtin_prefetch(&runs[placed[i + kAhead]]);
        runs_[i] = runs[placed[i]];
    }
    for (Combination& c : combinations_)
        c.shortest_run = static_cast<std::int32_t>(runs_[c.first_run + c.run_count - 1].frame_count());

    // Arcs for the set's own bones only: the bones of other parts would cost
    // as much memory again for a bound that only partial matches use.
    for (Part part : members)
        for (Bone bone : part_bones(part)) arc_bones_[arc_bone_count_++] = static_cast<int>(bone);
    const std::size_t padded = n + kRunBlock;
    arcs_.resize(2 * arc_bone_count_ * padded);  // not zeroed: runs' arcs are written before they are read
    for (int k = 0; k < arc_bone_count_; ++k) {
        const int b = arc_bones_[k];
        has_arcs_[b] = true;
        arc_starts_[b] = arcs_.data() + 2 * k * padded;
        arc_extents_[b] = arc_starts_[b] + padded;
        std::fill(arc_starts_[b] + n, arc_starts_[b] + padded, std::uint8_t(0));
        std::fill(arc_extents_[b] + n, arc_extents_[b] + padded, std::uint8_t(0));
    }
    arc_block_done_.assign((n + kArcBlockRuns - 1) / kArcBlockRuns, 0);
    arcs_ready_ = std::vector<std::atomic<std::uint8_t>>(combinations_.size());
    for (auto& ready : arcs_ready_) ready.store(0, std::memory_order_relaxed);
}

// The arcs of every block holding a run of c or the padding after them
// (DrawingCells::run_bounds reads up to kRunBlock - 1 runs past its last).
void CombinationIndex::compute_arcs(const Combination& c) const {
    std::lock_guard<std::mutex> lock(arcs_mutex_);
    auto& ready = arcs_ready_[static_cast<std::size_t>(&c - combinations_.data())];
    if (ready.load(std::memory_order_relaxed)) return;
    const std::size_t end = std::min<std::size_t>(std::size_t(c.first_run) + c.run_count + kRunBlock, runs_.size());
    for (std::size_t block = c.first_run / kArcBlockRuns; block * kArcBlockRuns < end; ++block)
        if (!arc_block_done_[block]) {
            compute_arc_block(block);
            arc_block_done_[block] = 1;
        }
    ready.store(1, std::memory_order_release);
}

// Each run's arcs of every bone in one pass over its frames (arcs_of_rows);
// whole circles in clips without directions.
void CombinationIndex::compute_arc_block(std::size_t block) const {
    const std::size_t first = block * kArcBlockRuns, last = std::min(first + kArcBlockRuns, runs_.size());
    AngleArc arcs[kBoneCount];
    for (std::size_t i = first; i < last; ++i) {
        const CombinationRun& run = runs_[i];
        if (segments_.has_directions(run.clip))
            arcs_of_rows(segments_.directions(run.clip, run.start_frame), static_cast<std::size_t>(run.frame_count()),
                         arcs);
        else
            std::fill(arcs, arcs + kBoneCount, AngleArc{});
        for (int k = 0; k < arc_bone_count_; ++k) {
            const int b = arc_bones_[k];
            arc_starts_[b][i] = arcs[b].start;
            arc_extents_[b][i] = arcs[b].extent;
        }
    }
}

// Per member, its distinct keys and each combination's key as a number into
// them (what match_every scans).
void CombinationIndex::number_part_keys(const std::vector<Part>& members) {
    for (Part part : members) {
        const int p = static_cast<int>(part);
        auto& keys = part_keys_[p];
        for (const Combination& c : combinations_) keys.push_back(c.keys[p]);
        std::sort(keys.begin(), keys.end());
        keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
        auto& numbers_of = key_numbers_[p];
        numbers_of.reserve(combinations_.size());
        for (const Combination& c : combinations_)
            numbers_of.push_back(
                static_cast<std::uint32_t>(std::lower_bound(keys.begin(), keys.end(), c.keys[p]) - keys.begin()));
    }
}

void CombinationIndex::matching(const std::array<const std::vector<PartKey>*, kPartCount>& candidates,
                                std::vector<const Combination*>& out) const {
    for (int p = 0; p < kPartCount; ++p)
        if ((parts_ & (1u << p)) && !candidates[p])
            throw std::invalid_argument("CombinationIndex::matching: no candidates for a part of the set");
    // Narrowing by each candidate key costs up to (product of the candidate
    // counts) binary searches; one pass over every combination costs their
    // number. Broad drawings (a bone on a cell edge doubles its candidates)
    // are cheaper the second way.
    double narrowing = std::log2(double(combinations_.size()) + 2.0);
    for (int p = 0; p < kPartCount; ++p)
        if (parts_ & (1u << p)) narrowing *= double(candidates[p]->size());
    if (narrowing > double(combinations_.size())) match_every(candidates, out);
    else match_from(0, 0, combinations_.size(), candidates, out);
}

void CombinationIndex::match_every(const std::array<const std::vector<PartKey>*, kPartCount>& candidates,
                                   std::vector<const Combination*>& out) const {
    // Per part, which of its key numbers are candidates.
    std::array<std::vector<bool>, kPartCount> allowed;
    std::array<std::size_t, kPartCount> allowed_count{};
    int members[kPartCount];
    int n = 0;
    for (int p = 0; p < kPartCount; ++p) {
        if (!(parts_ & (1u << p))) continue;
        members[n++] = p;
        const auto& keys = part_keys_[p];
        allowed[p].assign(keys.size(), false);
        for (PartKey k : *candidates[p]) {
            const auto it = std::lower_bound(keys.begin(), keys.end(), k);
            if (it != keys.end() && *it == k && !allowed[p][it - keys.begin()]) {
                allowed[p][it - keys.begin()] = true;
                ++allowed_count[p];
            }
        }
        if (allowed_count[p] == 0) return;  // no existing combination can match
    }
    // The part that turns most combinations away first: the smallest share
    // of its keys allowed. An insertion sort, for at most five parts.
    const auto turns_more_away = [&](int a, int b) {
        return allowed_count[a] * part_keys_[b].size() < allowed_count[b] * part_keys_[a].size();
    };
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && turns_more_away(members[j], members[j - 1]); --j) std::swap(members[j], members[j - 1]);
    const std::uint32_t* first_numbers = key_numbers_[members[0]].data();
    const std::vector<bool>& first_allowed = allowed[members[0]];
    for (std::size_t i = 0; i < combinations_.size(); ++i) {
        if (!first_allowed[first_numbers[i]]) continue;
        bool all = true;
        for (int m = 1; m < n && all; ++m) all = allowed[members[m]][key_numbers_[members[m]][i]];
        if (all) out.push_back(&combinations_[i]);
    }
}

// Combinations [lo, hi) agree on every part before `part`; narrow by its candidates.
void CombinationIndex::match_from(int part, std::size_t lo, std::size_t hi,
                                  const std::array<const std::vector<PartKey>*, kPartCount>& candidates,
                                  std::vector<const Combination*>& out) const {
    while (part < kPartCount && !(parts_ & (1u << part))) ++part;
    if (lo >= hi) return;
    if (part == kPartCount) {
        for (std::size_t i = lo; i < hi; ++i) out.push_back(&combinations_[i]);
        return;
    }
    const auto begin = combinations_.begin();
    std::size_t from = lo;
    for (PartKey key : *candidates[part]) {
        const auto first = std::lower_bound(begin + from, begin + hi, key, [&](const Combination& c, PartKey k) {
            return c.keys[part] < k;
        });
        const auto last = std::upper_bound(first, begin + hi, key, [&](PartKey k, const Combination& c) {
            return k < c.keys[part];
        });
        match_from(part + 1, first - begin, last - begin, candidates, out);
        from = last - begin;
        if (from >= hi) break;
    }
}

std::size_t CombinationIndex::runs_at_least(const Combination& c, long min_frames) const {
    // The usual case, every run, without touching the runs: in a large index
    // each look at them is a cache miss.
    if (c.shortest_run >= min_frames) return c.run_count;
    const auto first = runs_begin(c), last = runs_end(c);
    return std::partition_point(first, last, [&](const CombinationRun& r) { return r.frame_count() >= min_frames; }) -
           first;
}

std::size_t CombinationIndex::memory_bytes() const {
    std::size_t bytes = combinations_.capacity() * sizeof(Combination) + runs_.capacity() * sizeof(CombinationRun);
    bytes += arcs_.capacity() + arc_block_done_.capacity() + arcs_ready_.capacity();
    for (int p = 0; p < kPartCount; ++p)
        bytes += part_keys_[p].capacity() * sizeof(PartKey) + key_numbers_[p].capacity() * sizeof(std::uint32_t);
    return bytes;
}

}  // namespace posesketch
