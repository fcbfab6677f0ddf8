// The search of METHOD §5 over a SegmentIndex. See search.h for what full and
// partial matches are.
//
// Full matches are the runs of the drawn parts' combination index whose keys
// are all candidates: found among the existing combinations, never by walking
// per-part lists. With the paper ranking their frequencies are the run counts
// of their combinations, so the top `limit` is read off the combinations in
// frequency order. A partial level (k of the drawn parts) is the runs of every
// k-part subset with candidate keys, minus the frames where a drawn part
// outside the subset also has a candidate key (those belong to a higher
// level); it is enumerated only when the levels above leave room.
#include "search.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iterator>
#include <limits>
#include <unordered_map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "combination_index.h"
#include "ranking.h"
#include "view_score.h"

namespace posesketch {
namespace {

std::string part_names(PartMask mask) {
    std::string names;
    for (int p = 0; p < kPartCount; ++p) {
        if (!(mask & (1u << p))) continue;
        if (!names.empty()) names += ",";
        names += part_name(static_cast<Part>(p));
    }
    return names;
}

void check_options(const SearchOptions& options) {
    if (options.limit < 1 || options.limit > 100000)
        throw std::invalid_argument("search option 'limit' must lie in [1, 100000], got " +
                                    std::to_string(options.limit));
    if (options.min_frames < 1)
        throw std::invalid_argument("search option 'min_frames' must be at least 1, got " +
                                    std::to_string(options.min_frames));
    if (!(options.tolerance_deg >= 0.0 && options.tolerance_deg <= 45.0))
        throw std::invalid_argument("search option 'tolerance_deg' must lie in [0, 45], got " +
                                    std::to_string(options.tolerance_deg));
}

struct Candidates {
    PartMask drawn = 0;
    std::array<std::vector<PartKey>, kPartCount> keys;  // sorted; empty for undrawn parts

    std::array<const std::vector<PartKey>*, kPartCount> pointers() const {
        std::array<const std::vector<PartKey>*, kPartCount> out{};
        for (int p = 0; p < kPartCount; ++p)
            if (drawn & (1u << p)) out[p] = &keys[p];
        return out;
    }
    bool allows(int part, PartKey key) const {
        return std::binary_search(keys[part].begin(), keys[part].end(), key);
    }
};

Candidates candidates_of(const Sketch& sketch, const IndexConfig& config, const SearchOptions& options) {
    Candidates c;
    const SketchView view{options.view_deg, options.view_tolerance_deg};
    for (int p = 0; p < kPartCount; ++p) {
        const auto part = static_cast<Part>(p);
        if (!sketch.constrained(part)) continue;
        c.drawn |= part_bit(part);
        c.keys[p] = candidate_keys(sketch, part, config, options.tolerance_deg, view);
    }
    if (!c.drawn) throw std::invalid_argument("sketch has nothing to match: no part is fully drawn");
    return c;
}

// Scores results against the drawing: from the direction cells the index
// holds, and from their frames for a clip it holds none of.
class ShapeScorer {
public:
    ShapeScorer(const DrawingCells& drawing, const SegmentIndex& index, FrameSource& frames)
        : drawing_(drawing), index_(index), frames_(frames) {}

    // A run of a clip (dense number); nullopt when it scores above `enough`.
    std::optional<ShapeFit> fit(std::uint32_t clip, long start_frame, long end_frame, ScoreUnits enough) {
        return closest_indexed_frame(drawing_, index_, frames_, clip, start_frame, end_frame, buffer_, enough);
    }
    void score(SearchResult& r) {
        const ShapeFit fit = closest_frame(drawing_, index_, frames_, r.clip_id, r.start_frame, r.end_frame, buffer_);
        r.score = fit.score;
        r.best_frame = fit.best_frame;
    }

private:
    const DrawingCells& drawing_;
    const SegmentIndex& index_;
    FrameSource& frames_;
    std::vector<BoneFrame> buffer_;
};

class IndexSearch {
public:
    // allowed: a flag per dense clip number, empty for every clip (AllowedClips::dense_flags).
    IndexSearch(const Sketch& sketch, const SearchOptions& options, const Candidates& candidates,
                const SegmentIndex& index, FrameSource* frames, const std::vector<std::uint8_t>& allowed)
        : options_(options), candidates_(candidates), index_(index), allowed_(allowed), frames_(frames),
          drawing_(sketch) {
        if (frames) scorer_.emplace(drawing_, index, *frames);
        if (!options.frontal()) viewed_.emplace(sketch, options.view_deg, options.view_tolerance_deg);
        PartMask incomplete = 0;
        for (int p = 0; p < kPartCount; ++p)
            if (sketch.incomplete(static_cast<Part>(p))) incomplete |= 1u << p;
        incomplete_ = part_names(incomplete);
        for (int i = 0; i < drawing_.count(); ++i)
            for (int p = 0; p < kPartCount; ++p) {
                const auto bones = part_bones(static_cast<Part>(p));
                for (int place = 0; place < 2; ++place)
                    if (static_cast<int>(bones[place]) == drawing_.bone(i)) {
                        PartBones& b = drawn_bones_[p];
                        b.drawn[b.count] = i;
                        b.place[b.count] = place;
                        ++b.count;
                    }
            }
    }

