// posesketch-bench-quality: how well a drawn stick figure finds the frame it
// was drawn from. Queries are drawn from real frames (query_set.h), sent to
// sketch_search with the paper's ranking and with the shape ranking, and
// compared with an exact nearest-neighbour scan that needs no keys. Prints
// Markdown tables; with --doc, also writes them into that file between the
// markers <!-- quality-bench:begin --> and <!-- quality-bench:end -->.
//
//   posesketch-bench-quality --corpus DIR [--db FILE | --index JSON] [--queries N] [--seed S]
//       [--tolerances T1,T2,...] [--sweep-queries N] [--verify-recall N] [--mirror-queries N]
//       [--jobs N] [--doc FILE]
//
// --tolerances: tolerance_deg values also tried, on the first --sweep-queries
// queries of every level with jitter or turn. Beside the standard levels it
// runs the added ones (query_set.h: view tolerance, side view) and the mirror
// level (--mirror-queries queries); a level whose search option the search
// does not know yet is skipped, and the tables say so.
//
// Without --db the core search runs in process on the corpus held in memory,
// indexed with the settings --index gives (as posesketch-load --reindex takes
// them; default settings without it).
// Queries are spread over --jobs threads (each with its own connection), and
// every outcome is tallied in query order afterwards, so the tables are the
// same for any number of threads. Timings go to stderr only.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "cell_boundary.h"
#include "corpus.h"
#include "nearest_neighbour_scan.h"
#include "quality_scores.h"
#include "query/closest_frame.h"
#include "query_set.h"
#include "search_backend.h"
#include "sequence_levels.h"

namespace {

using namespace posesketch;
using namespace posesketch::quality;
using Clock = std::chrono::steady_clock;

constexpr int kDepth = 10;
constexpr long kRecallLimit = 100000;  // sketch_search's largest limit
constexpr std::uint64_t kDefaultSeed = 20240601;
constexpr int kDefaultQueries = 400;
// The shape ranking with repeats of one moment merged looks this deep for its
// ten distinct results.
constexpr long kDistinctPool = 50;
constexpr long kTogetherPool = 2000;
// Bones of a drawing within this of a cell boundary are counted as "near".
constexpr double kNearBoundaryDeg = 5.0;
const char* const kBeginMarker = "<!-- quality-bench:begin -->";
const char* const kEndMarker = "<!-- quality-bench:end -->";

// kShapeDistinct is an experiment run on top of sketch_search, not one of
// its modes: the shape ranking's first 50 results with repeats of the same
// moment (best frames within 0.25 s in one clip) passed over.
// kDefault is sketch_search without a rank: what a user gets.
// kTogether is another experiment: full and partial matches ranked together
// by the score over all drawn bones (the shape ranking's first kTogetherPool
// results, which reach into the partial levels whenever there are fewer full
// matches, sorted by score alone, repeats of a moment passed over).
enum Method { kPaper, kShape, kScan, kShapeDistinct, kDefault, kTogether, kMethodCount };
constexpr std::array<const char*, kMethodCount> kMethodNames = {"paper", "shape", "NN scan", "shape distinct",
                                                                "default", "together"};

// Seconds spent, for stderr.
enum Timer { kTimePaper, kTimeShape, kTimeScan, kTimeUnlimited, kTimeBoundary, kTimeSweep, kTimeExperiments, kTimerCount };

struct Args {
    std::string corpus;
    std::string db;
    std::string doc;
    std::string index_json;  // index settings for the in-process search
    int queries = kDefaultQueries;
    std::uint64_t seed = kDefaultSeed;
    std::vector<double> tolerances;
    int sweep_queries = 200;
    int verify_recall = 0;
    int mirror_queries = 100;
    int jobs = 2;
};

[[noreturn]] void usage(const std::string& problem) {
    std::cerr << "posesketch-bench-quality: " << problem
              << "\nusage: posesketch-bench-quality --corpus DIR [--db FILE | --index JSON] [--queries N] [--seed S]\n"
                 "       [--tolerances T1,T2,...] [--sweep-queries N] [--verify-recall N] [--mirror-queries N]\n"
                 "       [--jobs N] [--doc FILE]\n";
    std::exit(2);
}

Args parse_args(int argc, char** argv) {
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        const auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage(flag + " needs a value");
            return argv[++i];
        };
        try {
            if (flag == "--corpus") a.corpus = value();
            else if (flag == "--db") a.db = value();
            else if (flag == "--doc") a.doc = value();
            else if (flag == "--index") a.index_json = value();
            else if (flag == "--queries") a.queries = std::stoi(value());
            else if (flag == "--seed") a.seed = std::stoull(value());
            else if (flag == "--verify-recall") a.verify_recall = std::stoi(value());
            else if (flag == "--sweep-queries") a.sweep_queries = std::stoi(value());
            else if (flag == "--mirror-queries") a.mirror_queries = std::stoi(value());
            else if (flag == "--jobs") a.jobs = std::stoi(value());
            else if (flag == "--tolerances") {
                std::stringstream list(value());
                std::string item;
                while (std::getline(list, item, ',')) a.tolerances.push_back(std::stod(item));
            } else usage("unknown option " + flag);
        } catch (const std::logic_error&) {
            usage("bad value for " + flag);
        }
    }
    if (a.corpus.empty()) usage("--corpus is required");
    if (!a.db.empty() && !a.index_json.empty())
        usage("--index applies to the in-process search; a database has its own settings (posesketch-load --reindex)");
    if (a.queries < 1) usage("--queries must be at least 1");
    if (a.jobs < 1 || a.jobs > 64) usage("--jobs must lie in [1, 64]");
    return a;
}

// The options of one search: the rank (none: the default ranking), the
// limit, the tolerance (negative: the rank's default) and members to add
// ("\"view_deg\":90", comma-separated).
std::string options_json(std::optional<RankMode> rank, long limit, double tolerance_deg = -1.0,
                         const std::string& extra = "") {
    std::ostringstream o;
    o << "{";
    if (rank) o << "\"rank\":\"" << rank_mode_name(*rank) << "\",";
    o << "\"limit\":" << limit;
    if (tolerance_deg >= 0.0) o << ",\"tolerance_deg\":" << tolerance_deg;
    if (!extra.empty()) o << "," << extra;
    o << "}";
    return o.str();
}

