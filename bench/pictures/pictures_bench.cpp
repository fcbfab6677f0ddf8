// posesketch-bench-pictures CORPUS_DIR WORK_DIR [--calls N] [--repeat N]
//
// What a page that shows and exports results costs, through SQL as a client
// calls it, against baselines measured in the same run:
//  - import: every BVH file of CORPUS_DIR into a fresh database in WORK_DIR,
//    through the one ingest path (bvh_import's), frames per second; then
//    bvh_export of every clip, frames per second, and the ratio of the two
//    (the goal: export at least as fast as import, per frame);
//  - per call, on N frames picked at random (fixed seed): pose_svg,
//    pose_sketch, pose_svg with a drawing laid over, motion_svg of five poses
//    and sketch_svg, in microseconds (the goal: pose_svg and pose_sketch well
//    under a millisecond), each beside the plain read of the same frame's
//    stored row (SELECT channels FROM frames ...), the least any of them does;
//  - a page of results: sketch_search of a frame's pose_sketch with its 20
//    results drawn by pose_svg in the same query, against the search alone.
// Each timing is the median of --repeat passes. Prints a markdown report.
#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ingest.h"
#include "latency_stats.h"
#include "statement.h"

extern "C" int sqlite3_posesketch_init(sqlite3* db, char** error, const struct sqlite3_api_routines* api);

namespace posesketch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

struct Args {
    fs::path corpus, work;
    int calls = 2000;
    int repeat = 3;
};

Args parse_args(int argc, char** argv) {
    Args a;
    std::vector<std::string> positional;
    for (int i = 1; i < argc; ++i) {
        const std::string s = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::invalid_argument(s + " needs a value");
            return argv[++i];
        };
        if (s == "--calls") a.calls = std::stoi(value());
        else if (s == "--repeat") a.repeat = std::stoi(value());
        else if (!s.empty() && s[0] != '-') positional.push_back(s);
        else throw std::invalid_argument("unknown argument " + s);
    }
    if (positional.size() != 2 || a.calls < 1 || a.repeat < 1)
        throw std::invalid_argument("usage: posesketch-bench-pictures CORPUS_DIR WORK_DIR [--calls N] [--repeat N]");
    a.corpus = positional[0];
    a.work = positional[1];
    return a;
}

class Connection {
public:
    explicit Connection(const fs::path& path) {
        if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) throw std::runtime_error("cannot open " + path.string());
        if (sqlite3_posesketch_init(db_, nullptr, nullptr) != SQLITE_OK) throw std::runtime_error("cannot register posesketch");
    }
    ~Connection() { sqlite3_close(db_); }
    sqlite3* get() const { return db_; }

private:
    sqlite3* db_ = nullptr;
};

