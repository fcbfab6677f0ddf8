// The runs of a set of parts, built in the phases its constructor names (combination_index.h).
#include "index/combination_index.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "index/run_order.h"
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

// A combination's runs all have its frequency: the paper's order among them.
bool longer_then_earlier(const CombinationRun& a, const CombinationRun& b) {
    return paper_before(0, {a.clip, a.start_frame, a.frame_count()}, 0, {b.clip, b.start_frame, b.frame_count()});
}

}  // namespace

// The runs of a set of parts over every clip, each tagged with its
// combination's number in order of first appearance.
struct CombinationIndex::JoinedRuns {
    std::vector<Keys> keys_of;  // per combination number
    std::vector<CombinationRun> runs;
    std::vector<std::uint32_t> combination_of;  // per run
};

// The time intersections of the members' segments, clip by clip: one sweep
// over each member's segments, advancing those that end first.
CombinationIndex::JoinedRuns CombinationIndex::join_segments(const SegmentIndex& segments,
                                                             const std::vector<Part>& members) {
    JoinedRuns joined;
    std::unordered_map<Keys, std::uint32_t, KeysHash> numbers;
    const std::size_t n = members.size();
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
                auto [it, added] = numbers.try_emplace(keys, static_cast<std::uint32_t>(joined.keys_of.size()));
                if (added) joined.keys_of.push_back(keys);
                joined.runs.push_back({clip, lo, hi});
                joined.combination_of.push_back(it->second);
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

CombinationIndex::CombinationIndex(const SegmentIndex& segments, PartMask parts) : parts_(parts) {
    std::vector<Part> members;
    for (int p = 0; p < kPartCount; ++p)
        if (parts & (1u << p)) members.push_back(static_cast<Part>(p));
    if (members.empty()) throw std::invalid_argument("CombinationIndex: no parts");

    const JoinedRuns joined = join_segments(segments, members);
    const std::vector<std::uint32_t> placed = order_combinations(joined);
    store_runs(segments, members, joined.runs, placed);
    number_part_keys(members);
}

// Combinations in key order, each one's runs together (a counting sort), and
// within a combination longest first: fills combinations_ and returns the
// run numbers in their final places.
std::vector<std::uint32_t> CombinationIndex::order_combinations(const JoinedRuns& joined) {
    const std::vector<Keys>& keys_of = joined.keys_of;
    const std::vector<CombinationRun>& runs = joined.runs;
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
    std::vector<std::uint32_t> placed(runs.size());
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::uint32_t r = 0; r < runs.size(); ++r) placed[fill[position[joined.combination_of[r]]]++] = r;
    for (Combination& c : combinations_)
        std::sort(placed.begin() + c.first_run, placed.begin() + c.first_run + c.run_count,
                  [&](std::uint32_t a, std::uint32_t b) { return longer_then_earlier(runs[a], runs[b]); });
    return placed;
}

// The runs in their places, each with the arcs of the set's bones over its
// frames (padded by a block), and each combination's shortest run.
void CombinationIndex::store_runs(const SegmentIndex& segments, const std::vector<Part>& members,
                                  const std::vector<CombinationRun>& runs, const std::vector<std::uint32_t>& placed) {
    runs_.reserve(runs.size());
    // Arcs for the set's own bones only: the bones of other parts would cost
    // as much memory again for a bound that only partial matches use.
    std::vector<int> bones;
    for (Part part : members)
        for (Bone b : part_bones(part)) bones.push_back(static_cast<int>(b));
    for (int b : bones) {
        arc_starts_[b].reserve(runs.size() + kRunBlock);
        arc_extents_[b].reserve(runs.size() + kRunBlock);
        has_arcs_[b] = true;
    }
    for (std::uint32_t r : placed) {
        const CombinationRun& run = runs[r];
        runs_.push_back(run);
        const bool directed = segments.has_directions(run.clip);
        for (int b : bones) {
            // Each bone's cells over the run's frames; the whole circle in a clip without them.
            const AngleArc arc = directed ? arc_of_cells(segments.directions(run.clip, run.start_frame) + b,
                                                         static_cast<std::size_t>(run.frame_count()), kBoneCount)
                                          : AngleArc{};
            arc_starts_[b].push_back(arc.start);
            arc_extents_[b].push_back(arc.extent);
        }
    }
    for (int b : bones) {
        arc_starts_[b].resize(runs.size() + kRunBlock, 0);
        arc_extents_[b].resize(runs.size() + kRunBlock, 0);
    }
    for (Combination& c : combinations_)
        c.shortest_run = static_cast<std::int32_t>(runs_[c.first_run + c.run_count - 1].frame_count());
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
    // The part that turns most combinations away first.
    std::sort(members, members + n, [&](int a, int b) {
        return allowed_count[a] * part_keys_[b].size() < allowed_count[b] * part_keys_[a].size();
    });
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
    for (int b = 0; b < kBoneCount; ++b) bytes += arc_starts_[b].capacity() + arc_extents_[b].capacity();
    for (int p = 0; p < kPartCount; ++p)
        bytes += part_keys_[p].capacity() * sizeof(PartKey) + key_numbers_[p].capacity() * sizeof(std::uint32_t);
    return bytes;
}

}  // namespace posesketch
