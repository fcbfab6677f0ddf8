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
#include <limits>
#include <memory>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

#include "combination_index.h"
#include "ranking.h"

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

Candidates candidates_of(const Sketch& sketch, const IndexConfig& config, double tolerance_deg) {
    Candidates c;
    for (int p = 0; p < kPartCount; ++p) {
        const auto part = static_cast<Part>(p);
        if (!sketch.constrained(part)) continue;
        c.drawn |= part_bit(part);
        c.keys[p] = candidate_keys(sketch, part, config, tolerance_deg);
    }
    if (!c.drawn) throw std::invalid_argument("sketch has nothing to match: no part is fully drawn");
    return c;
}

// Scores results against the drawing from their frames, reading only the
// frames that can matter where the index holds their direction cells.
class ShapeScorer {
public:
    ShapeScorer(const Sketch& sketch, const DrawingBounds& bounds, const SegmentIndex& index, FrameSource& frames)
        : sketch_(sketch), bounds_(bounds), index_(index), frames_(frames) {}

    // False, leaving r unscored, when its score would be above `enough`.
    bool score(SearchResult& r, std::uint32_t clip, double enough = std::numeric_limits<double>::infinity()) {
        std::optional<ShapeFit> fit;
        if (index_.has_directions(clip))
            fit = bounded_shape_fit(sketch_, bounds_, frames_, r.clip_id, r.start_frame, r.end_frame,
                                    index_.directions(clip, static_cast<std::int32_t>(r.start_frame)), enough, buffer_);
        else
            fit = best_shape_fit(sketch_, frames_, r.clip_id, r.start_frame, r.end_frame, buffer_);
        if (!fit || fit->score > enough) return false;
        r.score = fit->score;
        r.best_frame = fit->best_frame;
        return true;
    }

private:
    const Sketch& sketch_;
    const DrawingBounds& bounds_;
    const SegmentIndex& index_;
    FrameSource& frames_;
    std::vector<BoneFrame> buffer_;
};

class IndexSearch {
public:
    IndexSearch(const Sketch& sketch, const SearchOptions& options, const Candidates& candidates,
                const SegmentIndex& index, FrameSource* frames)
        : options_(options), candidates_(candidates), index_(index), bound_(sketch) {
        if (frames) scorer_.emplace(sketch, bound_, index, *frames);
        limit_ = static_cast<std::size_t>(options.limit);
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

    std::size_t room() const { return limit_ > out_.size() ? limit_ - out_.size() : 0; }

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

    long full_level() {
        const PartMask drawn = candidates_.drawn;
        const CombinationIndex& combos = index_.combinations(drawn);
        found_.clear();
        combos.matching(candidates_.pointers(), found_);
        struct Group {
            const Combination* combination;
            long frequency;
        };
        std::vector<Group> groups;
        long total = 0;
        for (const Combination* c : found_) {
            const long n = static_cast<long>(combos.runs_at_least(*c, options_.min_frames));
            if (n == 0) continue;
            groups.push_back({c, n});
            total += n;
        }

        std::vector<SearchResult> level;
        std::vector<PartMask> masks;
        if (options_.rank == RankMode::shape) {
            // Every full match competes on its score; the bounds tell which
            // ones can reach the top.
            std::vector<Piece> pieces;
            std::vector<long> frequency;
            pieces.reserve(static_cast<std::size_t>(total));
            for (const Group& g : groups) {
                const auto number = static_cast<std::uint32_t>(frequency.size());
                const RunShape* shape = combos.shapes_begin(*g.combination);
                for (auto r = combos.runs_begin(*g.combination), e = r + g.frequency; r != e; ++r, ++shape)
                    pieces.push_back({r->clip, r->start_frame, r->end_frame, number,
                                      static_cast<std::uint16_t>(bound_.run(shape->data()))});
                frequency.push_back(g.frequency);
            }
            take_closest(pieces, frequency, std::vector<PartMask>(frequency.size(), drawn));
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
                for (auto r = combos.runs_begin(c), e = r + per_group; r != e; ++r)
                    level.push_back(make(drawn, *r, frequency));
                std::pop_heap(groups.begin(), heap_end, lower);
                --heap_end;
            }
            masks.assign(level.size(), drawn);
            take(level, masks);
        }
        return total;
    }