std::string joined(const std::string& a, const std::string& b) {
    return a.empty() ? b : b.empty() ? a : a + "," + b;
}

// Whether the search knows the options in `extra`: false when it refuses
// them as unknown; any other failure is thrown on.
bool search_knows(SearchBackend& backend, const DrawnQuery& query, const std::string& extra) {
    try {
        backend.search(query, options_json(std::nullopt, 1, -1.0, extra));
        return true;
    } catch (const std::exception& e) {
        if (std::string(e.what()).find("unknown search option") != std::string::npos) return false;
        throw;
    }
}

// The frame with its bones turned about the up axis (its root vector kept):
// its projection on its own frontal plane is the body seen from the view the
// turn stands for (query_generator.h).
BoneFrame turned_frame(const BoneFrame& frame, UpAxis up, double turn_deg) {
    if (turn_deg == 0.0) return frame;
    BoneFrame out = frame;
    for (auto& b : out.bones) b = glm::vec3(turn_about_up(glm::dvec3(b), up, turn_deg));
    return out;
}

// Whether the frame's key of every drawn part is among that part's candidate
// keys: exactly when the frame lies inside a full-match result of an
// unlimited search (min_frames 1).
bool keys_reach_frame(const Query& q, const Corpus& corpus, const IndexConfig& config,
                      double tolerance_deg, const SketchView& view = {}) {
    const auto& keys = corpus.clips[q.target.clip].keys[q.target.frame];
    for (int p = 0; p < kPartCount; ++p) {
        const auto part = static_cast<Part>(p);
        if (!q.drawn.sketch.constrained(part)) continue;
        const auto candidates = candidate_keys(q.drawn.sketch, part, config, tolerance_deg, view);
        if (!std::binary_search(candidates.begin(), candidates.end(), keys[p])) return false;
    }
    return true;
}

// The drawn bones whose true cell is not among their candidate cells (the
// reason a frame's keys are missed), as a bit mask by Bone.
unsigned missed_bones(const Query& q, const Corpus& corpus, const IndexConfig& config, double tolerance_deg) {
    const auto& keys = corpus.clips[q.target.clip].keys[q.target.frame];
    unsigned mask = 0;
    for (int p = 0; p < kPartCount; ++p) {
        const auto bones = part_bones(static_cast<Part>(p));
        const KeyCells cells = unpack_key(keys[p]);
        for (int i = 0; i < 2; ++i) {
            const auto drawn = q.drawn.sketch.bone(bones[i]);
            if (!drawn) continue;
            const auto candidates = candidate_cells(*drawn, config.cells[p][i],
                                                    config.polar_cap_for(static_cast<Part>(p)), tolerance_deg);
            const std::array<int, 2> truth{cells[2 * i], cells[2 * i + 1]};
            if (std::find(candidates.begin(), candidates.end(), truth) == candidates.end())
                mask |= 1u << static_cast<int>(bones[i]);
        }
    }
    return mask;
}

// A bone seen at under half its length: it points within 60° of the line of sight.
constexpr double kForeshortenedFraction = 0.5;

int drawn_part_count(const Sketch& s) {
    int n = 0;
    for (int p = 0; p < kPartCount; ++p) n += s.constrained(static_cast<Part>(p)) ? 1 : 0;
    return n;
}

// view_turn_deg: the turn the drawing's view stands for (0 for a frontal drawing).
void fill_distances(std::vector<RankedResult>& results, const Sketch& sketch, const Corpus& corpus,
                    double view_turn_deg = 0.0) {
    for (auto& r : results) {
        const auto& clip = corpus.clips.at(r.clip);
        r.best_frame_distance_deg =
            shape_distance(sketch, turned_frame(clip.poses.at(r.best_frame).frame, clip.up, view_turn_deg), clip.up);
    }
}

// Per labelled clip: the fraction of frames of other clips carrying its label.
std::vector<double> label_chance(const Corpus& corpus) {
    std::map<std::string, long> frames_with;
    for (const auto& c : corpus.clips)
        if (!c.content_label.empty()) frames_with[c.content_label] += static_cast<long>(c.poses.size());
    std::vector<double> chance(corpus.clips.size(), 0.0);
    for (std::size_t i = 0; i < corpus.clips.size(); ++i) {
        const auto& c = corpus.clips[i];
        if (c.content_label.empty()) continue;
        const long own = static_cast<long>(c.poses.size());
        chance[i] = static_cast<double>(frames_with[c.content_label] - own) /
                    static_cast<double>(corpus.frame_count - own);
    }
    return chance;
}

// ---- one query --------------------------------------------------------------

struct SweepOutcome {
    bool reached = false;
    bool no_full = false;
    int paper_first = 0;
    int shape_first = 0;
};

struct QueryOutcome {
    std::array<int, kMethodCount> pose_first{};   // rank of the first pose hit, 0 for none
    std::array<int, kMethodCount> shape_first{};  // rank of the first shape hit
    std::array<double, kMethodCount> label_precision{};
    bool labelled = false;
    double label_chance = 0.0;
    bool no_result = false;
    bool partial_only = false;
    bool skipped = false;        // the source is not drawable at this level
    bool recall_known = false;   // key recall computed (standard levels)
    bool reached = false;  // key recall
    bool verified = false, verify_agrees = true;
    unsigned missed_bones = 0;        // key recall: bones whose cell was missed
    unsigned foreshortened_bones = 0;  // bones seen at under kForeshortenedFraction of their length
    double boundary_deg = 0.0;  // nearest drawn bone to a boundary
    int near_bones = 0;         // drawn bones within kNearBoundaryDeg of one
    std::vector<SweepOutcome> sweep;
};

struct Shared {
    const Args& args;
    const Corpus& corpus;
    const std::string& undistinct;  // what turns the shape ranking's merging of one moment and its lengths off
    const std::vector<std::string>& labels;
    const std::vector<double>& chance;
    const std::vector<long>& windows;  // per clip, frames that make 0.25 s
};

