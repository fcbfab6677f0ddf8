#include "query_set.h"

#include <set>
#include <stdexcept>
#include <utility>

namespace posesketch::quality {
namespace {

// A folder whose frames are all undrawable would loop forever.
constexpr long kMaxTriesPerSource = 10000;

}  // namespace

std::vector<QueryLevel> standard_levels() {
    return {
        {"jitter 0°", 0.0, false, 0.0},
        {"jitter 10°", 10.0, false, 0.0},
        {"jitter 20°", 20.0, false, 0.0},
        {"jitter σ 10°", 10.0, true, 0.0},
        {"turn 15°, jitter 10°", 10.0, false, 15.0},
        {"turn 30°, jitter 10°", 10.0, false, 30.0},
    };
}

std::vector<QueryLevel> added_levels() {
    QueryLevel turn15{"turn 15°, jitter 10°, view tolerance 30°", 10.0, false, 15.0};
    turn15.search_options = "\"view_tolerance_deg\":30";
    turn15.needs_option = "view_tolerance_deg";
    turn15.drawings_of = 4;
    turn15.view_tolerance_deg = 30.0;
    QueryLevel turn30 = turn15;
    turn30.name = "turn 30°, jitter 10°, view tolerance 30°";
    turn30.turn_deg = 30.0;
    turn30.drawings_of = 5;
    QueryLevel side{"side view (turn 90°), jitter 10°, view_deg 90", 10.0, false, -90.0};
    side.fixed_turn = true;
    side.search_options = "\"view_deg\":90";
    side.needs_option = "view_deg";
    side.view_deg = 90.0;
    return {turn15, turn30, side};
}

double query_turn_deg(const QuerySource& source, const QueryLevel& level) {
    return level.fixed_turn ? level.turn_deg : source.turn_sign * level.turn_deg;
}

SampledSources sample_sources(const Corpus& corpus, int count, std::uint64_t seed,
                              const std::vector<QueryLevel>& levels) {
    std::vector<std::vector<int>> clips_of(corpus.folders.size());
    for (int c = 0; c < static_cast<int>(corpus.clips.size()); ++c) {
        for (std::size_t f = 0; f < corpus.folders.size(); ++f)
            if (corpus.clips[c].folder == corpus.folders[f]) clips_of[f].push_back(c);
    }

    SampledSources out;
    std::set<std::pair<int, long>> taken;
    DeterministicRandom random(mix_seed(seed, 0x5A3F1E5ull));
    const int folders = static_cast<int>(corpus.folders.size());
    for (int f = 0; f < folders; ++f) {
        const int share = count / folders + (f < count % folders ? 1 : 0);
        for (int i = 0; i < share; ++i) {
            long tries = 0;
            for (;;) {
                if (++tries > kMaxTriesPerSource)
                    throw std::runtime_error("folder " + corpus.folders[f] +
                                             " has too few drawable frames for the queries asked");
                QuerySource s;
                s.clip = clips_of[f][random.below(clips_of[f].size())];
                const auto& clip = corpus.clips[s.clip];
                s.frame = static_cast<long>(random.below(clip.poses.size()));
                s.turn_sign = random.below(2) ? 1.0 : -1.0;
                if (taken.count({s.clip, s.frame})) continue;
                bool ok = true;
                for (const auto& level : levels)
                    ok = ok && drawable(clip.poses[s.frame], clip.up, s.turn_sign * level.turn_deg);
                if (!ok) {
                    ++out.rejected_frames;
                    continue;
                }
                taken.insert({s.clip, s.frame});
                out.sources.push_back(s);
                break;
            }
        }
    }
    return out;
}

Query make_query(const Corpus& corpus, const QuerySource& source, int index, const QueryLevel& level,
                 int level_index, std::uint64_t seed) {
    const auto& clip = corpus.clips.at(source.clip);
    DrawingStyle style;
    style.jitter_deg = level.jitter_deg;
    style.normal_jitter = level.normal_jitter;
    style.turn_deg = query_turn_deg(source, level);
    DeterministicRandom random(
        mix_seed(seed, (static_cast<std::uint64_t>(level_index + 1) << 32) + static_cast<std::uint64_t>(index)));
    auto drawn = draw_query(clip.poses.at(source.frame), clip.up, style, random);
    if (!drawn) throw std::logic_error("a sampled query frame is not drawable");
    Query q;
    q.source = source;
    q.target = {source.clip, source.frame, hit_window_frames(clip.frame_time)};
    q.drawn = std::move(*drawn);
    return q;
}

std::string right_hand_label(const std::string& left_hand_label) {
    static const std::string left = "-left-hand";
    if (left_hand_label.size() <= left.size() ||
        left_hand_label.compare(left_hand_label.size() - left.size(), left.size(), left) != 0)
        return "";
    return left_hand_label.substr(0, left_hand_label.size() - left.size()) + "-right-hand";
}

SampledSources sample_mirror_sources(const Corpus& corpus, int count, std::uint64_t seed) {
    std::set<std::string> labels;
    for (const auto& c : corpus.clips) labels.insert(c.content_label);
    std::vector<int> clips;
    for (int c = 0; c < static_cast<int>(corpus.clips.size()); ++c) {
        const std::string right = right_hand_label(corpus.clips[c].content_label);
        if (!right.empty() && labels.count(right)) clips.push_back(c);
    }
    SampledSources out;
    if (clips.empty()) return out;
    DeterministicRandom random(mix_seed(seed, 0x3144205ull));
    std::set<std::pair<int, long>> taken;
    std::size_t next = random.below(clips.size());
    for (int i = 0; i < count; ++i, ++next) {
        const int c = clips[next % clips.size()];
        const auto& clip = corpus.clips[c];
        for (long tries = 0;; ++tries) {
            if (tries > kMaxTriesPerSource)
                throw std::runtime_error(clip.name + " has too few drawable frames for the mirror queries");
            QuerySource s;
            s.clip = c;
            s.frame = static_cast<long>(random.below(clip.poses.size()));
            if (taken.count({s.clip, s.frame})) continue;
            if (!drawable(clip.poses[s.frame], clip.up, 0.0)) {
                ++out.rejected_frames;
                continue;
            }
            taken.insert({s.clip, s.frame});
            out.sources.push_back(s);
            break;
        }
    }
    return out;
}

DrawnQuery mirrored_drawing(const DrawnQuery& drawn) {
    DrawnQuery out;
    out.sketch = mirror_sketch(drawn.sketch);
    out.joints_json = sketch_to_json(out.sketch);  // reads back to exactly out.sketch
    return out;
}

}  // namespace posesketch::quality