    std::vector<SearchResult> run(SearchCounts& counts) {
        const PartMask drawn = candidates_.drawn;
        const long full = full_level();
        counts.full_matches = full;
        counts.lowest_level = part_count(drawn);
        long seen = full;
        for (int level = part_count(drawn) - 1; level >= 1 && seen < options_.limit; --level) {
            const long n = partial_level(level);
            counts.partial_matches += n;
            counts.lowest_level = level;
            seen += n;
        }
        counts.shape_scored = scored_;
        return finish();
    }

private:
    bool allowed(std::uint32_t clip) const { return allowed_.empty() || allowed_[clip]; }

    // A combination's first n runs that come from allowed clips.
    long allowed_runs(const CombinationIndex& combos, const Combination& c, std::size_t n) const {
        if (allowed_.empty()) return static_cast<long>(n);
        long k = 0;
        for (auto r = combos.runs_begin(c), e = r + n; r != e; ++r) k += allowed(r->clip) ? 1 : 0;
        return k;
    }

    SearchResult make(PartMask parts, const CombinationRun& run, long frequency) const {
        SearchResult r;
        r.clip_id = index_.clip_id(run.clip);
        r.start_frame = run.start_frame;
        r.end_frame = run.end_frame;
        r.matched_parts = part_count(parts);
        r.frequency = frequency;
        r.score = std::numeric_limits<double>::quiet_NaN();
        r.best_frame = r.start_frame + (r.end_frame - r.start_frame) / 2;
        return r;
    }

    std::size_t room() const {
        const auto limit = static_cast<std::size_t>(options_.limit);  // check_options: at least 1
        return limit > out_.size() ? limit - out_.size() : 0;
    }