// standard: a standard level (key recall, boundaries, verification and the
// sweep are computed for those only). view_turn_deg: the turn the level's
// view stands for, for the shape distances.
QueryOutcome run_query(const Shared& s, SearchBackend& backend, const NearestNeighbourScan& scan, const Query& q,
                       const QueryLevel& level, double turn_deg, double view_turn_deg, bool standard, bool verify,
                       bool sweep, std::array<double, kTimerCount>& spent) {
    const auto timed = [&](Timer t, auto&& work) {
        const auto start = Clock::now();
        work();
        spent[t] += std::chrono::duration<double>(Clock::now() - start).count();
    };
    const Sketch& sketch = q.drawn.sketch;
    const IndexConfig& config = backend.index_config();
    // Key recall is the paper ranking's, at its default tolerance.
    const double recall_tolerance = default_tolerance_deg(RankMode::paper);
    const int parts = drawn_part_count(sketch);
    QueryOutcome o;

    const std::string& extra = level.search_options;
    const std::string shape_extra = joined(extra, s.undistinct);
    std::array<std::vector<RankedResult>, kMethodCount> results;
    timed(kTimePaper, [&] { results[kPaper] = backend.search(q.drawn, options_json(RankMode::paper, kDepth, -1, extra)); });
    timed(kTimeShape, [&] {
        results[kShape] = backend.search(q.drawn, options_json(RankMode::shape, kDepth, -1, shape_extra));
    });
    timed(kTimeScan, [&] { results[kScan] = scan.nearest(sketch, kDepth); });
    timed(kTimeShape, [&] {
        results[kShapeDistinct] = distinct_results(
            backend.search(q.drawn, options_json(RankMode::shape, kDistinctPool, -1, shape_extra)), s.windows, kDepth);
    });
    timed(kTimeShape, [&] { results[kDefault] = backend.search(q.drawn, options_json(std::nullopt, kDepth, -1, extra)); });
    timed(kTimeExperiments, [&] {
        auto every = backend.search(q.drawn, options_json(RankMode::shape, kTogetherPool, -1, shape_extra));
        std::stable_sort(every.begin(), every.end(),
                         [](const RankedResult& a, const RankedResult& b) { return a.score < b.score; });
        results[kTogether] = distinct_results(every, s.windows, kDepth);
    });
    for (int m : {kPaper, kShape, kShapeDistinct, kDefault, kTogether})
        fill_distances(results[m], sketch, s.corpus, view_turn_deg);

    o.no_result = results[kPaper].empty();
    o.partial_only = !o.no_result && results[kPaper].front().matched_parts < parts;
    // Key recall at the view the level's search is told.
    o.recall_known = true;
    o.reached = keys_reach_frame(q, s.corpus, config, recall_tolerance,
                                 SketchView{level.view_deg, level.view_tolerance_deg});
    if (standard && !o.reached) {
        o.missed_bones = missed_bones(q, s.corpus, config, recall_tolerance);
        const auto& clip = s.corpus.clips[q.target.clip];
        const BoneFrame& frame = clip.poses[q.target.frame].frame;
        const auto seen = frontal_projection(frame, clip.up, turn_deg);
        for (int b = 0; b < kBoneCount; ++b)
            if (glm::length(seen[b]) < kForeshortenedFraction * glm::length(glm::dvec3(frame.bones[b])))
                o.foreshortened_bones |= 1u << b;
    }
    o.labelled = !s.labels[q.target.clip].empty();
    o.label_chance = s.chance[q.target.clip];
    for (int m = 0; m < kMethodCount; ++m) {
        o.pose_first[m] = first_pose_hit(results[m], q.target, kDepth);
        o.shape_first[m] = first_shape_hit(results[m], kDepth);
        if (o.labelled) o.label_precision[m] = label_precision(results[m], q.target, s.labels, kDepth);
    }

    if (verify) {
        timed(kTimeUnlimited, [&] {
            const auto all = backend.search(q.drawn, options_json(RankMode::paper, kRecallLimit));
            bool inside = false;
            for (const auto& r : all)
                inside = inside || (r.matched_parts == parts && r.clip == q.target.clip &&
                                    r.start_frame <= q.target.frame && q.target.frame <= r.end_frame);
            o.verified = true;
            o.verify_agrees = inside == o.reached;
        });
    }

    if (standard) timed(kTimeBoundary, [&] {
        const auto distances = bone_boundary_distances_deg(sketch, config, 20.0);
        o.boundary_deg = *std::min_element(distances.begin(), distances.end());
        for (double d : distances) o.near_bones += d < kNearBoundaryDeg ? 1 : 0;
    });

    if (sweep) {
        timed(kTimeSweep, [&] {
            for (double t : s.args.tolerances) {
                // Both rankings searched afresh at t: their default tolerances differ.
                SweepOutcome w;
                w.reached = keys_reach_frame(q, s.corpus, config, t);
                const auto paper = backend.search(q.drawn, options_json(RankMode::paper, kDepth, t));
                const auto shape = backend.search(q.drawn, options_json(RankMode::shape, kDepth, t));
                w.no_full = paper.empty() || paper.front().matched_parts < parts;
                w.paper_first = first_pose_hit(paper, q.target, kDepth);
                w.shape_first = first_pose_hit(shape, q.target, kDepth);
                o.sweep.push_back(w);
            }
        });
    }
    return o;
}

// ---- tallies ----------------------------------------------------------------

struct GroupTally {
    long queries = 0;
    long recall_queries = 0, recall = 0;
    std::array<RankTally, kMethodCount> pose;

    void add(const QueryOutcome& o) {
        ++queries;
        recall_queries += o.recall_known ? 1 : 0;
        recall += o.reached ? 1 : 0;
        for (int m = 0; m < kMethodCount; ++m) pose[m].add(o.pose_first[m]);
    }
};

// Near-boundary bone counts are grouped 0–2, 3–4, 5 or more.
constexpr int kNearGroupCount = 3;
constexpr std::array<const char*, kNearGroupCount> kNearGroupNames = {"0–2", "3–4", "≥5"};
int near_group(int near_bones) { return near_bones <= 2 ? 0 : near_bones <= 4 ? 1 : 2; }