    // A result of a partial level, or a full match when ranking by shape,
    // before it is known to be kept.
    struct Piece {
        std::uint32_t clip;
        std::int32_t start_frame, end_frame;
        std::uint32_t combination;  // into the level's frequencies and masks
        std::uint16_t bound;        // DrawingBounds cells of its run (shape ranking only)
    };

    // The shape ranking's top `room()` pieces: what scoring every piece and
    // sorting would keep. Pieces are taken in order of their runs' bounds;
    // each one's bound is then sharpened from its frames' cells, and pieces
    // are scored from their frames in order of that sharper bound, until no
    // piece left can beat the last one kept.
    void take_closest(std::vector<Piece>& pieces, const std::vector<long>& frequency,
                      const std::vector<PartMask>& mask_of) {
        const std::size_t keep = std::min(room(), pieces.size());
        if (keep == 0) return;
        // A counting sort: bounds are small integers.
        std::uint16_t most = 0;
        for (const Piece& p : pieces) most = std::max(most, p.bound);
        std::vector<std::uint32_t> first(std::size_t(most) + 2, 0);
        for (const Piece& p : pieces) ++first[p.bound + 1];
        for (std::size_t i = 1; i < first.size(); ++i) first[i] += first[i - 1];
        std::vector<std::uint32_t> order(pieces.size());
        for (std::uint32_t i = 0; i < pieces.size(); ++i) order[first[pieces[i].bound]++] = i;

        struct Kept {
            SearchResult result;
            PartMask mask;
        };
        const auto before = [](const Kept& a, const Kept& b) {
            return ranks_before(a.result, b.result, RankMode::shape);
        };
        std::vector<Kept> best;  // a heap, the worst kept on top
        // Bounds are exact in cells; the margin covers the scores' rounding.
        const auto beyond = [&](unsigned cells) {
            return best.size() == keep && bound_.degrees(cells) - 1e-9 > best.front().result.score;
        };
        using Sharpened = std::pair<std::uint16_t, std::uint32_t>;  // frame bound, piece
        std::priority_queue<Sharpened, std::vector<Sharpened>, std::greater<Sharpened>> sharpened;
        std::size_t next = 0;
        for (;;) {
            const unsigned next_bound = next < order.size() ? pieces[order[next]].bound : ~0u;
            // Score what no piece still unsharpened can undercut.
            while (!sharpened.empty() && sharpened.top().first <= next_bound) {
                const auto [cells, i] = sharpened.top();
                if (beyond(cells)) return finish_closest(best);
                sharpened.pop();
                const Piece& piece = pieces[i];
                const PartMask mask = mask_of[piece.combination];
                Kept k{make(mask, CombinationRun{piece.clip, piece.start_frame, piece.end_frame},
                            frequency[piece.combination]),
                       mask};
                ++scored_;
                const double enough = best.size() == keep ? best.front().result.score
                                                          : std::numeric_limits<double>::infinity();
                if (!scorer_->score(k.result, piece.clip, enough)) continue;
                if (best.size() < keep) {
                    best.push_back(std::move(k));
                    std::push_heap(best.begin(), best.end(), before);
                } else if (before(k, best.front())) {
                    std::pop_heap(best.begin(), best.end(), before);
                    best.back() = std::move(k);
                    std::push_heap(best.begin(), best.end(), before);
                }
            }
            if (next == order.size() || beyond(next_bound)) break;
            const std::uint32_t i = order[next++];
            const Piece& piece = pieces[i];
            std::uint16_t cells = piece.bound;
            if (index_.has_directions(piece.clip)) {
                // The frames' own cells: the run's arcs are each bone at its closest, on any frame.
                unsigned least = ~0u;
                for (std::int32_t f = piece.start_frame; f <= piece.end_frame && least > cells; ++f)
                    least = std::min(least, bound_.frame(index_.directions(piece.clip, f)));
                cells = static_cast<std::uint16_t>(std::max<unsigned>(cells, least));
            }
            sharpened.push({cells, i});
        }
        finish_closest(best);
    }

    template <typename Kept>
    void finish_closest(std::vector<Kept>& best) {
        std::sort(best.begin(), best.end(), [](const Kept& a, const Kept& b) {
            return ranks_before(a.result, b.result, RankMode::shape);
        });
        for (Kept& k : best) {
            out_.push_back(std::move(k.result));
            out_masks_.push_back(k.mask);
        }
    }

