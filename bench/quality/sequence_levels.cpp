// The sequence levels (sequence_levels.h).
#include "sequence_levels.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "deterministic_random.h"
#include "quality_scores.h"

namespace posesketch::quality {
namespace {

constexpr double kMinGapSeconds = 0.3;
constexpr double kMaxGapSeconds = 1.0;
constexpr double kJitterDeg = 10.0;  // the "jitter 10°" level's drawing

std::string percent(const RankTally& t, int k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", 100.0 * t.hit_at(k));
    return buf;
}

std::string mrr(const RankTally& t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", t.mean_reciprocal_rank());
    return buf;
}

}  // namespace

std::optional<SequenceQuery> make_sequence_query(const Corpus& corpus, const QuerySource& source, int index,
                                                 int drawings, std::uint64_t seed) {
    const auto& clip = corpus.clips.at(source.clip);
    // Streams of their own, apart from the single levels' (level << 32).
    DeterministicRandom random(
        mix_seed(seed, (static_cast<std::uint64_t>(1000 + drawings) << 32) + static_cast<std::uint64_t>(index)));
    SequenceQuery q;
    q.clip = source.clip;
    q.window_frames = hit_window_frames(clip.frame_time);
    q.frames.push_back(source.frame);
    for (int d = 1; d < drawings; ++d) {
        const long step = std::max(1L, std::lround(random.uniform(kMinGapSeconds, kMaxGapSeconds) / clip.frame_time));
        q.frames.push_back(q.frames.back() + step);
    }
    const long last = static_cast<long>(clip.poses.size()) - 1;
    if (q.frames.back() > last) {
        const long back = q.frames.back() - last;
        if (q.frames.front() < back) return std::nullopt;
        for (long& f : q.frames) f -= back;
    }
    DrawingStyle style;
    style.jitter_deg = kJitterDeg;
    for (long f : q.frames) {
        auto drawn = draw_query(clip.poses.at(static_cast<std::size_t>(f)), clip.up, style, random);
        if (!drawn) return std::nullopt;
        q.drawn.push_back(std::move(*drawn));
    }
    return q;
}

bool is_occurrence_hit(const SequenceMatch& match, const SequenceQuery& query, bool strict) {
    if (match.clip != query.clip || match.frames.size() != query.frames.size()) return false;
    for (std::size_t i = 0; i < query.frames.size(); ++i) {
        const long f = query.frames[i];
        if (strict ? std::labs(match.frames[i] - f) > query.window_frames
                   : f < match.start_frame - query.window_frames || f > match.end_frame + query.window_frames)
            return false;
    }
    return true;
}

std::string sequence_levels_section(const Corpus& corpus, SearchBackend& backend,
                                    const std::vector<QuerySource>& sources, int count, std::uint64_t seed) {
    std::ostringstream o;
    o << "\n### Sequences\n\n"
      << "Two and three frames of the source clip, each the next 0.3 to 1 s after the one before (uniform), "
         "drawn with jitter up to 10° as the \"jitter 10°\" level draws, searched as one `sketch_sequence` "
         "(default options: max_gap_s 1, pose_limit 1000), against `sketch_search` of the first drawing alone "
         "(default options). A sequence hits when it is from the source clip and its span holds every source "
         "frame (within ±0.25 s); strictly, when each drawing's best frame lies within 0.25 s of its source "
         "frame. The single search hits as in the tables above (its run holds the first frame, ±0.25 s); "
         "strictly, when its best frame lies within 0.25 s of it. Sources are the first of the sampled "
         "frames whose sequence fits in the clip and is drawable.\n\n"
      << "| drawings | queries | sequence hit@1 | hit@10 | MRR | strict hit@10 | first drawing alone hit@1 | hit@10 | "
         "MRR | strict hit@10 |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (int drawings : {2, 3}) {
        RankTally sequence, sequence_strict, single, single_strict;
        int made = 0;
        for (int i = 0; i < static_cast<int>(sources.size()) && made < count; ++i) {
            const auto q = make_sequence_query(corpus, sources[i], i, drawings, seed);
            if (!q) continue;
            ++made;
            const auto found = backend.sequence(q->drawn, R"({"limit": 10})");
            int rank = 0, strict_rank = 0;
            for (std::size_t r = 0; r < found.size(); ++r) {
                if (!rank && is_occurrence_hit(found[r], *q, false)) rank = static_cast<int>(r) + 1;
                if (!strict_rank && is_occurrence_hit(found[r], *q, true)) strict_rank = static_cast<int>(r) + 1;
            }
            sequence.add(rank);
            sequence_strict.add(strict_rank);
            const QueryTarget target{q->clip, q->frames[0], q->window_frames};
            const auto first = backend.search(q->drawn[0], R"({"limit": 10})");
            single.add(first_pose_hit(first, target, 10));
            int strict_single = 0;
            for (std::size_t r = 0; r < first.size() && !strict_single; ++r)
                if (first[r].clip == q->clip && std::labs(first[r].best_frame - q->frames[0]) <= q->window_frames)
                    strict_single = static_cast<int>(r) + 1;
            single_strict.add(strict_single);
        }
        o << "| " << drawings << " | " << made << " | " << percent(sequence, 1) << " | " << percent(sequence, 10)
          << " | " << mrr(sequence) << " | " << percent(sequence_strict, 10) << " | " << percent(single, 1) << " | "
          << percent(single, 10) << " | " << mrr(single) << " | " << percent(single_strict, 10) << " |\n";
    }
    return o.str();
}

}  // namespace posesketch::quality