struct LevelTally {
    GroupTally all;
    std::array<RankTally, kMethodCount> shape;
    std::array<double, kMethodCount> label_precision_sum{};
    long labelled = 0;
    double label_chance_sum = 0.0;
    long no_result = 0;
    long partial_only = 0;
    long skipped = 0;  // sources not drawable at this level
    long verified = 0, disagreements = 0;
    std::array<long, kBoneCount> missed_by_bone{};
    long missed_bones = 0, missed_foreshortened = 0;
    std::array<GroupTally, kBoundaryBinCount> by_boundary;
    std::array<GroupTally, kNearGroupCount> by_near_bones;
    struct Sweep {
        long queries = 0, recall = 0, no_full = 0;
        RankTally paper, shape, scan;
    };
    std::vector<Sweep> sweep;

    void add(const QueryOutcome& o) {
        if (o.skipped) {
            ++skipped;
            return;
        }
        all.add(o);
        for (int m = 0; m < kMethodCount; ++m) {
            shape[m].add(o.shape_first[m]);
            if (o.labelled) label_precision_sum[m] += o.label_precision[m];
        }
        if (o.labelled) {
            ++labelled;
            label_chance_sum += o.label_chance;
        }
        no_result += o.no_result ? 1 : 0;
        partial_only += o.partial_only ? 1 : 0;
        for (int b = 0; b < kBoneCount; ++b) {
            if (!(o.missed_bones & (1u << b))) continue;
            ++missed_by_bone[b];
            ++missed_bones;
            missed_foreshortened += (o.foreshortened_bones & (1u << b)) ? 1 : 0;
        }
        if (o.verified) {
            ++verified;
            disagreements += o.verify_agrees ? 0 : 1;
        }
        by_boundary[static_cast<int>(boundary_bin(o.boundary_deg))].add(o);
        by_near_bones[near_group(o.near_bones)].add(o);
        if (sweep.size() < o.sweep.size()) sweep.resize(o.sweep.size());
        for (std::size_t i = 0; i < o.sweep.size(); ++i) {
            auto& w = sweep[i];
            ++w.queries;
            w.recall += o.sweep[i].reached ? 1 : 0;
            w.no_full += o.sweep[i].no_full ? 1 : 0;
            w.paper.add(o.sweep[i].paper_first);
            w.shape.add(o.sweep[i].shape_first);
            w.scan.add(o.pose_first[kScan]);
        }
    }
};

// ---- output -----------------------------------------------------------------

std::string pct(double fraction) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", 100.0 * fraction);
    return buf;
}
std::string num(double v, const char* format = "%.3f") {
    char buf[32];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}
std::string ratio(long part, long whole) { return whole ? pct(static_cast<double>(part) / whole) : "–"; }

std::string config_summary(const IndexConfig& config) {
    if (config == IndexConfig{}) return "default (90° cells for every bone, no minimum duration, no polar cap)";
    return "`" + config.to_json() + "`";
}

bool is_reference_level(const QueryLevel& l) {
    return l.jitter_deg == 10.0 && !l.normal_jitter && l.turn_deg == 0.0;
}

// Over the first `count` levels (the standard ones).
void group_table(std::ostringstream& o, const char* heading, const std::vector<QueryLevel>& levels,
                 std::size_t count, const std::vector<LevelTally>& tally, bool by_boundary) {
    o << "| level | " << heading << " | queries | key recall |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " hit@10 |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " MRR |";
    o << "\n|---|---|---|---|";
    for (int i = 0; i < 2 * kMethodCount; ++i) o << "---|";
    o << "\n";
    const int groups = by_boundary ? kBoundaryBinCount : kNearGroupCount;
    for (std::size_t l = 0; l < count; ++l) {
        for (int g = 0; g < groups; ++g) {
            const GroupTally& t = by_boundary ? tally[l].by_boundary[g] : tally[l].by_near_bones[g];
            o << "| " << levels[l].name << " | "
              << (by_boundary ? boundary_bin_name(static_cast<BoundaryBin>(g)) : kNearGroupNames[g]) << " | "
              << t.queries << " | " << ratio(t.recall, t.recall_queries) << " |";
            for (int m = 0; m < kMethodCount; ++m) o << " " << (t.queries ? pct(t.pose[m].hit_at(10)) : "–") << " |";
            for (int m = 0; m < kMethodCount; ++m)
                o << " " << (t.queries ? num(t.pose[m].mean_reciprocal_rank()) : "–") << " |";
            o << "\n";
        }
    }
}

// The mirror level's figures (query_set.h): drawings of frames of the
// "-left-hand" takes, each searched four ways.
enum MirrorSearch { kMirrorPlain, kMirrorOption, kMirrorDrawnMirrored, kMirrorScan, kMirrorSearchCount };
constexpr std::array<const char*, kMirrorSearchCount> kMirrorSearchNames = {
    "the drawing, default search", "the drawing, `\"mirror\": true`",
    "its mirror (mirrored by the benchmark), default search", "its mirror, NN scan"};

struct MirrorTally {
    long queries = 0;
    long clips = 0;  // left-hand takes the queries come from
    long rejected_frames = 0;
    bool option_known = false;
    std::array<double, kMirrorSearchCount> right_precision{}, left_precision{};
    std::array<RankTally, kMirrorSearchCount> source;  // pose hits of the source frame
    std::array<long, kMirrorSearchCount> mirrored{}, results{};
    double right_chance = 0.0, left_chance = 0.0;
};

// What the tables say about a level: not run, or its sources passed over.
struct LevelNote {
    std::string not_run;  // why, when the level was skipped
};