    // Enumerates every result with exactly `level` matched parts; returns how many.
    long partial_level(int level) {
        const PartMask drawn = candidates_.drawn;
        std::vector<Piece> pieces;
        std::vector<long> frequency;
        std::vector<PartMask> mask_of;
        for (PartMask subset = drawn; subset; subset = (subset - 1) & drawn) {
            if (part_count(subset) != level) continue;
            const CombinationIndex& combos = index_.combinations(subset);
            found_.clear();
            combos.matching(candidates_.pointers(), found_);
            const PartMask others = drawn & ~subset;
            const bool shape = options_.rank == RankMode::shape;
            for (const Combination* c : found_) {
                const std::size_t first = pieces.size();
                const auto number = static_cast<std::uint32_t>(frequency.size());
                const std::size_t usable = combos.runs_at_least(*c, options_.min_frames);
                const RunShape* run_shape = combos.shapes_begin(*c);
                for (auto r = combos.runs_begin(*c), e = r + usable; r != e; ++r, ++run_shape)
                    // A piece lies inside its run, so the run's bound holds for it.
                    pieces_outside(*r, others, number, shape ? static_cast<std::uint16_t>(bound_.run(run_shape->data())) : std::uint16_t(0), pieces);
                if (pieces.size() == first) continue;
                frequency.push_back(static_cast<long>(pieces.size() - first));
                mask_of.push_back(subset);
            }
        }
        const long n = static_cast<long>(pieces.size());
        if (options_.rank == RankMode::shape) {
            take_closest(pieces, frequency, mask_of);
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

    // The frames of a run where no part of `others` has a candidate key.
    void pieces_outside(const CombinationRun& run, PartMask others, std::uint32_t combination,
                        std::uint16_t bound, std::vector<Piece>& out) {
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
            out.push_back({run.clip, lo, hi, combination, bound});
        };
        for (const auto& [lo, hi] : covered_) {
            if (lo > from) emit(from, lo - 1);
            from = std::max(from, hi + 1);
        }
        if (from <= run.end_frame) emit(from, run.end_frame);
    }

    std::vector<SearchResult> finish() {
        const std::string unconstrained = part_names(~candidates_.drawn & ((1u << kPartCount) - 1));
        for (std::size_t i = 0; i < out_.size(); ++i) {
            SearchResult& r = out_[i];
            r.rank = static_cast<long>(i) + 1;
            r.parts = part_names(out_masks_[i]);
            r.unconstrained = unconstrained;
            if (options_.rank == RankMode::paper && scorer_) scorer_->score(r, *index_.clip_number(r.clip_id));
        }
        return std::move(out_);
    }

    const SearchOptions& options_;
    const Candidates& candidates_;
    const SegmentIndex& index_;
    std::optional<ShapeScorer> scorer_;
    std::size_t limit_ = 0;
    std::vector<SearchResult> out_;
    std::vector<PartMask> out_masks_;
    std::vector<const Combination*> found_;
    std::vector<std::pair<std::int32_t, std::int32_t>> covered_;
    DrawingBounds bound_;
    long scored_ = 0;  // results the shape ranking scored from their frames
};

void check_frames(const SearchOptions& options, const FrameSource* frames) {
    if (options.rank == RankMode::shape && !frames)
        throw std::invalid_argument(
            "rank \"shape\" needs the frames' bone vectors, and none are available");
}

}  // namespace

std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, const SegmentIndex& index,
                                 FrameSource* frames, SearchCounts* counts) {
    check_options(options);
    check_frames(options, frames);
    const Candidates candidates = candidates_of(sketch, config, options.tolerance_deg);
    SearchCounts seen;
    auto results = IndexSearch(sketch, options, candidates, index, frames).run(seen);
    if (counts) *counts = seen;
    return results;
}

std::vector<SearchResult> search(const Sketch& sketch, const SearchOptions& options,
                                 const IndexConfig& config, SegmentSource& segments,
                                 FrameSource* frames) {
    check_options(options);
    check_frames(options, frames);
    const Candidates candidates = candidates_of(sketch, config, options.tolerance_deg);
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
    return IndexSearch(sketch, options, candidates, index, frames).run(seen);
}

}  // namespace posesketch
