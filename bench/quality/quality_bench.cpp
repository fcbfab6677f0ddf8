// posesketch-bench-quality: how well a drawn stick figure finds the frame it
// was drawn from. Queries are drawn from real frames (query_set.h), sent to
// sketch_search with the paper's ranking and with the shape ranking, and
// compared with an exact nearest-neighbour scan that needs no keys. Prints
// Markdown tables; with --doc, also writes them into that file between the
// markers <!-- quality-bench:begin --> and <!-- quality-bench:end -->.
//
//   posesketch-bench-quality --corpus DIR [--db FILE | --index JSON] [--queries N] [--seed S]
//       [--tolerances T1,T2,...] [--sweep-queries N] [--verify-recall N] [--jobs N]
//       [--doc FILE]
//
// --tolerances: tolerance_deg values also tried, on the first --sweep-queries
// queries of every level with jitter or turn.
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
// Bones of a drawing within this of a cell boundary are counted as "near".
constexpr double kNearBoundaryDeg = 5.0;
const char* const kBeginMarker = "<!-- quality-bench:begin -->";
const char* const kEndMarker = "<!-- quality-bench:end -->";

// kShapeDistinct is an experiment run on top of sketch_search, not one of
// its modes: the shape ranking's first 50 results with repeats of the same
// moment (best frames within 0.25 s in one clip) passed over.
enum Method { kPaper, kShape, kScan, kShapeDistinct, kMethodCount };
constexpr std::array<const char*, kMethodCount> kMethodNames = {"paper", "shape", "NN scan", "shape distinct"};

// Seconds spent, for stderr.
enum Timer { kTimePaper, kTimeShape, kTimeScan, kTimeUnlimited, kTimeBoundary, kTimeSweep, kTimerCount };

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
    int jobs = 2;
};