void mirror_table(std::ostringstream& o, const MirrorTally& m) {
    o << "\n### Mirror\n\n";
    if (m.queries == 0) {
        o << "No clip carries a \"…-left-hand\" label with a \"…-right-hand\" counterpart: not run.\n";
        return;
    }
    o << m.queries << " queries from frames of the " << m.clips
      << " takes whose content label ends in \"-left-hand\" (Bandai Namco; one frame of each take in turn, "
         "drawn facing the viewer with jitter up to 10°; "
      << m.rejected_frames
      << " frames passed over as undrawable). Right-hand P@10: of the first 10 results, the share from takes "
         "carrying the query's \"-right-hand\" counterpart label (wave-left-hand → wave-right-hand); left-hand "
         "P@10: from other takes carrying the query's own label; source hit@10: the source frame within ±0.25 s "
         "among the first 10; mirrored: the share of results found through the mirror.\n\n"
         "| search | right-hand P@10 | left-hand P@10 | source hit@10 | mirrored |\n|---|---|---|---|---|\n";
    for (int k = 0; k < kMirrorSearchCount; ++k) {
        o << "| " << kMirrorSearchNames[k] << " | ";
        if (k == kMirrorOption && !m.option_known) {
            o << "not run (the search has no option mirror) | – | – | – |\n";
            continue;
        }
        o << pct(m.right_precision[k] / m.queries) << " | " << pct(m.left_precision[k] / m.queries) << " | "
          << pct(m.source[k].hit_at(10)) << " | " << ratio(m.mirrored[k], m.results[k]) << " |\n";
    }
    o << "| label chance | " << pct(m.right_chance / m.queries) << " | " << pct(m.left_chance / m.queries)
      << " | – | – |\n\nLabel chance: the share of the corpus's frames (other clips) that carry the label.\n";
}

// Hit@10 of method m at a level over the queries that `on` did not pass over.
double hit10_on(const std::vector<QueryOutcome>& of, const std::vector<QueryOutcome>& on, int m) {
    RankTally t;
    for (std::size_t i = 0; i < of.size() && i < on.size(); ++i)
        if (!on[i].skipped && !of[i].skipped) t.add(of[i].pose_first[m]);
    return t.hit_at(10);
}

void view_goals(std::ostringstream& o, const std::vector<QueryLevel>& levels, std::size_t standard_count,
                const std::vector<LevelTally>& tally, const std::vector<LevelNote>& notes,
                const std::vector<std::vector<QueryOutcome>>& outcomes, std::size_t ref) {
    o << "\n### Goals for views and the default ranking\n\n";
    const double frontal = tally[ref].all.pose[kDefault].hit_at(10);
    for (std::size_t l = standard_count; l < levels.size(); ++l) {
        if (!notes[l].not_run.empty()) {
            o << "- " << levels[l].name << " within 5 points of " << levels[ref].name << ": not run ("
              << notes[l].not_run << ")\n";
            continue;
        }
        const double here = tally[l].all.pose[kDefault].hit_at(10);
        // A level that passed sources over is compared on the same sources.
        const double there = tally[l].skipped ? hit10_on(outcomes[ref], outcomes[l], kDefault) : frontal;
        o << "- " << levels[l].name << ": default hit@10 " << pct(here) << " vs " << pct(there) << " at "
          << levels[ref].name << (tally[l].skipped ? " on the same sources" : "") << " ("
          << num(100.0 * (here - there), "%+.1f") << " points), within 5 points: "
          << (here >= there - 0.05 ? "met" : "missed") << "\n";
    }
    o << "- the default ranking at or above the NN scan (hit@10):";
    for (std::size_t l = 0; l < levels.size(); ++l) {
        if (!notes[l].not_run.empty()) continue;
        const auto& p = tally[l].all.pose;
        o << (l ? "; " : " ") << levels[l].name << " " << pct(p[kDefault].hit_at(10)) << " vs "
          << pct(p[kScan].hit_at(10)) << (p[kDefault].hit_at(10) >= p[kScan].hit_at(10) ? " (met)" : " (missed)");
    }
    o << "\n- the default ranking against its reference, the shape ranking with repeats of one moment passed "
         "over (shape distinct, hit@10):";
    for (std::size_t l = 0; l < levels.size(); ++l) {
        if (!notes[l].not_run.empty()) continue;
        const auto& p = tally[l].all.pose;
        o << (l ? "; " : " ") << levels[l].name << " " << pct(p[kDefault].hit_at(10)) << " vs "
          << pct(p[kShapeDistinct].hit_at(10));
    }
    o << "\n";
}

