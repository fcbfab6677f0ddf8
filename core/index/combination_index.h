// The runs of one set of parts, grouped by the keys the parts hold there.
//
// A run is a maximal stretch of frames of one clip over which every part of
// the set has a stored segment and none of them changes its key: the time
// intersection of those parts' segments (METHOD §5's joins), over the whole
// database. A database holds few distinct key combinations (they come from
// the poses people hold), so a search finds the combinations its candidate
// keys allow among the existing ones and reads only their runs.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "base/large_array_allocator.h"
#include "features/direction_cells.h"
#include "features/part_keys.h"
#include "rig/roles.h"

namespace posesketch {

class SegmentIndex;  // index/segment_index.h: the segments the runs are joined from

struct CombinationRun {
    std::uint32_t clip;  // dense clip number (SegmentIndex)
    std::int32_t start_frame;
    std::int32_t end_frame;  // inclusive

    long frame_count() const { return long(end_frame) - start_frame + 1; }
};

struct Combination {
    std::array<PartKey, kPartCount> keys;  // 0 for parts outside the set
    std::uint32_t first_run;
    std::uint32_t run_count;
    std::int32_t shortest_run;  // frames; kept here so that counting needs no look at the runs
};

class CombinationIndex {
public:
    CombinationIndex(const SegmentIndex& segments, PartMask parts);
    // Not copied: the arcs' pointers point into its own block.
    CombinationIndex(const CombinationIndex&) = delete;
    CombinationIndex& operator=(const CombinationIndex&) = delete;

    PartMask parts() const { return parts_; }

    // Combinations whose key of every part of the set is among that part's
    // candidates (each list sorted); appended in key order.
    void matching(const std::array<const std::vector<PartKey>*, kPartCount>& candidates,
                  std::vector<const Combination*>& out) const;

    // A combination's runs, longest first, then by (clip, start): the paper's
    // order among results of equal frequency.
    const CombinationRun* runs_begin(const Combination& c) const { return runs_.data() + c.first_run; }
    const CombinationRun* runs_end(const Combination& c) const { return runs_begin(c) + c.run_count; }
    // The arc of direction cells over the frames of each run (shape_score.h)
    // of each bone of the set's parts (has_arcs); whole circles in clips
    // without directions. The arc of the run at runs_begin(c) + i starts at
    // arc_starts(c, bone)[i] and extends arc_extents(c, bone)[i]: one array
    // per bone, so that bounding many runs reads them in order, each padded by
    // kRunBlock runs (DrawingCells::run_bounds reads whole blocks).
    //
    // A combination's arcs are computed on the first call for it (safe from
    // several threads; later calls cost one atomic load): building the index
    // then costs its runs, not their arcs, and a connection's first search
    // computes the arcs of the combinations it bounds only, a fraction of
    // them (docs/search-bench.md, "Cold start").
    bool has_arcs(int bone) const { return has_arcs_[bone]; }
    const std::uint8_t* arc_starts(const Combination& c, int bone) const {
        ensure_arcs(c);
        return arc_starts_[bone] + c.first_run;
    }
    const std::uint8_t* arc_extents(const Combination& c, int bone) const {
        ensure_arcs(c);
        return arc_extents_[bone] + c.first_run;
    }
    // How many of its runs last at least min_frames.
    std::size_t runs_at_least(const Combination& c, long min_frames) const;

    std::size_t combination_count() const { return combinations_.size(); }
    std::size_t run_count() const { return runs_.size(); }
    std::size_t memory_bytes() const;

private:
    // The constructor's phases, in order: join the members' segments into
    // runs, order the combinations and their runs, store the runs with their
    // arcs, number each part's keys.
    struct JoinedRuns;
    static JoinedRuns join_segments(const SegmentIndex& segments, const std::vector<Part>& members);
    LargeArray<std::uint32_t> order_combinations(const JoinedRuns& joined);
    void store_runs(const std::vector<Part>& members, const LargeArray<CombinationRun>& runs,
                    const LargeArray<std::uint32_t>& placed);
    void number_part_keys(const std::vector<Part>& members);

    void ensure_arcs(const Combination& c) const {
        if (!arcs_ready_[static_cast<std::size_t>(&c - combinations_.data())].load(std::memory_order_acquire))
            compute_arcs(c);
    }
    void compute_arcs(const Combination& c) const;
    void compute_arc_block(std::size_t block) const;

    void match_every(const std::array<const std::vector<PartKey>*, kPartCount>& candidates,
                     std::vector<const Combination*>& out) const;
    void match_from(int part, std::size_t lo, std::size_t hi,
                    const std::array<const std::vector<PartKey>*, kPartCount>& candidates,
                    std::vector<const Combination*>& out) const;

    const SegmentIndex& segments_;  // owns this index
    PartMask parts_;
    std::vector<Combination> combinations_;  // sorted by keys, in Part order
    LargeArray<CombinationRun> runs_;
    // The arcs' bytes, one block for every bone of the set: two arrays per
    // bone (starts, extents), each parallel to runs_ and padded (the padding
    // zero). Written by compute_arcs, kArcBlockRuns runs at a time, under
    // arcs_mutex_; a combination's are read once its arcs_ready_ is set.
    static constexpr std::size_t kArcBlockRuns = 16;
    LargeArray<std::uint8_t> arcs_;
    std::array<std::uint8_t*, kBoneCount> arc_starts_{}, arc_extents_{};  // into arcs_, per bone with arcs
    std::array<bool, kBoneCount> has_arcs_{};
    std::array<int, kBoneCount> arc_bones_{};  // the bones with arcs
    int arc_bone_count_ = 0;
    mutable std::mutex arcs_mutex_;
    mutable std::vector<std::uint8_t> arc_block_done_;          // per block of runs, under arcs_mutex_
    mutable std::vector<std::atomic<std::uint8_t>> arcs_ready_;  // per combination, set once its blocks are done
    // Per part of the set: its distinct keys (sorted), and each combination's
    // key as a number into them, one array per part so that a scan over the
    // combinations reads 4 bytes of each.
    std::array<std::vector<PartKey>, kPartCount> part_keys_;
    std::array<std::vector<std::uint32_t>, kPartCount> key_numbers_;
};

}  // namespace posesketch