std::vector<std::string> bvh_files(const fs::path& dir) {
    std::vector<std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (e.is_regular_file() && ext == ".bvh") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

// One import of every file into a fresh database: seconds and frames.
std::pair<double, long> import_corpus(const std::vector<std::string>& files, const fs::path& db_path) {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db_path.string() + suffix);
    Connection db(db_path);
    exec_sql(db.get(), "PRAGMA synchronous = NORMAL");  // as posesketch-load imports
    const auto start = Clock::now();
    Ingester ingester(db.get());
    long frames = 0;
    for (const std::string& f : files) frames += ingester.ingest_file(f, {}).frame_count;
    sqlite3_wal_checkpoint_v2(db.get(), "main", SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    return {seconds_since(start), frames};
}

// bvh_export of every clip: seconds, frames and bytes.
struct ExportRun {
    double seconds = 0;
    long frames = 0;
    long long bytes = 0;
};

ExportRun export_all(sqlite3* db) {
    Statement clips(db, "SELECT clip_id, frame_count FROM clips ORDER BY clip_id");
    std::vector<std::pair<std::int64_t, long>> ids;
    while (clips.step()) ids.push_back({clips.column_int64(0), static_cast<long>(clips.column_int64(1))});
    Statement export_clip(db, "SELECT length(CAST(bvh_export(?) AS BLOB))");
    ExportRun run;
    const auto start = Clock::now();
    for (const auto& [id, frames] : ids) {
        export_clip.bind(1, id);
        if (!export_clip.step()) throw std::runtime_error("bvh_export returned no row");
        run.bytes += export_clip.column_int64(0);
        export_clip.reset();
        run.frames += frames;
    }
    run.seconds = seconds_since(start);
    return run;
}

struct Frame {
    std::int64_t clip;
    long frame, last;
};

// Microseconds per call of `sql` (parameters: clip, frame, last frame of a
// short range), median of the passes, and its latency percentiles.
struct PerCall {
    double mean_us = 0, p50_us = 0, p95_us = 0;
    long long bytes = 0;  // of one pass's results
};

PerCall time_calls(sqlite3* db, const char* sql, const std::vector<Frame>& frames, int repeat) {
    Statement call(db, sql);
    const int parameters = sqlite3_bind_parameter_count(call.get());
    std::vector<double> means;
    std::vector<double> latencies;  // of the last pass, milliseconds
    PerCall out;
    for (int r = 0; r < repeat; ++r) {
        latencies.clear();
        long long bytes = 0;
        const auto pass = Clock::now();
        for (const Frame& f : frames) {
            const auto one = Clock::now();
            if (parameters >= 1) call.bind(1, f.clip);
            if (parameters >= 2) call.bind(2, static_cast<std::int64_t>(f.frame));
            if (parameters >= 3) call.bind(3, static_cast<std::int64_t>(f.last));
            if (!call.step()) throw std::runtime_error(std::string("no row from ") + sql);
            bytes += static_cast<long long>(call.column_bytes(0));
            call.reset();
            latencies.push_back(std::chrono::duration<double, std::milli>(Clock::now() - one).count());
        }
        means.push_back(seconds_since(pass) * 1e6 / frames.size());
        out.bytes = bytes;
    }
    const search_bench::Latency l = search_bench::summarize(latencies);
    out.mean_us = median(means);
    out.p50_us = l.p50 * 1000;
    out.p95_us = l.p95 * 1000;
    return out;
}

int run(const Args& args) {
    fs::create_directories(args.work);
    const std::vector<std::string> files = bvh_files(args.corpus);
    if (files.empty()) throw std::runtime_error("no BVH files under " + args.corpus.string());
    const fs::path db_path = args.work / "pictures-bench.db";

    std::vector<double> import_s, export_s;
    long frames = 0;
    ExportRun exported;
    for (int r = 0; r < args.repeat; ++r) {
        const auto [seconds, n] = import_corpus(files, db_path);
        import_s.push_back(seconds);
        frames = n;
        Connection db(db_path);
        exported = export_all(db.get());
        export_s.push_back(exported.seconds);
    }
    const double import_fps = frames / median(import_s), export_fps = exported.frames / median(export_s);

    Connection db(db_path);
    std::vector<Frame> picked;
    {
        Statement clips(db.get(), "SELECT clip_id, frame_count FROM clips WHERE frame_count > 0 ORDER BY clip_id");
        std::vector<std::pair<std::int64_t, long>> all;
        long total = 0;
        while (clips.step()) {
            all.push_back({clips.column_int64(0), static_cast<long>(clips.column_int64(1))});
            total += all.back().second;
        }
        std::mt19937_64 rng(99);
        for (int i = 0; i < args.calls; ++i) {
            long pick = static_cast<long>(rng() % static_cast<std::uint64_t>(total));
            std::size_t c = 0;
            while (pick >= all[c].second) pick -= all[c++].second;
            // A strip over about a second after the frame, inside the clip.
            picked.push_back({all[c].first, pick, std::min(all[c].second - 1, pick + 30)});
        }
    }
    const char* drawing =
        R"('{"head":[12,170],"neck":[8,148],"pelvis":[0,100],"left_shoulder":[20,140],"left_elbow":[29,115],)"
        R"("left_wrist":[32,134],"right_shoulder":[-5,145],"right_elbow":[-14,120],"right_wrist":[-17,139],)"
        R"("left_hip":[10,95],"left_knee":[11,52],"left_ankle":[12,8],"right_hip":[-10,95],"right_knee":[-52,98],)"
        R"("right_ankle":[-92,104]}')";
    struct Case {
        std::string name, sql;
    };
    const std::vector<Case> cases = {
        {"plain read of the frame's stored row (baseline)", "SELECT channels FROM frames WHERE clip_id = ?1 AND frame = ?2"},
        {"pose_svg(clip, frame)", "SELECT pose_svg(?1, ?2)"},
        {"pose_sketch(clip, frame)", "SELECT pose_sketch(?1, ?2)"},
        {"pose_svg with a drawing laid over", std::string("SELECT pose_svg(?1, ?2, json_object('sketch', json(") + drawing + ")))"},
        {"pose_svg, view from the side", "SELECT pose_svg(?1, ?2, '{\"view\": \"side\"}')"},
        {"motion_svg of five poses over 31 frames", "SELECT motion_svg(?1, ?2, ?3)"},
        {"sketch_svg(drawing) (no database read)", std::string("SELECT sketch_svg(") + drawing + ")"},
    };
    std::vector<PerCall> results;
    for (const Case& c : cases) results.push_back(time_calls(db.get(), c.sql.c_str(), picked, args.repeat));

    std::printf("## Export against import\n\n");
    std::printf("%zu files, %ld frames; median of %d runs (import into a fresh database, then bvh_export of every clip)\n\n",
                files.size(), frames, args.repeat);
    std::printf("| step | seconds | frames/s | MB/s of BVH text |\n|---|---:|---:|---:|\n");
    std::printf("| import (bvh_import's path, one thread) | %.2f | %.0f | |\n", median(import_s), import_fps);
    std::printf("| bvh_export, every clip | %.2f | %.0f | %.1f |\n", median(export_s), export_fps,
                exported.bytes / 1e6 / median(export_s));
    std::printf("\nbvh_export / import, frames per second: **%.1f×** (goal: at least 1×)\n\n", export_fps / import_fps);

    std::printf("## Per call\n\n%d frames picked at random over the corpus (fixed seed), each function called once per frame "
                "through a prepared statement; mean is the median of %d passes, p50/p95 of the last pass\n\n",
                args.calls, args.repeat);
    std::printf("| call | mean µs | p50 µs | p95 µs | × the plain read | bytes a call |\n|---|---:|---:|---:|---:|---:|\n");
    for (std::size_t i = 0; i < cases.size(); ++i)
        std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %lld |\n", cases[i].name.c_str(), results[i].mean_us, results[i].p50_us,
                    results[i].p95_us, results[i].mean_us / results[0].mean_us, results[i].bytes / args.calls);
    // A page of results: the search alone, then with its results drawn.
    const int pages = std::min<int>(200, static_cast<int>(picked.size()));
    std::vector<std::string> drawings;
    {
        Statement sketch(db.get(), "SELECT pose_sketch(?, ?)");
        for (int i = 0; i < pages; ++i) {
            sketch.bind(1, picked[i].clip).bind(2, static_cast<std::int64_t>(picked[i].frame));
            sketch.step();
            drawings.push_back(sketch.column_text(0));
            sketch.reset();
        }
    }
    const auto time_pages = [&](const char* sql) {
        Statement query(db.get(), sql);
        std::vector<double> passes;
        for (int r = 0; r < args.repeat; ++r) {
            const auto start = Clock::now();
            for (const std::string& d : drawings) {
                query.bind_text(1, d);
                while (query.step()) {
                }
            }
            passes.push_back(seconds_since(start) * 1e6 / pages);
        }
        return median(passes);
    };
    const double search_us = time_pages("SELECT s.rank FROM sketch_search(?, '{\"limit\": 20}') AS s");
    const double page_us =
        time_pages("SELECT s.rank, pose_svg(s.clip_id, s.best_frame) FROM sketch_search(?, '{\"limit\": 20}') AS s");
    std::printf("\n## A page of results\n\n%d searches by the pose_sketch of a picked frame, 20 results each, median of %d "
                "passes\n\n| query | µs a search | µs a picture |\n|---|---:|---:|\n",
                pages, args.repeat);
    std::printf("| sketch_search alone (baseline) | %.0f | |\n", search_us);
    std::printf("| with pose_svg of each result | %.0f | %.1f |\n", page_us, (page_us - search_us) / 20);

    std::printf("\npose_svg %.0f µs and pose_sketch %.0f µs a call: %.0f× and %.0f× under a millisecond (goal: well under)\n",
                results[1].mean_us, results[2].mean_us, 1000.0 / results[1].mean_us, 1000.0 / results[2].mean_us);
    return 0;
}

}  // namespace
}  // namespace posesketch

int main(int argc, char** argv) {
    try {
        return posesketch::run(posesketch::parse_args(argc, argv));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "posesketch-bench-pictures: %s\n", e.what());
        return 1;
    }
}