std::string render(const Args& args, const Corpus& corpus, const IndexConfig& config,
                   const std::vector<QueryLevel>& levels, std::size_t standard_count,
                   const std::vector<LevelTally>& tally, const std::vector<LevelNote>& notes,
                   const std::vector<std::vector<QueryOutcome>>& outcomes, const MirrorTally& mirror,
                   const SampledSources& sampled, const std::string& undistinct) {
    const std::string undistinct_note =
        undistinct.empty() ? " (this search does not merge repeats of one moment, so shape and default are the same)"
                           : " with `" + undistinct + "` (repeats of one moment kept, the angles alone)";
    std::ostringstream o;
    o << "Corpus: " << corpus.clips.size() << " clips, " << corpus.frame_count << " frames in "
      << corpus.folders.size() << " folders";
    if (corpus.skipped_clips) o << " (" << corpus.skipped_clips << " clips not indexable, left out)";
    o << ". Search: "
      << (args.db.empty() ? "the core search in process" : "`sketch_search` on a database built by `posesketch-load`")
      << ", index settings " << config_summary(config) << ", options `{\"rank\": ..., \"limit\": 10}` (each "
      << "ranking's default tolerance_deg: " << default_tolerance_deg(RankMode::shape) << " for the shape ranking, "
      << default_tolerance_deg(RankMode::paper) << " for the paper's; key recall at "
      << default_tolerance_deg(RankMode::paper) << "). " << sampled.sources.size()
      << " queries per level, drawn from the same source frames at every level (stratified by folder), seed "
      << args.seed << "; " << sampled.rejected_frames
      << " sampled frames were passed over because a bone pointed within 5.7° of the line of sight.\n\n";

    o << "### Pose retrieval (hit = a result of the source clip within ±0.25 s of the source frame)\n\n";
    o << "| level | key recall |";
    for (int m = 0; m < kMethodCount; ++m)
        o << " " << kMethodNames[m] << " hit@1 | " << kMethodNames[m] << " hit@5 | " << kMethodNames[m]
          << " hit@10 | " << kMethodNames[m] << " MRR |";
    o << "\n|---|---|";
    for (int m = 0; m < kMethodCount; ++m) o << "---|---|---|---|";
    o << "\n";
    for (std::size_t l = 0; l < levels.size(); ++l) {
        if (!notes[l].not_run.empty()) continue;
        const auto& t = tally[l].all;
        o << "| " << levels[l].name << " | " << ratio(t.recall, t.recall_queries) << " |";
        for (int m = 0; m < kMethodCount; ++m) {
            const auto& r = t.pose[m];
            o << " " << pct(r.hit_at(1)) << " | " << pct(r.hit_at(5)) << " | " << pct(r.hit_at(10)) << " | "
              << num(r.mean_reciprocal_rank()) << " |";
        }
        o << "\n";
    }
    o << "\nPercentages of queries; MRR over the first 10 results (0 without a hit there). Key recall: the "
         "source frame lies inside a full-match result of an unlimited search (every drawn part's key is "
         "among its candidates, at the view the level's search is told). default: `sketch_search` without a rank; shape: `\"rank\": "
         "\"shape\"`" << (undistinct_note.empty() ? "" : undistinct_note) << ".";
    for (std::size_t l = standard_count; l < levels.size(); ++l) {
        if (!notes[l].not_run.empty()) o << " Not run: " << levels[l].name << " (" << notes[l].not_run << ").";
        else if (tally[l].skipped)
            o << " " << levels[l].name << ": " << tally[l].all.queries << " queries; " << tally[l].skipped
              << " sources were passed over there, a bone pointing within 5.7° of its line of sight.";
    }
    o << "\n\n";

    o << "### Shape hits, label precision, empty and partial answers\n\n";
    o << "| level |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " shape-hit@1 |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " shape-hit@10 |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " label P@10 |";
    o << " label chance | labelled queries | no result | partial only |\n|---|";
    for (int i = 0; i < 3 * kMethodCount + 4; ++i) o << "---|";
    o << "\n";
    for (std::size_t l = 0; l < levels.size(); ++l) {
        if (!notes[l].not_run.empty()) continue;
        const auto& t = tally[l];
        o << "| " << levels[l].name << " |";
        for (int m = 0; m < kMethodCount; ++m) o << " " << pct(t.shape[m].hit_at(1)) << " |";
        for (int m = 0; m < kMethodCount; ++m) o << " " << pct(t.shape[m].hit_at(10)) << " |";
        for (int m = 0; m < kMethodCount; ++m)
            o << " " << (t.labelled ? pct(t.label_precision_sum[m] / t.labelled) : "–") << " |";
        o << " " << (t.labelled ? pct(t.label_chance_sum / t.labelled) : "–") << " | " << t.labelled << " | "
          << t.no_result << " | " << t.partial_only << " |\n";
    }
    o << "\nShape hit: the result's best frame lies within " << kShapeHitDeg
      << "° of the drawing (mean 2D angle over the drawn bones). Label P@10: of the first 10 results, the "
         "share that comes from another clip carrying the query clip's content label (Bandai Namco queries "
         "only; missing results count as misses); label chance: the share of the frames of other clips that "
         "carry it. No result: the search returned nothing; partial only: no result matches every drawn part "
         "(counts of queries).\n\n";

    o << "### By distance of the drawing to a cell boundary\n\n"
         "Distance: the smallest angle, over the drawn bones, that the drawn direction can turn before its "
         "candidate cells (at zero tolerance) change; with 90° cells, the angle to the nearest axis of the "
         "drawing.\n\n";
    group_table(o, "distance", levels, standard_count, tally, true);
    o << "\nThe same queries by how many of their ten drawn bones lie within " << kNearBoundaryDeg
      << "° of a boundary:\n\n";
    group_table(o, "bones near", levels, standard_count, tally, false);

    if (!args.tolerances.empty()) {
        o << "\n### tolerance_deg\n\nThe first " << std::min<long>(args.sweep_queries, static_cast<long>(sampled.sources.size()))
          << " queries of each level with jitter or turn, searched again with other tolerances (no full match: "
             "queries whose best result matches only some parts, or none; NN scan: the same queries, for "
             "reference).\n\n"
          << "| level | tolerance_deg | key recall | no full match | paper hit@1 | paper hit@10 | paper MRR | shape hit@1 | "
             "shape hit@10 | shape MRR | NN scan hit@10 |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (std::size_t l = 0; l < standard_count; ++l) {
            const auto& t = tally[l];
            for (std::size_t i = 0; i < t.sweep.size(); ++i) {
                const auto& w = t.sweep[i];
                o << "| " << levels[l].name << " | " << num(args.tolerances[i], "%g") << " | "
                  << ratio(w.recall, w.queries) << " | " << w.no_full << " | " << pct(w.paper.hit_at(1)) << " | "
                  << pct(w.paper.hit_at(10)) << " | " << num(w.paper.mean_reciprocal_rank()) << " | "
                  << pct(w.shape.hit_at(1)) << " | " << pct(w.shape.hit_at(10)) << " | "
                  << num(w.shape.mean_reciprocal_rank()) << " | " << pct(w.scan.hit_at(10)) << " |\n";
            }
        }
    }

    o << "\n### Why keys are missed\n\nPer level, the drawn bones whose true cell was not among their "
         "candidate cells (tolerance_deg " << SearchOptions{}.tolerance_deg << "), counted over the queries whose source "
         "frame the keys miss; foreshortened: of those bones, the ones the viewer sees at under half their length "
         "(pointing within 60° of the line of sight).\n\n| level | queries missed |";
    for (int b = 0; b < kBoneCount; ++b) o << " " << bone_name(static_cast<Bone>(b)) << " |";
    o << " bones missed | foreshortened |\n|---|---|";
    for (int b = 0; b < kBoneCount + 2; ++b) o << "---|";
    o << "\n";
    for (std::size_t l = 0; l < standard_count; ++l) {
        const auto& t = tally[l];
        o << "| " << levels[l].name << " | " << t.all.queries - t.all.recall << " |";
        for (int b = 0; b < kBoneCount; ++b) o << " " << t.missed_by_bone[b] << " |";
        o << " " << t.missed_bones << " | " << t.missed_foreshortened << " |\n";
    }

    mirror_table(o, mirror);

    const auto ref = std::find_if(levels.begin(), levels.end(), is_reference_level);

    if (ref != levels.end()) {
        const auto& t = tally[ref - levels.begin()].all;
        const double paper = t.pose[kPaper].hit_at(10), shape = t.pose[kShape].hit_at(10),
                     scan = t.pose[kScan].hit_at(10);
        const double recall = t.queries ? static_cast<double>(t.recall) / t.queries : 0.0;
        o << "\n### Goals at " << ref->name << "\n\n"
          << "- shape hit@10 ≥ 2 × paper hit@10: " << pct(shape) << " vs 2 × " << pct(paper) << " = " << pct(2 * paper)
          << ": " << (shape >= 2 * paper ? "met" : "missed") << "\n"
          << "- shape hit@10 within 10 points of the NN scan: " << pct(shape) << " vs " << pct(scan) << " ("
          << num(100.0 * (shape - scan), "%+.1f") << " points): " << (shape >= scan - 0.10 ? "met" : "missed") << "\n"
          << "- key recall ≥ 99%: " << pct(recall) << "%: " << (recall >= 0.99 ? "met" : "missed") << "\n";
        view_goals(o, levels, standard_count, tally, notes, outcomes, static_cast<std::size_t>(ref - levels.begin()));
    }

    long verified = 0, disagreements = 0;
    for (const auto& t : tally) {
        verified += t.verified;
        disagreements += t.disagreements;
    }
    if (verified)
        o << "\nKey recall, computed from the candidate keys, was checked against unlimited searches (limit "
          << kRecallLimit << ") for the first " << args.verify_recall << " queries of each level: " << disagreements
          << " of " << verified << " disagreed.\n";
    return o.str();
}