    // Sorts a level's results and keeps what fits.
    void take(std::vector<SearchResult>& level, std::vector<PartMask>& masks) {
        std::vector<std::size_t> order(level.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        const std::size_t keep = std::min(room(), order.size());
        const auto before = [&](std::size_t a, std::size_t b) {
            return ranks_before(level[a], level[b], options_.rank);
        };
        std::partial_sort(order.begin(), order.begin() + keep, order.end(), before);
        for (std::size_t i = 0; i < keep; ++i) {
            out_.push_back(std::move(level[order[i]]));
            out_masks_.push_back(masks[order[i]]);
        }
    }

    // A combination of the drawn parts whose keys are candidates, and its
    // number of runs (of at least min_frames).
    struct Group {
        const Combination* combination;
        long frequency;
    };

    // Every full match competes on its score; the runs' bounds tell which can
    // reach the top. They are computed for every run (two bytes each), but
    // only the runs with the lowest are gathered and offered, in rounds:
    // first those up to a little past the limit-th lowest bound, then, if the
    // scores kept leave room, those up to what the last one kept scored.
    void closest_full_matches(const CombinationIndex& combos, const std::vector<Group>& groups, long total) {
        const std::size_t keep = std::min<std::size_t>(room(), static_cast<std::size_t>(total));
        if (keep == 0) return;
        // Bounds for every run (total counts only the allowed clips' runs).
        std::size_t runs = 0;
        for (const Group& g : groups) runs += static_cast<std::size_t>(g.frequency);
        std::vector<std::uint16_t> bounds(runs + kRunBlock);
        const ArcBones bones = arc_bones(combos);
        std::vector<long> frequency;
        std::vector<std::uint32_t> count(255u * static_cast<unsigned>(bones.count) + 1, 0);  // runs per bound
        std::size_t at = 0;
        for (const Group& g : groups) {
            const auto n = static_cast<std::size_t>(g.frequency);
            // Blocks past this group's runs are overwritten by the next group's.
            run_bounds(combos, bones, *g.combination, n, bounds.data() + at);
            const CombinationRun* run = combos.runs_begin(*g.combination);
            for (std::size_t r = at; r < at + n; ++r, ++run)
                if (allowed(run->clip)) ++count[bounds[r]];
            at += n;
            frequency.push_back(g.frequency);
        }
        while (count.size() > 1 && count.back() == 0) count.pop_back();
        const std::vector<PartMask> masks(frequency.size(), candidates_.drawn);
        // The first round: up to the keep-th lowest bound, and 3° further.
        const unsigned most = static_cast<unsigned>(count.size()) - 1;
        std::size_t seen = 0;
        unsigned high = 0;
        while (seen + count[high] < keep) seen += count[high++];
        const double arc_cell_deg = drawing_.degrees(ScoreUnits(1) << kUnitsPerArcCellShift);
        high = std::min(most, high + static_cast<unsigned>(std::ceil(3.0 / arc_cell_deg)));
        ClosestSelection selection(*this, keep, frequency, masks);
        std::vector<Piece> pieces;
        std::vector<std::size_t> next;  // per bound of the round, where its next piece goes
        for (unsigned low = 0;;) {
            // In order of bound without sorting: each bound's runs go to their own stretch.
            next.assign(high - low + 2, 0);
            for (unsigned b = low; b <= high; ++b) next[b - low + 1] = next[b - low] + count[b];
            pieces.resize(next.back());
            std::size_t i = 0;
            for (std::uint32_t number = 0; number < groups.size(); ++number) {
                const CombinationRun* r = combos.runs_begin(*groups[number].combination);
                for (const CombinationRun* e = r + groups[number].frequency; r != e; ++r, ++i)
                    if (bounds[i] >= low && bounds[i] <= high && allowed(r->clip))
                        pieces[next[bounds[i] - low]++] = {r->clip, r->start_frame, r->end_frame, number, bounds[i]};
            }
            selection.offer(pieces);
            const unsigned reach = selection.reach();
            if (high >= most || reach <= high) break;
            low = high + 1;
            high = std::min(reach, most);
        }
        selection.finish();
    }

    long full_level() {
        const PartMask drawn = candidates_.drawn;
        const CombinationIndex& combos = index_.combinations(drawn);
        found_.clear();
        combos.matching(candidates_.pointers(), found_);
        std::vector<Group> groups;
        long total = 0;  // of the allowed clips
        for (const Combination* c : found_) {
            const std::size_t n = combos.runs_at_least(*c, options_.min_frames);
            if (n == 0) continue;
            groups.push_back({c, static_cast<long>(n)});
            total += allowed_runs(combos, *c, n);
        }

        std::vector<SearchResult> level;
        std::vector<PartMask> masks;
        if (viewed_ && options_.rank == RankMode::shape) {
            for (const Group& g : groups)
                for (auto r = combos.runs_begin(*g.combination), e = r + g.frequency; r != e; ++r)
                    if (allowed(r->clip)) level.push_back(make(drawn, *r, g.frequency));
            score_viewed(level);
            masks.assign(level.size(), drawn);
            take(level, masks);
            return total;
        }
        if (options_.rank == RankMode::shape) {
            closest_full_matches(combos, groups, total);
            return total;
        }

        // Paper ranking: frequency first, so whole combinations of higher
        // frequency come before any of lower; only the tier where `limit` is
        // reached needs its runs compared, and then only each combination's
        // longest ones (its runs are kept longest first). A heap hands out
        // the tiers from the top without sorting the rest.
        const auto lower = [](const Group& a, const Group& b) { return a.frequency < b.frequency; };
        std::make_heap(groups.begin(), groups.end(), lower);
        auto heap_end = groups.end();
        while (heap_end != groups.begin() && room() > 0) {
            const long frequency = groups.front().frequency;
            const std::size_t per_group = std::min<std::size_t>(room(), static_cast<std::size_t>(frequency));
            level.clear();
            while (heap_end != groups.begin() && groups.front().frequency == frequency) {
                const Combination& c = *groups.front().combination;
                std::size_t taken = 0;
                for (auto r = combos.runs_begin(c), e = r + frequency; r != e && taken < per_group; ++r) {
                    if (!allowed(r->clip)) continue;
                    level.push_back(make(drawn, *r, frequency));
                    ++taken;
                }
                std::pop_heap(groups.begin(), heap_end, lower);
                --heap_end;
            }
            masks.assign(level.size(), drawn);
            take(level, masks);
        }
        return total;
    }

    // The drawn bones with arcs in a combination index (a drawn bone of a
    // part not wholly drawn has none), as DrawingCells numbers them.
    struct ArcBones {
        std::array<int, kBoneCount> drawn{};
        int count = 0;
    };
    ArcBones arc_bones(const CombinationIndex& combos) const {
        ArcBones bones;
        for (int i = 0; i < drawing_.count(); ++i)
            if (combos.has_arcs(drawing_.bone(i))) bones.drawn[bones.count++] = i;
        return bones;
    }

    // The bounds of a combination's first n runs, in arc cells, into
    // out[0, n); out must have room for a block more (DrawingCells::run_bounds).
    void run_bounds(const CombinationIndex& combos, const ArcBones& bones, const Combination& c, std::size_t n,
                    std::uint16_t* out) const {
        std::array<const std::uint8_t*, kBoneCount> starts{}, extents{};
        for (int j = 0; j < bones.count; ++j) {
            starts[j] = combos.arc_starts(c, drawing_.bone(bones.drawn[j]));
            extents[j] = combos.arc_extents(c, drawing_.bone(bones.drawn[j]));
        }
        drawing_.run_bounds(bones.drawn.data(), starts.data(), extents.data(), bones.count, n, out);
    }

    // A result of a partial level, or a full match when ranking by shape,
    // before it is known to be kept.
    struct Piece {
        std::uint32_t clip;
        std::int32_t start_frame, end_frame;
        std::uint32_t combination;  // into the level's frequencies and masks
        // Its bound in arc cells (shape ranking only): its run's, and for a
        // piece of a partial level its other parts' too.
        std::uint16_t bound;
    };

    // Pieces in increasing order of bound, the order among equal bounds
    // kept: by counting, as bounds are small numbers.
    static void sort_by_bound(std::vector<Piece>& pieces) {
        std::vector<std::size_t> next;
        for (const Piece& p : pieces) {
            if (p.bound + 1u >= next.size()) next.resize(p.bound + 2u, 0);
            ++next[p.bound + 1u];
        }
        for (std::size_t b = 1; b < next.size(); ++b) next[b] += next[b - 1];
        std::vector<Piece> sorted(pieces.size());
        for (const Piece& p : pieces) sorted[next[p.bound]++] = p;
        pieces.swap(sorted);
    }

    // The shape ranking's top `keep` of the pieces offered to it: what scoring
    // every piece and sorting would keep. Pieces come in rounds of increasing
    // bounds, each in order of bound; each is scored in that order, until the
    // bound cannot reach the last kept.
    class ClosestSelection {
    public:
        ClosestSelection(IndexSearch& search, std::size_t keep, const std::vector<long>& frequency,
                         const std::vector<PartMask>& mask_of)
            : search_(search), keep_(keep), frequency_(frequency), mask_of_(mask_of) {}

        // pieces: in increasing order of bound.
        void offer(const std::vector<Piece>& pieces) {
            if (keep_ == 0) return;
            for (const Piece& piece : pieces) {
                // A bound equal to the last kept's score may still win its tie on clip order.
                if (full() && search_.drawing_.run_bound(piece.bound) > best_.front().units) return;
                score(piece);
            }
        }

        // The highest run bound, in arc cells, that can still reach the last kept.
        unsigned reach() const {
            if (!full()) return ~0u;
            // Every score includes the run bound of no arc distance.
            const ScoreUnits above = best_.front().units - search_.drawing_.run_bound(0);
            return static_cast<unsigned>(std::min<ScoreUnits>(above >> kUnitsPerArcCellShift, ~0u));
        }

        // Hands the kept results out, in rank order.
        void finish() {
            std::sort(best_.begin(), best_.end(), before);
            for (const Kept& k : best_) {
                const PartMask mask = mask_of_[k.piece.combination];
                SearchResult r = search_.make(mask, CombinationRun{k.piece.clip, k.piece.start_frame, k.piece.end_frame},
                                              frequency_[k.piece.combination]);
                r.score = search_.drawing_.degrees(k.units);
                r.best_frame = k.best_frame;
                search_.out_.push_back(std::move(r));
                search_.out_masks_.push_back(mask);
            }
            best_.clear();
        }

    private:
        struct Kept {
            ScoreUnits units;  // its score, exact
            Piece piece;
            long best_frame;
        };
        // The shape ranking's order within a level (ranks_before): score, then
        // clip (dense numbers keep the clip_id order), then start.
        static bool before(const Kept& a, const Kept& b) {
            if (a.units != b.units) return a.units < b.units;
            if (a.piece.clip != b.piece.clip) return a.piece.clip < b.piece.clip;
            return a.piece.start_frame < b.piece.start_frame;
        }
        bool full() const { return best_.size() == keep_; }

        void score(const Piece& piece) {
            ++search_.scored_;
            const ScoreUnits enough = full() ? best_.front().units : kAnyScore;
            const auto fit = search_.scorer_->fit(piece.clip, piece.start_frame, piece.end_frame, enough);
            if (!fit) return;
            const Kept k{fit->units, piece, fit->best_frame};
            if (!full()) {
                best_.push_back(k);
                std::push_heap(best_.begin(), best_.end(), before);
            } else if (before(k, best_.front())) {
                std::pop_heap(best_.begin(), best_.end(), before);
                best_.back() = k;
                std::push_heap(best_.begin(), best_.end(), before);
            }
        }

        IndexSearch& search_;
        std::size_t keep_;
        const std::vector<long>& frequency_;
        const std::vector<PartMask>& mask_of_;
        std::vector<Kept> best_;  // a heap, the worst kept on top
    };

    // Enumerates every result with exactly `level` matched parts; returns how many.
    long partial_level(int level) {
        const PartMask drawn = candidates_.drawn;
        std::vector<Piece> pieces;
        std::vector<long> frequency;
        std::vector<PartMask> mask_of;
        std::vector<std::uint16_t> bounds;  // of one combination's runs (shape ranking only)
        for (PartMask subset = drawn; subset; subset = (subset - 1) & drawn) {
            if (part_count(subset) != level) continue;
            const CombinationIndex& combos = index_.combinations(subset);
            found_.clear();
            combos.matching(candidates_.pointers(), found_);
            const PartMask others = drawn & ~subset;
            // Run bounds are frontal: a search from another view scores every piece.
            const bool shape = options_.rank == RankMode::shape && !viewed_;
            const ArcBones bones = arc_bones(combos);
            for (const Combination* c : found_) {
                const std::size_t first = pieces.size();
                const auto number = static_cast<std::uint32_t>(frequency.size());
                const std::size_t usable = combos.runs_at_least(*c, options_.min_frames);
                if (shape) {
                    bounds.resize(usable + kRunBlock);
                    run_bounds(combos, bones, *c, usable, bounds.data());
                }
                for (std::size_t i = 0; i < usable; ++i) {
                    const CombinationRun& run = combos.runs_begin(*c)[i];
                    // A piece lies inside its run, so the run's bound holds for it. A
                    // clip filtered out only counts toward the frequency: no tighter bound.
                    pieces_outside(run, others, number, shape ? bounds[i] : std::uint16_t(0),
                                   shape && allowed(run.clip) ? ~subset & kAllParts : 0, pieces);
                }
                if (pieces.size() == first) continue;
                frequency.push_back(static_cast<long>(pieces.size() - first));
                mask_of.push_back(subset);
            }
        }
        // Frequencies count every clip; only allowed clips' pieces compete.
        if (!allowed_.empty())
            pieces.erase(std::remove_if(pieces.begin(), pieces.end(), [&](const Piece& p) { return !allowed(p.clip); }),
                         pieces.end());
        const long n = static_cast<long>(pieces.size());
        if (viewed_ && options_.rank == RankMode::shape) {
            std::vector<SearchResult> level;
            std::vector<PartMask> masks;
            for (const Piece& piece : pieces) {
                level.push_back(make(mask_of[piece.combination], CombinationRun{piece.clip, piece.start_frame, piece.end_frame},
                                     frequency[piece.combination]));
                masks.push_back(mask_of[piece.combination]);
            }
            score_viewed(level);
            take(level, masks);
            return n;
        }
        if (options_.rank == RankMode::shape) {
            sort_by_bound(pieces);
            ClosestSelection selection(*this, std::min(room(), pieces.size()), frequency, mask_of);
            selection.offer(pieces);
            selection.finish();
            return n;
        }
        // ranks_before's order, on the pieces' own fields (dense clip numbers
        // keep the clip_id order).
        const auto before = [&](const Piece& a, const Piece& b) {
            const long fa = frequency[a.combination], fb = frequency[b.combination];
            if (fa != fb) return fa > fb;
            const long da = long(a.end_frame) - a.start_frame, db = long(b.end_frame) - b.start_frame;
            if (da != db) return da > db;
            if (a.clip != b.clip) return a.clip < b.clip;
            return a.start_frame < b.start_frame;
        };
        const std::size_t keep = std::min(room(), pieces.size());
        std::partial_sort(pieces.begin(), pieces.begin() + keep, pieces.end(), before);
        for (std::size_t i = 0; i < keep; ++i) {
            const Piece& piece = pieces[i];
            out_.push_back(make(mask_of[piece.combination],
                                CombinationRun{piece.clip, piece.start_frame, piece.end_frame},
                                frequency[piece.combination]));
            out_masks_.push_back(mask_of[piece.combination]);
        }
        return n;
    }

    // Seen from another view: each result's best frame and score from its
    // frames' vectors (view_score.h), the earliest frame on ties. Over a range
    // of views every frame is first sifted at views 10° apart (a score never
    // below the finer one), and only the results that sift best, a few times
    // the room left, are scored finely; the rest keep their sifted score,
    // which ranks them no higher than they would be.
    void score_viewed(std::vector<SearchResult>& results) {
        const auto score_all = [&](SearchResult& r, bool fine) {
            buffer_.clear();
            frames_->frames(r.clip_id, r.start_frame, r.end_frame, buffer_);
            if (static_cast<long>(buffer_.size()) != r.end_frame - r.start_frame + 1)
                throw std::runtime_error("frame vectors of clip " + std::to_string(r.clip_id) + " lack frames of " +
                                         std::to_string(r.start_frame) + ".." + std::to_string(r.end_frame) +
                                         "; rebuild the index");
            const UpAxis up = frames_->up_axis(r.clip_id);
            r.score = std::numeric_limits<double>::infinity();
            for (std::size_t f = 0; f < buffer_.size(); ++f) {
                const double score = (fine ? viewed_->fit(buffer_[f], up) : viewed_->coarse_fit(buffer_[f], up)).score;
                if (score < r.score) {
                    r.score = score;
                    r.best_frame = r.start_frame + static_cast<long>(f);
                }
            }
            ++scored_;
        };
        const bool sift = viewed_->has_range();
        for (SearchResult& r : results) score_all(r, !sift);
        if (!sift) return;
        const std::size_t refine = std::min(results.size(), 4 * room() + 40);
        std::vector<std::size_t> order(results.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::partial_sort(order.begin(), order.begin() + static_cast<long>(refine), order.end(),
                          [&](std::size_t a, std::size_t b) { return ranks_before(results[a], results[b], RankMode::shape); });
        for (std::size_t i = 0; i < refine; ++i) score_all(results[order[i]], true);
    }

    // The least arc distance, in arc cells, of the drawn bones of part q to
    // the arcs of its segments over frames [lo, hi] of a clip: a bound on
    // those bones' share of any of those frames' scores. 0 where a frame has
    // no segment of q.
    unsigned segments_bound(int q, std::uint32_t clip, std::int32_t lo, std::int32_t hi) const {
        const PartBones& bones = drawn_bones_[q];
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

    // The frames of a run where no part of `others` has a candidate key. With
    // `tighten` (the shape ranking), each piece's bound adds, for each part
    // in it, its drawn bones' bound from their segments (the run's bound
    // counts only the bones of the run's own parts).
    void pieces_outside(const CombinationRun& run, PartMask others, std::uint32_t combination,
                        std::uint16_t bound, PartMask tighten, std::vector<Piece>& out) {
        covered_.clear();
        for (int q = 0; q < kPartCount; ++q) {
            if (!(others & (1u << q))) continue;
            const auto* first = index_.begin(static_cast<Part>(q), run.clip);
            const auto* last = index_.end(static_cast<Part>(q), run.clip);
            // A part's segments are disjoint and ordered, so their ends are ordered too.
            first = std::lower_bound(first, last, run.start_frame,
                                     [](const IndexedSegment& s, std::int32_t f) { return s.end_frame < f; });
            for (; first != last && first->start_frame <= run.end_frame; ++first)
                if (candidates_.allows(q, first->key))
                    covered_.push_back({std::max(first->start_frame, run.start_frame),
                                        std::min(first->end_frame, run.end_frame)});
        }
        if (covered_.size() > 1) std::sort(covered_.begin(), covered_.end());
        std::int32_t from = run.start_frame;
        const auto emit = [&](std::int32_t lo, std::int32_t hi) {
            if (long(hi) - lo + 1 < options_.min_frames) return;
            unsigned piece_bound = bound;
            for (int q = 0; q < kPartCount; ++q)
                if ((tighten & (1u << q)) && drawn_bones_[q].count > 0) piece_bound += segments_bound(q, run.clip, lo, hi);
            out.push_back({run.clip, lo, hi, combination, static_cast<std::uint16_t>(piece_bound)});
        };
        for (const auto& [lo, hi] : covered_) {
            if (lo > from) emit(from, lo - 1);
            from = std::max(from, hi + 1);
        }
        if (from <= run.end_frame) emit(from, run.end_frame);
    }

    std::vector<SearchResult> finish() {
        const std::string unconstrained = part_names(~candidates_.drawn & kAllParts);
        for (std::size_t i = 0; i < out_.size(); ++i) {
            SearchResult& r = out_[i];
            r.rank = static_cast<long>(i) + 1;
            r.parts = part_names(out_masks_[i]);
            r.unconstrained = unconstrained;
            r.incomplete = incomplete_;
            if (options_.rank == RankMode::paper && scorer_) scorer_->score(r);
        }
        return std::move(out_);
    }

    const SearchOptions& options_;
    const Candidates& candidates_;
    const SegmentIndex& index_;
    const std::vector<std::uint8_t>& allowed_;
    FrameSource* frames_;
    std::optional<ShapeScorer> scorer_;
    std::optional<ViewedDrawing> viewed_;  // when seen from another view than the front
    std::vector<BoneFrame> buffer_;
    std::vector<SearchResult> out_;
    std::vector<PartMask> out_masks_;
    std::vector<const Combination*> found_;
    std::vector<std::pair<std::int32_t, std::int32_t>> covered_;
    DrawingCells drawing_;
    std::string incomplete_;  // the sketch's parts drawn in part
    // Per part, its drawn bones of some length (as DrawingCells numbers them)
    // and their places in part_bones: what the part's segments' arcs bound.
    struct PartBones {
        int count = 0;
        std::array<int, 2> drawn{}, place{};
    };
    std::array<PartBones, kPartCount> drawn_bones_{};
    long scored_ = 0;  // results the shape ranking scored
};

void check_frames(const SearchOptions& options, const FrameSource* frames) {
    if (options.rank == RankMode::shape && !frames)
        throw std::invalid_argument(
            "rank \"shape\" needs the frames' bone vectors, and none are available");
}

// One search of one drawing (the drawing itself or its mirror), `limit` deep.
using Pass = std::function<std::vector<SearchResult>(const Sketch&, long limit)>;

// What the options ask beyond one plain search: the drawing's mirror searched
// too and the two lists ranked together, and repeats of one moment passed
// over. Both halves are searched `depth` deep: the first `depth` of the merged
// list are then exact, and passing over repeats, which looks only at the
// results ranked higher, gives the same first results on them as on the
// whole list; when that leaves fewer than `limit`, deeper.
std::vector<SearchResult> combined_passes(const Sketch& sketch, const SearchOptions& options, FrameSource* frames,
                                          const Pass& pass) {
    constexpr long kMaxDepth = 100000;
    const long limit = options.limit;
    const bool distinct = options.distinct_s > 0.0;
    // Repeats are common (a held pose cut by key changes): start well past the limit.
    long depth = distinct ? std::min(kMaxDepth, std::max(limit * 4, limit + 40)) : limit;
    // The mirror constrains the parts the drawing does, left and right swapped.
    std::optional<Sketch> mirror;
    if (options.mirror) mirror = mirror_sketch(sketch);
    std::unordered_map<std::int64_t, long> window;  // per clip, frames within distinct_s
    const auto window_of = [&](std::int64_t clip) {
        auto it = window.find(clip);
        if (it == window.end())
            it = window.emplace(clip, std::lround(options.distinct_s / frames->frame_time(clip))).first;
        return it->second;
    };
    for (;;) {
        std::vector<SearchResult> merged = pass(sketch, depth);
        bool complete = static_cast<long>(merged.size()) < depth;
        if (mirror) {
            std::vector<SearchResult> other = pass(*mirror, depth);
            complete = complete && static_cast<long>(other.size()) < depth;
            for (auto& r : other) r.mirrored = true;
            std::vector<SearchResult> both;
            both.reserve(merged.size() + other.size());
            // Each list is in rank order; the drawing's own result first on a tie.
            std::merge(merged.begin(), merged.end(), other.begin(), other.end(), std::back_inserter(both),
                       [&](const SearchResult& a, const SearchResult& b) { return ranks_before(a, b, options.rank); });
            if (static_cast<long>(both.size()) > depth) both.resize(static_cast<std::size_t>(depth));
            merged.swap(both);
        }
        std::vector<SearchResult> out;
        for (auto& r : merged) {
            if (static_cast<long>(out.size()) == limit) break;
            bool repeats = false;
            if (distinct) {
                const long w = window_of(r.clip_id);
                for (const auto& k : out)
                    if (k.clip_id == r.clip_id && std::labs(k.best_frame - r.best_frame) < w) {
                        repeats = true;
                        break;
                    }
            }
            if (!repeats) out.push_back(std::move(r));
        }
        if (static_cast<long>(out.size()) >= limit || complete || depth >= kMaxDepth) {
            for (std::size_t i = 0; i < out.size(); ++i) out[i].rank = static_cast<long>(i) + 1;
            return out;
        }
        depth = std::min(kMaxDepth, depth * 4);
    }
}

bool plain(const SearchOptions& options) { return !options.mirror && options.distinct_s == 0.0; }

}  // namespace

std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, const SegmentIndex& index,
                                 FrameSource* frames, SearchCounts* counts, const AllowedClips& allowed) {
    check_options(options);
    check_frames(options, frames);
    const std::vector<std::uint8_t> flags = allowed.dense_flags(index);
    SearchCounts seen;
    const Pass pass = [&](const Sketch& drawing, long limit) {
        SearchOptions one = options;
        one.limit = limit;
        const Candidates candidates = candidates_of(drawing, config, one);
        return IndexSearch(drawing, one, candidates, index, frames, flags).run(seen);
    };
    auto results = plain(options) ? pass(sketch, options.limit) : combined_passes(sketch, options, frames, pass);
    if (counts) *counts = seen;
    return results;
}

std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, SegmentSource& segments,
                                 FrameSource* frames, const AllowedClips& allowed) {
    check_options(options);
    check_frames(options, frames);
    const Pass pass = [&](const Sketch& drawing, long limit) {
        SearchOptions one = options;
        one.limit = limit;
        const Candidates candidates = candidates_of(drawing, config, one);
        // Only candidate segments can take part in a match or cover a frame.
        SegmentIndex index;
        std::vector<ClipInterval> found;
        for (int p = 0; p < kPartCount; ++p) {
            for (PartKey key : candidates.keys[p]) {
                found.clear();
                segments.lookup(static_cast<Part>(p), key, found);
                for (const ClipInterval& s : found)
                    index.add(static_cast<Part>(p), s.key, s.clip_id, s.start_frame, s.end_frame,
                              s.directions.empty() ? nullptr : s.directions.data());
            }
        }
        index.finish();
        SearchCounts seen;
        return IndexSearch(drawing, one, candidates, index, frames, allowed.dense_flags(index)).run(seen);
    };
    return plain(options) ? pass(sketch, options.limit) : combined_passes(sketch, options, frames, pass);
}

}  // namespace posesketch