[[noreturn]] void usage(const std::string& problem) {
    std::cerr << "posesketch-bench-quality: " << problem
              << "\nusage: posesketch-bench-quality --corpus DIR [--db FILE | --index JSON] [--queries N] [--seed S]\n"
                 "       [--tolerances T1,T2,...] [--sweep-queries N] [--verify-recall N] [--jobs N]\n"
                 "       [--doc FILE]\n";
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

std::string options_json(RankMode rank, long limit, double tolerance_deg = -1.0) {
    std::ostringstream o;
    o << "{\"rank\":\"" << rank_mode_name(rank) << "\",\"limit\":" << limit;
    if (tolerance_deg >= 0.0) o << ",\"tolerance_deg\":" << tolerance_deg;
    o << "}";
    return o.str();
}

// Whether the frame's key of every drawn part is among that part's candidate
// keys: exactly when the frame lies inside a full-match result of an
// unlimited search (min_frames 1).
bool keys_reach_frame(const Query& q, const Corpus& corpus, const IndexConfig& config,
                      double tolerance_deg) {
    const auto& keys = corpus.clips[q.target.clip].keys[q.target.frame];
    for (int p = 0; p < kPartCount; ++p) {
        const auto part = static_cast<Part>(p);
        if (!q.drawn.sketch.constrained(part)) continue;
        const auto candidates = candidate_keys(q.drawn.sketch, part, config, tolerance_deg);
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

void fill_distances(std::vector<RankedResult>& results, const Sketch& sketch, const Corpus& corpus) {
    for (auto& r : results) {
        const auto& clip = corpus.clips.at(r.clip);
        r.best_frame_distance_deg = shape_distance(sketch, clip.poses.at(r.best_frame).frame, clip.up);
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
    const NearestNeighbourScan& scan;
    const std::vector<std::string>& labels;
    const std::vector<double>& chance;
    const std::vector<long>& windows;  // per clip, frames that make 0.25 s
};

QueryOutcome run_query(const Shared& s, SearchBackend& backend, const Query& q, double turn_deg, bool verify,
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

    std::array<std::vector<RankedResult>, kMethodCount> results;
    timed(kTimePaper, [&] { results[kPaper] = backend.search(q.drawn, options_json(RankMode::paper, kDepth)); });
    timed(kTimeShape, [&] { results[kShape] = backend.search(q.drawn, options_json(RankMode::shape, kDepth)); });
    timed(kTimeScan, [&] { results[kScan] = s.scan.nearest(sketch, kDepth); });
    timed(kTimeShape, [&] {
        results[kShapeDistinct] = distinct_results(
            backend.search(q.drawn, options_json(RankMode::shape, kDistinctPool)), s.windows, kDepth);
    });
    fill_distances(results[kPaper], sketch, s.corpus);
    fill_distances(results[kShape], sketch, s.corpus);
    fill_distances(results[kShapeDistinct], sketch, s.corpus);

    o.no_result = results[kPaper].empty();
    o.partial_only = !o.no_result && results[kPaper].front().matched_parts < parts;
    o.reached = keys_reach_frame(q, s.corpus, config, recall_tolerance);
    if (!o.reached) {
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

    timed(kTimeBoundary, [&] {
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
    long recall = 0;
    std::array<RankTally, kMethodCount> pose;

    void add(const QueryOutcome& o) {
        ++queries;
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

void group_table(std::ostringstream& o, const char* heading, const std::vector<QueryLevel>& levels,
                 const std::vector<LevelTally>& tally, bool by_boundary) {
    o << "| level | " << heading << " | queries | key recall |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " hit@10 |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " MRR |";
    o << "\n|---|---|---|---|";
    for (int i = 0; i < 2 * kMethodCount; ++i) o << "---|";
    o << "\n";
    const int groups = by_boundary ? kBoundaryBinCount : kNearGroupCount;
    for (std::size_t l = 0; l < levels.size(); ++l) {
        for (int g = 0; g < groups; ++g) {
            const GroupTally& t = by_boundary ? tally[l].by_boundary[g] : tally[l].by_near_bones[g];
            o << "| " << levels[l].name << " | "
              << (by_boundary ? boundary_bin_name(static_cast<BoundaryBin>(g)) : kNearGroupNames[g]) << " | "
              << t.queries << " | " << ratio(t.recall, t.queries) << " |";
            for (int m = 0; m < kMethodCount; ++m) o << " " << (t.queries ? pct(t.pose[m].hit_at(10)) : "–") << " |";
            for (int m = 0; m < kMethodCount; ++m)
                o << " " << (t.queries ? num(t.pose[m].mean_reciprocal_rank()) : "–") << " |";
            o << "\n";
        }
    }
}

std::string render(const Args& args, const Corpus& corpus, const IndexConfig& config,
                   const std::vector<QueryLevel>& levels, const std::vector<LevelTally>& tally,
                   const SampledSources& sampled) {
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
        const auto& t = tally[l].all;
        o << "| " << levels[l].name << " | " << ratio(t.recall, t.queries) << " |";
        for (int m = 0; m < kMethodCount; ++m) {
            const auto& r = t.pose[m];
            o << " " << pct(r.hit_at(1)) << " | " << pct(r.hit_at(5)) << " | " << pct(r.hit_at(10)) << " | "
              << num(r.mean_reciprocal_rank()) << " |";
        }
        o << "\n";
    }
    o << "\nPercentages of queries; MRR over the first 10 results (0 without a hit there). Key recall: the "
         "source frame lies inside a full-match result of an unlimited search (every drawn part's key is "
         "among its candidates).\n\n";

    o << "### Shape hits, label precision, empty and partial answers\n\n";
    o << "| level |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " shape-hit@1 |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " shape-hit@10 |";
    for (int m = 0; m < kMethodCount; ++m) o << " " << kMethodNames[m] << " label P@10 |";
    o << " label chance | labelled queries | no result | partial only |\n|---|";
    for (int i = 0; i < 3 * kMethodCount + 4; ++i) o << "---|";
    o << "\n";
    for (std::size_t l = 0; l < levels.size(); ++l) {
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
    group_table(o, "distance", levels, tally, true);
    o << "\nThe same queries by how many of their ten drawn bones lie within " << kNearBoundaryDeg
      << "° of a boundary:\n\n";
    group_table(o, "bones near", levels, tally, false);

    if (!args.tolerances.empty()) {
        o << "\n### tolerance_deg\n\nThe first " << std::min<long>(args.sweep_queries, static_cast<long>(sampled.sources.size()))
          << " queries of each level with jitter or turn, searched again with other tolerances (no full match: "
             "queries whose best result matches only some parts, or none; NN scan: the same queries, for "
             "reference).\n\n"
          << "| level | tolerance_deg | key recall | no full match | paper hit@1 | paper hit@10 | paper MRR | shape hit@1 | "
             "shape hit@10 | shape MRR | NN scan hit@10 |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (std::size_t l = 0; l < levels.size(); ++l) {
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
    for (std::size_t l = 0; l < levels.size(); ++l) {
        const auto& t = tally[l];
        o << "| " << levels[l].name << " | " << t.all.queries - t.all.recall << " |";
        for (int b = 0; b < kBoneCount; ++b) o << " " << t.missed_by_bone[b] << " |";
        o << " " << t.missed_bones << " | " << t.missed_foreshortened << " |\n";
    }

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
    const Shared shared{args, corpus, scan, labels, chance, windows};

    std::vector<std::unique_ptr<SearchBackend>> backends;
    for (int j = 0; j < args.jobs; ++j)
        backends.push_back(args.db.empty() ? make_core_backend(corpus, config) : make_sql_backend(corpus, args.db));

    const auto levels = standard_levels();
    const SampledSources sampled = sample_sources(corpus, args.queries, args.seed, levels);
    const int n = static_cast<int>(sampled.sources.size());
    std::vector<LevelTally> tally(levels.size());
    std::array<double, kTimerCount> spent{};

    for (std::size_t l = 0; l < levels.size(); ++l) {
        const auto level_started = Clock::now();
        std::vector<QueryOutcome> outcomes(n);
        std::vector<std::array<double, kTimerCount>> job_spent(args.jobs);
        std::vector<std::string> errors(args.jobs);
        std::vector<std::thread> workers;
        for (int j = 0; j < args.jobs; ++j) {
            workers.emplace_back([&, j] {
                try {
                    for (int i = j; i < n; i += args.jobs) {
                        const Query q = make_query(corpus, sampled.sources[i], i, levels[l], static_cast<int>(l), args.seed);
                        const bool sweep = i < args.sweep_queries && !args.tolerances.empty() &&
                                           (levels[l].jitter_deg > 0.0 || levels[l].turn_deg > 0.0);
                        outcomes[i] = run_query(shared, *backends[j], q, sampled.sources[i].turn_sign * levels[l].turn_deg,
                                                i < args.verify_recall, sweep, job_spent[j]);
                    }
                } catch (const std::exception& e) {
                    errors[j] = e.what();
                }
            });
        }
        for (auto& w : workers) w.join();
        for (const auto& e : errors)
            if (!e.empty()) throw std::runtime_error(e);
        for (const auto& o : outcomes) tally[l].add(o);
        for (const auto& js : job_spent)
            for (int t = 0; t < kTimerCount; ++t) spent[t] += js[t];
        std::cerr << levels[l].name << ": " << num(seconds_since(level_started), "%.1f") << " s\n";
    }

    const auto sequences_started = Clock::now();
    const std::string tables = render(args, corpus, config, levels, tally, sampled) +
                               sequence_levels_section(corpus, *backends[0], sampled.sources, n, args.seed);
    std::cerr << "sequences: " << num(seconds_since(sequences_started), "%.1f") << " s\n";
    std::cout << tables;
    if (!args.doc.empty()) write_doc(args.doc, tables);
    std::cerr << "thread-seconds: paper " << num(spent[kTimePaper], "%.1f") << ", shape "
              << num(spent[kTimeShape], "%.1f") << ", scan " << num(spent[kTimeScan], "%.1f") << ", unlimited "
              << num(spent[kTimeUnlimited], "%.1f") << ", boundary " << num(spent[kTimeBoundary], "%.1f")
              << ", sweep " << num(spent[kTimeSweep], "%.1f") << "\n";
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