// The share of the corpus's frames, in clips other than `own`, that carry `label`.
double frames_share(const Corpus& corpus, const std::vector<std::string>& labels, int own, const std::string& label) {
    long with = 0;
    for (std::size_t c = 0; c < corpus.clips.size(); ++c)
        if (static_cast<int>(c) != own && labels[c] == label) with += static_cast<long>(corpus.clips[c].poses.size());
    const long others = corpus.frame_count - static_cast<long>(corpus.clips[own].poses.size());
    return others > 0 ? static_cast<double>(with) / others : 0.0;
}

// The mirror level: frames of the "-left-hand" takes drawn facing the viewer
// (jitter up to 10°, their own random streams after every level's), searched
// as drawn, as drawn with "mirror": true, and mirrored by the benchmark.
MirrorTally run_mirror_level(const Corpus& corpus, SearchBackend& backend, const NearestNeighbourScan& scan,
                             const std::vector<std::string>& labels, const Args& args, int level_index) {
    MirrorTally m;
    if (args.mirror_queries < 1) return m;
    const SampledSources sampled = sample_mirror_sources(corpus, args.mirror_queries, args.seed);
    if (sampled.sources.empty()) return m;
    m.rejected_frames = sampled.rejected_frames;
    std::set<int> clips;
    const QueryLevel level{"mirror, jitter 10°", 10.0, false, 0.0};
    for (int i = 0; i < static_cast<int>(sampled.sources.size()); ++i) {
        const QuerySource& source = sampled.sources[i];
        clips.insert(source.clip);
        const Query q = make_query(corpus, source, i, level, level_index, args.seed);
        if (i == 0) m.option_known = search_knows(backend, q.drawn, "\"mirror\":true");
        const DrawnQuery mirrored = mirrored_drawing(q.drawn);
        std::array<std::vector<RankedResult>, kMirrorSearchCount> results;
        results[kMirrorPlain] = backend.search(q.drawn, options_json(std::nullopt, kDepth));
        if (m.option_known) results[kMirrorOption] = backend.search(q.drawn, options_json(std::nullopt, kDepth, -1, "\"mirror\":true"));
        results[kMirrorDrawnMirrored] = backend.search(mirrored, options_json(std::nullopt, kDepth));
        results[kMirrorScan] = scan.nearest(mirrored.sketch, kDepth);
        const std::string& left = labels[source.clip];
        const std::string right = right_hand_label(left);
        ++m.queries;
        m.right_chance += frames_share(corpus, labels, source.clip, right);
        m.left_chance += frames_share(corpus, labels, source.clip, left);
        for (int k = 0; k < kMirrorSearchCount; ++k) {
            m.right_precision[k] += label_precision(results[k], source.clip, right, labels, kDepth);
            m.left_precision[k] += label_precision(results[k], source.clip, left, labels, kDepth);
            m.source[k].add(first_pose_hit(results[k], q.target, kDepth));
            for (std::size_t r = 0; r < results[k].size() && r < static_cast<std::size_t>(kDepth); ++r) {
                ++m.results[k];
                m.mirrored[k] += results[k][r].mirrored ? 1 : 0;
            }
        }
    }
    m.clips = static_cast<long>(clips.size());
    return m;
}

void write_doc(const std::string& path, const std::string& tables) {
    std::string text;
    {
        std::ifstream in(path);
        if (in) {
            std::stringstream s;
            s << in.rdbuf();
            text = s.str();
        }
    }
    const std::string block = std::string(kBeginMarker) + "\n" + tables + kEndMarker;
    const auto begin = text.find(kBeginMarker);
    const auto end = text.find(kEndMarker);
    if (begin != std::string::npos && end != std::string::npos && end > begin)
        text.replace(begin, end + std::string(kEndMarker).size() - begin, block);
    else
        text += (text.empty() ? "" : "\n") + block + "\n";
    std::ofstream out(path);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + path);
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int run(const Args& args) {
    const auto started = Clock::now();
    const IndexConfig config = !args.db.empty()           ? read_index_config(args.db)
                               : args.index_json.empty() ? IndexConfig{}
                                                         : apply_index_config_json(IndexConfig{}, args.index_json);
    const Corpus corpus = load_corpus(args.corpus, config);
    std::cerr << "corpus: " << corpus.clips.size() << " clips, " << corpus.frame_count << " frames, "
              << num(seconds_since(started), "%.1f") << " s\n";
    const NearestNeighbourScan scan(corpus);
    const auto labels = content_labels(corpus);
    const auto chance = label_chance(corpus);
    std::vector<long> windows;
    for (const auto& c : corpus.clips) windows.push_back(hit_window_frames(c.frame_time));

    std::vector<std::unique_ptr<SearchBackend>> backends;
    for (int j = 0; j < args.jobs; ++j)
        backends.push_back(args.db.empty() ? make_core_backend(corpus, config) : make_sql_backend(corpus, args.db));

    const auto standard = standard_levels();
    auto levels = standard;
    for (auto& l : added_levels()) levels.push_back(std::move(l));
    const SampledSources sampled = sample_sources(corpus, args.queries, args.seed, standard);
    const int n = static_cast<int>(sampled.sources.size());

    // Options the search may not have yet: a level that needs one it lacks is
    // skipped, and "shape" stays the ranking without merged repeats.
    const Query probe = make_query(corpus, sampled.sources.at(0), 0, standard[0], 0, args.seed);
    // The plain shape ranking: repeats of a moment kept, and lengths not weighed where the search has those.
    std::string undistinct = search_knows(*backends[0], probe.drawn, "\"distinct_s\":0") ? "\"distinct_s\":0" : "";
    if (search_knows(*backends[0], probe.drawn, "\"length_weight_deg\":0"))
        undistinct = joined(undistinct, "\"length_weight_deg\":0");
    std::vector<LevelNote> notes(levels.size());
    for (std::size_t l = standard.size(); l < levels.size(); ++l)
        if (!levels[l].needs_option.empty() && !search_knows(*backends[0], probe.drawn, levels[l].search_options)) {
            notes[l].not_run = "the search has no option " + levels[l].needs_option + " yet";
            std::cerr << levels[l].name << ": skipped, " << notes[l].not_run << "\n";
        }
    const Shared shared{args, corpus, undistinct, labels, chance, windows};
    std::map<double, std::unique_ptr<NearestNeighbourScan>> turned_scans;  // for the fixed views

    std::vector<LevelTally> tally(levels.size());
    std::vector<std::vector<QueryOutcome>> outcomes(levels.size());
    std::array<double, kTimerCount> spent{};

    for (std::size_t l = 0; l < levels.size(); ++l) {
        if (!notes[l].not_run.empty()) continue;
        const auto level_started = Clock::now();
        const QueryLevel& level = levels[l];
        const bool is_standard = l < standard.size();
        // A level that searches another's drawings draws them from that level's streams.
        const int drawn_as = level.drawings_of >= 0 ? level.drawings_of : static_cast<int>(l);
        const double view_turn = level.fixed_turn ? level.turn_deg : 0.0;
        const NearestNeighbourScan* level_scan = &scan;
        if (view_turn != 0.0) {
            auto& turned = turned_scans[view_turn];
            if (!turned) turned = std::make_unique<NearestNeighbourScan>(corpus, view_turn);
            level_scan = turned.get();
        }
        outcomes[l].resize(n);
        std::vector<std::array<double, kTimerCount>> job_spent(args.jobs);
        std::vector<std::string> errors(args.jobs);
        std::vector<std::thread> workers;
        for (int j = 0; j < args.jobs; ++j) {
            workers.emplace_back([&, j] {
                try {
                    for (int i = j; i < n; i += args.jobs) {
                        const QuerySource& source = sampled.sources[i];
                        const double turn = query_turn_deg(source, levels[drawn_as]);
                        const auto& clip = corpus.clips[source.clip];
                        if (!drawable(clip.poses[source.frame], clip.up, turn)) {
                            outcomes[l][i].skipped = true;
                            continue;
                        }
                        const Query q = make_query(corpus, source, i, levels[drawn_as], drawn_as, args.seed);
                        const bool sweep = is_standard && i < args.sweep_queries && !args.tolerances.empty() &&
                                           (level.jitter_deg > 0.0 || level.turn_deg > 0.0);
                        outcomes[l][i] = run_query(shared, *backends[j], *level_scan, q, level, turn, view_turn,
                                                   is_standard, is_standard && i < args.verify_recall, sweep,
                                                   job_spent[j]);
                    }
                } catch (const std::exception& e) {
                    errors[j] = e.what();
                }
            });
        }
        for (auto& w : workers) w.join();
        for (const auto& e : errors)
            if (!e.empty()) throw std::runtime_error(e);
        for (const auto& o : outcomes[l]) tally[l].add(o);
        for (const auto& js : job_spent)
            for (int t = 0; t < kTimerCount; ++t) spent[t] += js[t];
        std::cerr << level.name << ": " << num(seconds_since(level_started), "%.1f") << " s\n";
    }

    const auto mirror_started = Clock::now();
    const MirrorTally mirror =
        run_mirror_level(corpus, *backends[0], scan, labels, args, static_cast<int>(levels.size()));
    std::cerr << "mirror: " << num(seconds_since(mirror_started), "%.1f") << " s\n";

    const std::string tables = render(args, corpus, config, levels, standard.size(), tally, notes, outcomes, mirror,
                                      sampled, undistinct);
    const auto sequences_started = Clock::now();
    const std::string with_sequences =
        tables + sequence_levels_section(corpus, *backends[0], sampled.sources, n, args.seed);
    std::cerr << "sequences: " << num(seconds_since(sequences_started), "%.1f") << " s\n";
    std::cout << with_sequences;
    if (!args.doc.empty()) write_doc(args.doc, with_sequences);
    std::cerr << "thread-seconds: paper " << num(spent[kTimePaper], "%.1f") << ", shape "
              << num(spent[kTimeShape], "%.1f") << ", scan " << num(spent[kTimeScan], "%.1f") << ", unlimited "
              << num(spent[kTimeUnlimited], "%.1f") << ", boundary " << num(spent[kTimeBoundary], "%.1f")
              << ", sweep " << num(spent[kTimeSweep], "%.1f") << ", experiments " << num(spent[kTimeExperiments], "%.1f") << "\n";
    std::cerr << "total: " << num(seconds_since(started), "%.1f") << " s\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const Args args = parse_args(argc, argv);
    try {
        return run(args);
    } catch (const std::exception& e) {
        std::cerr << "posesketch-bench-quality: " << e.what() << "\n";
        return 1;
    }
}
