// posesketch-bench-search DB [--repeat N] [--brute-every K] [--pragma SETTING]...
//                         [--label TEXT] [--per-sketch] [--dump-sketches FILE] [--profile NAME]
//                         [--connections N] [--cold-start N]
//
// Times sketch_search on one database over the fixed set of drawings
// (bench_sketches.h), through SQL as a user calls it: with the default
// options (the shape ranking, 20° tolerance) and with {"rank": "paper"}
// (10°); and in the same run, for each tolerance, the plain-SQL scan of
// frame_keys that answers the same full-match question (brute_force_query.h).
// Prints markdown table rows (see bench/search.sh): one summary row, then
// one row per size of answer for each ranking.
//
// The first search of a connection reads the segments into memory; it is
// reported on its own (cold) and every later search is timed warm.
//
// With --connections N it measures instead what N connections of one process
// hold: the resident memory one connection adds by searching every drawing,
// against what N add, and whether each connection gives the same answers.
// The connections share one index (extension/segment_index_cache.h).
//
// With --cold-start N it measures what a process that opens a connection per
// request pays: N times, a new connection's first search (the default
// options, then the paper ranking) with no other connection holding the
// index, each connection closed before the next; beside it where that time
// goes (reading the segments' rows, laying them out, the full-body
// combination index) and the warm p50 of the same searches.
#include <sqlite3.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_sketches.h"
#include "brute_force_query.h"
#include "database.h"
#include "index_images.h"
#include "index/combination_index.h"
#include "latency_stats.h"
#include "query/search.h"
#include "query/sketch.h"
#include "segment_index_cache.h"
#include "sql_text.h"
#include "statement.h"

extern "C" int sqlite3_posesketch_init(sqlite3* db, char** error, const struct sqlite3_api_routines* api);

namespace posesketch::search_bench {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The process's CPU time, in milliseconds: on a shared machine, what a
// measurement cost without the time it waited for a core.
double cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

// The process's minor page faults so far: each is a fresh page the kernel
// handed over (and cleared), which on a virtual machine costs microseconds.
long minor_faults() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}

struct Args {
    std::string db;
    int repeat = 5;
    int brute_every = 1;
    std::vector<std::string> pragmas;  // run on the connection first, e.g. "mmap_size = 4000000000"
    std::string label;
    std::string dump_sketches;  // write the drawings here, one JSON object a line, and stop
    bool per_sketch = false;    // also one row per drawing
    std::string profile;        // run the core search of this drawing many times, for a profiler, and stop
    int connections = 0;        // measure the memory of this many connections, and stop
    int cold_start = 0;         // time this many fresh connections' first searches, and stop
};

Args parse_args(int argc, char** argv) {
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string s = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw std::invalid_argument(s + " needs a value");
            return argv[++i];
        };
        if (s == "--repeat") a.repeat = std::stoi(value());
        else if (s == "--brute-every") a.brute_every = std::stoi(value());
        else if (s == "--pragma") a.pragmas.push_back(value());
        else if (s == "--label") a.label = value();
        else if (s == "--dump-sketches") a.dump_sketches = value();
        else if (s == "--per-sketch") a.per_sketch = true;
        else if (s == "--profile") a.profile = value();
        else if (s == "--connections") a.connections = std::stoi(value());
        else if (s == "--cold-start") a.cold_start = std::stoi(value());
        else if (!s.empty() && s[0] != '-' && a.db.empty()) a.db = s;
        else throw std::invalid_argument("unknown argument " + s);
    }
    if (a.db.empty() || a.repeat < 1 || a.brute_every < 1)
        throw std::invalid_argument(
            "usage: posesketch-bench-search DB [--repeat N] [--brute-every K] [--pragma SETTING] [--label TEXT] "
            "[--per-sketch] [--dump-sketches FILE] [--profile NAME] [--connections N] [--cold-start N]");
    return a;
}

std::int64_t single_int(sqlite3* db, const char* sql) {
    Statement q(db, sql);
    if (!q.step()) return 0;
    const std::int64_t v = q.column_int64(0);
    q.reset();
    return v;
}

// The core's shape ranking scores from the index's direction cells; it reads
// frames only for a clip without them, which a database of default settings
// does not have.
class NoFrames : public FrameSource {
public:
    void frames(std::int64_t clip_id, long, long, std::vector<BoneFrame>&) override {
        throw std::logic_error("clip " + std::to_string(clip_id) + " has no direction cells in the index");
    }
    double frame_time(std::int64_t) override { return 0.0; }
    UpAxis up_axis(std::int64_t) override { return UpAxis::y; }
};

// The default ranking's one plain search, as the core runs it in process
// with no frames at hand: repeats of a moment kept and lengths not weighed
// (those two read frames; through SQL the search has them).
SearchOptions plain_shape_options() {
    SearchOptions options = default_search_options();
    options.distinct_s = 0.0;
    options.length_weight_deg = 0.0;
    return options;
}

// Runs a query to the end; returns the rows it gave.
long run_to_end(Statement& q) {
    long rows = 0;
    while (q.step()) ++rows;
    return rows;
}

// Milliseconds a run of a query on one drawing, over `times` runs after one
// untimed.
double ms_per_query(Statement& query, const std::string& joints_json, int times) {
    query.bind_text(1, joints_json);
    run_to_end(query);
    const auto t = Clock::now();
    for (int i = 0; i < times; ++i) {
        query.bind_text(1, joints_json);
        run_to_end(query);
    }
    return ms_since(t) / times;
}

// Answer sizes bucketed by powers of ten of full matches.
std::string answer_bucket(long full) {
    if (full == 0) return "0";
    long lo = 1;
    while (lo * 10 <= full) lo *= 10;
    return std::to_string(lo) + "–" + std::to_string(lo * 10 - 1);
}

std::string fmt(double v, int decimals = 2) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::string grouped(long long v) {
    std::string s = std::to_string(v), out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (i && (s.size() - i) % 3 == 0) out += ',';
        out += s[i];
    }
    return out;
}

sqlite3* open_connection(const Args& args) {
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(args.db.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
        throw std::runtime_error("cannot open " + args.db + ": " + sqlite3_errmsg(db));
    for (const std::string& pragma : args.pragmas)
        if (sqlite3_exec(db, ("PRAGMA " + pragma).c_str(), nullptr, nullptr, nullptr) != SQLITE_OK)
            throw std::runtime_error("PRAGMA " + pragma + ": " + sqlite3_errmsg(db));
    char* error = nullptr;
    if (sqlite3_posesketch_init(db, &error, nullptr) != SQLITE_OK)
        throw std::runtime_error(std::string("cannot load posesketch: ") + (error ? error : "?"));
    return db;
}

// The process's resident memory, from /proc.
long resident_kb() {
    std::FILE* status = std::fopen("/proc/self/status", "r");
    if (!status) return -1;
    char line[256];
    long kb = -1;
    while (std::fgets(line, sizeof line, status))
        if (std::sscanf(line, "VmRSS: %ld kB", &kb) == 1) break;
    std::fclose(status);
    return kb;
}

// Every drawing at both rankings on one connection: the answers, one text each.
std::vector<std::string> answers_of(sqlite3* db, const std::vector<BenchSketch>& sketches) {
    std::vector<std::string> out;
    Statement query(db,
                    "SELECT group_concat(clip_id || ':' || start_frame || '-' || end_frame || ':' || best_frame || ':' "
                    "|| printf('%.6f', score), ' ') FROM sketch_search(?1, ?2)");
    for (const auto& s : sketches)
        for (const char* options : {"{}", R"({"rank": "paper"})"}) {
            query.bind_text(1, s.joints_json).bind_text(2, options);
            out.push_back(query.step() ? query.column_text(0) : std::string());
            query.reset();
        }
    return out;
}

// | label | connections | MB one connection adds | MB all add | ratio | index loads | answers |
int run_connections(const Args& args) {
    sqlite3* first = open_connection(args);
    const auto sketches = make_bench_sketches(first, 40, 8, 375, 20260101u);
    const std::uint64_t loads = segment_index_loads();
    const long before = resident_kb();
    const std::vector<std::string> expected = answers_of(first, sketches);
    const long one = resident_kb();
    std::vector<sqlite3*> others;
    long differing = 0;
    for (int i = 1; i < args.connections; ++i) {
        others.push_back(open_connection(args));
        if (answers_of(others.back(), sketches) != expected) ++differing;
    }
    const long all = resident_kb();
    const double one_mb = (one - before) / 1024.0, all_mb = (all - before) / 1024.0;
    std::printf("CONNECTIONS| %s | %d | %s | %s | %s | %llu | %s |\n",
                args.label.empty() ? args.db.c_str() : args.label.c_str(), args.connections, fmt(one_mb, 1).c_str(), fmt(all_mb, 1).c_str(), fmt(all_mb / one_mb, 3).c_str(),
                static_cast<unsigned long long>(segment_index_loads() - loads),
                differing ? (std::to_string(differing) + " connections differ").c_str()
                          : ("the same on all " + std::to_string(args.connections)).c_str());
    for (sqlite3* db : others) sqlite3_close_v2(db);
    sqlite3_close_v2(first);
    return differing ? 2 : 0;
}

// | label | frames | segments | rows | load | full body | fresh first search median / min / max |
//   its CPU time median | its page faults median | then its paper search | warm shape p50 | warm paper p50 | index loads |
int run_cold_start(const Args& args) {
    std::vector<BenchSketch> sketches;
    long frames = 0;
    double rows_ms = 0, load_ms = 0, combination_ms = 0;
    std::size_t segments = 0;
    {
        // Closed before the fresh connections: it must not hold the index they load.
        sqlite3* setup = open_connection(args);
        frames = long(single_int(setup, "SELECT count(*) FROM frame_keys"));
        sketches = make_bench_sketches(setup, 40, 8, 375, 20260101u);
        // The rows alone: every column read as the load reads it, nothing kept.
        auto t = Clock::now();
        {
            Statement rows(setup, sql::kAllSegments);
            std::int64_t sum = 0;
            while (rows.step()) {
                sum += rows.column_int64(0) + rows.column_int64(1) + rows.column_int64(2) + rows.column_int64(3) +
                       rows.column_int64(4) + static_cast<std::int64_t>(rows.column_bytes(5));
                if (rows.column_blob(5) == nullptr) ++sum;
            }
            if (sum == 42) std::fprintf(stderr, " ");
        }
        rows_ms = ms_since(t);
        t = Clock::now();
        auto index = load_segment_index(setup);
        load_ms = ms_since(t);
        segments = index->segment_count();
        t = Clock::now();
        index->combinations(0b11111);
        combination_ms = ms_since(t);
        sqlite3_close_v2(setup);
    }
    const char* shape_sql = "SELECT rank, clip_id, start_frame, end_frame, parts, frequency FROM sketch_search(?1)";
    const char* paper_sql =
        "SELECT rank, clip_id, start_frame, end_frame, parts, frequency FROM sketch_search(?1, '{\"rank\": \"paper\"}')";
    const std::uint64_t loads = segment_index_loads(), image_loads = index_image_loads();
    std::vector<double> first_ms, first_cpu_ms, first_faults, paper_first_ms;
    for (int i = 0; i < args.cold_start; ++i) {
        const auto t = Clock::now();
        const double cpu = cpu_ms();
        const long faults = minor_faults();
        sqlite3* db = open_connection(args);
        {
            Statement shape(db, shape_sql);
            shape.bind_text(1, sketches[0].joints_json);
            run_to_end(shape);
            first_ms.push_back(ms_since(t));
            first_cpu_ms.push_back(cpu_ms() - cpu);
            first_faults.push_back(double(minor_faults() - faults));
            Statement paper(db, paper_sql);
            paper.bind_text(1, sketches[0].joints_json);
            const auto p = Clock::now();
            run_to_end(paper);
            paper_first_ms.push_back(ms_since(p));
        }
        sqlite3_close_v2(db);
    }
    const std::uint64_t fresh_loads = segment_index_loads() - loads;
    const std::uint64_t from_images = index_image_loads() - image_loads;
    // Warm: one connection, every drawing once untimed, then REPEAT passes.
    sqlite3* db = open_connection(args);
    std::vector<double> shape_ms, paper_ms;
    {
        Statement shape(db, shape_sql), paper(db, paper_sql);
        for (int r = -1; r < args.repeat; ++r)
            for (const auto& s : sketches)
                for (auto [statement, times] : {std::pair{&shape, &shape_ms}, std::pair{&paper, &paper_ms}}) {
                    statement->bind_text(1, s.joints_json);
                    const auto t = Clock::now();
                    run_to_end(*statement);
                    if (r >= 0) times->push_back(ms_since(t));
                }
    }
    sqlite3_close_v2(db);
    const Latency first = summarize(first_ms);
    std::printf("COLD| %s | %s | %s | %s | %s | %s | %s / %s / %s | %s | %s | %s | %s | %s | %llu of %d (%llu from images) |\n",
                args.label.empty() ? args.db.c_str() : args.label.c_str(), grouped(frames).c_str(),
                grouped(long(segments)).c_str(), fmt(rows_ms, 1).c_str(), fmt(load_ms, 1).c_str(),
                fmt(combination_ms, 1).c_str(), fmt(first.p50, 1).c_str(),
                fmt(*std::min_element(first_ms.begin(), first_ms.end()), 1).c_str(), fmt(first.max, 1).c_str(),
                fmt(percentile(first_cpu_ms, 0.5), 1).c_str(), grouped(long(percentile(first_faults, 0.5))).c_str(),
                fmt(percentile(paper_first_ms, 0.5), 2).c_str(), fmt(percentile(shape_ms, 0.5), 3).c_str(),
                fmt(percentile(paper_ms, 0.5), 3).c_str(), static_cast<unsigned long long>(fresh_loads),
                args.cold_start, static_cast<unsigned long long>(from_images));
    return 0;
}

int run(const Args& args) {
    if (args.connections > 0) return run_connections(args);
    if (args.cold_start > 0) return run_cold_start(args);
    sqlite3* db = open_connection(args);

    const long frames = long(single_int(db, "SELECT count(*) FROM frame_keys"));
    const long clips = long(single_int(db, "SELECT count(*) FROM clips"));
    const IndexConfig config = read_index_config(db);
    const auto sketches = make_bench_sketches(db, 40, 8, 375, 20260101u);
    if (!args.dump_sketches.empty()) {
        std::FILE* out = std::fopen(args.dump_sketches.c_str(), "w");
        if (!out) throw std::runtime_error("cannot write " + args.dump_sketches);
        for (const auto& s : sketches) std::fprintf(out, "%s\n", s.joints_json.c_str());
        std::fclose(out);
        sqlite3_close_v2(db);
        return 0;
    }

    // Answer sizes and the core's own view, from an index of the bench's own.
    auto t = Clock::now();
    const auto index = load_segment_index(db);
    const double load_ms = ms_since(t);
    if (!args.profile.empty()) {
        // The paper ranking, in the core and through SQL alike; then the shape ranking the same way.
        const SearchOptions paper = parse_search_options(R"({"rank": "paper"})");
        for (const auto& s : sketches) {
            if (s.name != args.profile) continue;
            const Sketch sketch = parse_sketch_json(s.joints_json);
            t = Clock::now();
            search(sketch, paper, config, *index, nullptr);
            std::printf("%s: first search %.1f ms (builds the combination indexes it needs)\n", s.name.c_str(),
                        ms_since(t));
            t = Clock::now();
            for (int i = 0; i < 20000; ++i) search(sketch, paper, config, *index, nullptr);
            std::printf("%s: %.3f ms a search; %zu combinations of the drawn parts\n", s.name.c_str(),
                        ms_since(t) / 20000, index->combinations(0b11111).combination_count());
            for (int p = 0; p < kPartCount; ++p)
                std::printf("  %s: %zu candidate keys\n", part_name(Part(p)),
                            candidate_keys(sketch, Part(p), config, paper.tolerance_deg).size());
            Statement plain(db, "SELECT rank, clip_id, start_frame, end_frame, parts, frequency "
                                "FROM sketch_search(?1, '{\"rank\": \"paper\"}')");
            std::printf("  through SQL: %.3f ms a search\n", ms_per_query(plain, s.joints_json, 20000));
            Statement all(db, "SELECT * FROM sketch_search(?1, '{\"rank\": \"paper\"}')");
            std::printf("  SELECT *: %.3f ms a search\n", ms_per_query(all, s.joints_json, 200));
            const SearchOptions shape_options = plain_shape_options();
            NoFrames no_frames;
            SearchCounts shape_counts;
            search(sketch, shape_options, config, *index, &no_frames, &shape_counts);
            t = Clock::now();
            for (int i = 0; i < 2000; ++i) search(sketch, shape_options, config, *index, &no_frames);
            std::printf("  shape ranking in the core: %.3f ms a search; %ld full matches, %ld scored\n",
                        ms_since(t) / 2000, shape_counts.full_matches, shape_counts.shape_scored);
            Statement shape(db, "SELECT rank, clip_id, start_frame, end_frame, score FROM sketch_search(?1)");
            std::printf("  shape ranking through SQL: %.3f ms a search\n", ms_per_query(shape, s.joints_json, 2000));
        }
        sqlite3_close_v2(db);
        return 0;
    }
    // Answer sizes from the core, at each ranking's default tolerance.
    const SearchOptions paper_options = parse_search_options(R"({"rank": "paper"})");
    const SearchOptions shape_options = plain_shape_options();
    std::vector<SearchCounts> counts(sketches.size()), shape_counts(sketches.size());
    std::vector<double> core_ms;
    std::vector<std::vector<double>> core_by_sketch(sketches.size());
    for (int r = 0; r < 2; ++r)
        for (std::size_t i = 0; i < sketches.size(); ++i) {
            const Sketch sketch = parse_sketch_json(sketches[i].joints_json);
            t = Clock::now();
            search(sketch, paper_options, config, *index, nullptr, &counts[i]);
            if (r == 1) {  // the first round builds the combination indexes
                core_ms.push_back(ms_since(t));
                core_by_sketch[i].push_back(core_ms.back());
            }
        }
    NoFrames no_frames;
    for (std::size_t i = 0; i < sketches.size(); ++i)
        search(parse_sketch_json(sketches[i].joints_json), shape_options, config, *index, &no_frames, &shape_counts[i]);

    Statement shape(db, "SELECT rank, clip_id, start_frame, end_frame, parts, frequency FROM sketch_search(?1)");
    Statement plain(db,
                    "SELECT rank, clip_id, start_frame, end_frame, parts, frequency "
                    "FROM sketch_search(?1, '{\"rank\": \"paper\"}')");
    Statement all(db, "SELECT * FROM sketch_search(?1, '{\"rank\": \"paper\"}')");

    // Cold: the connection's first search reads the segments.
    plain.bind_text(1, sketches[0].joints_json);
    t = Clock::now();
    run_to_end(plain);
    const double cold_ms = ms_since(t);
    // Warm-up: every combination index the set needs gets built once.
    for (const auto& s : sketches) {
        plain.bind_text(1, s.joints_json);
        run_to_end(plain);
        shape.bind_text(1, s.joints_json);
        run_to_end(shape);
    }

    std::vector<double> plain_ms, all_ms, shape_ms;
    std::vector<std::vector<double>> plain_by_sketch(sketches.size()), all_by_sketch(sketches.size()),
        shape_by_sketch(sketches.size());
    const auto time = [&](Statement& statement, const std::string& joints, std::vector<double>& all_times,
                          std::vector<double>& of_sketch) {
        statement.bind_text(1, joints);
        const auto start = Clock::now();
        run_to_end(statement);
        all_times.push_back(ms_since(start));
        of_sketch.push_back(all_times.back());
    };
    for (int r = 0; r < args.repeat; ++r)
        for (std::size_t i = 0; i < sketches.size(); ++i) {
            time(shape, sketches[i].joints_json, shape_ms, shape_by_sketch[i]);
            time(plain, sketches[i].joints_json, plain_ms, plain_by_sketch[i]);
            time(all, sketches[i].joints_json, all_ms, all_by_sketch[i]);
        }

    // The default search filtered to 1% and 30% of the clips (every 100th
    // clip and three of every ten, by clip_id) through clip_id IN (SELECT
    // ...): timed in the same passes' way, against the unfiltered search.
    exec_sql(db, "CREATE TEMP TABLE bench_allowed_1(clip_id INTEGER PRIMARY KEY)");
    exec_sql(db, "CREATE TEMP TABLE bench_allowed_30(clip_id INTEGER PRIMARY KEY)");
    exec_sql(db, "INSERT INTO bench_allowed_1 SELECT clip_id FROM clips WHERE clip_id % 100 = 0");
    exec_sql(db, "INSERT INTO bench_allowed_30 SELECT clip_id FROM clips WHERE clip_id % 10 < 3");
    Statement filtered_1(db, "SELECT rank, clip_id, start_frame, end_frame, score FROM sketch_search(?1) "
                             "WHERE clip_id IN (SELECT clip_id FROM bench_allowed_1)");
    Statement filtered_30(db, "SELECT rank, clip_id, start_frame, end_frame, score FROM sketch_search(?1) "
                              "WHERE clip_id IN (SELECT clip_id FROM bench_allowed_30)");
    std::vector<double> filtered_1_ms, filtered_30_ms, unfiltered_ms;
    {
        std::vector<double> ignored;
        for (const auto& sk : sketches) {
            time(filtered_1, sk.joints_json, ignored, ignored);
            time(filtered_30, sk.joints_json, ignored, ignored);
        }
        for (int r = 0; r < args.repeat; ++r)
            for (const auto& sk : sketches) {
                time(shape, sk.joints_json, unfiltered_ms, ignored);
                time(filtered_1, sk.joints_json, filtered_1_ms, ignored);
                time(filtered_30, sk.joints_json, filtered_30_ms, ignored);
            }
    }

    // The scans, once per drawing (every K-th one on large databases), at
    // each ranking's tolerance: their rows are exactly the full matches.
    struct Scan {
        std::vector<double> ms, ratio, by_sketch;
        long checked = 0, mismatched = 0;
    };
    const bool comparable = config.min_segment_seconds == 0.0;
    const auto scan_all = [&](double tolerance, const std::vector<SearchCounts>& expected,
                              const std::vector<std::vector<double>>& search_times) {
        Scan out;
        out.by_sketch.assign(sketches.size(), -1.0);
        for (std::size_t i = 0; i < sketches.size(); i += args.brute_every) {
            const Sketch sketch = parse_sketch_json(sketches[i].joints_json);
            Statement scan(db, brute_force_full_matches_sql(sketch, config, tolerance).c_str());
            const auto start = Clock::now();
            const long rows = run_to_end(scan);
            out.ms.push_back(ms_since(start));
            out.by_sketch[i] = out.ms.back();
            out.ratio.push_back(out.ms.back() / percentile(search_times[i], 0.5));
            if (comparable) {
                ++out.checked;
                if (rows != expected[i].full_matches) {
                    ++out.mismatched;
                    std::fprintf(stderr, "bench: %s at %g°: scan found %ld full matches, the search %ld\n",
                                 sketches[i].name.c_str(), tolerance, rows, expected[i].full_matches);
                }
            }
        }
        return out;
    };
    const Scan paper_scan = scan_all(paper_options.tolerance_deg, counts, plain_by_sketch);
    const Scan shape_scan = scan_all(shape_options.tolerance_deg, shape_counts, shape_by_sketch);
    const long checked = paper_scan.checked + shape_scan.checked;
    const long mismatched = paper_scan.mismatched + shape_scan.mismatched;

    const auto sizes = [](const std::vector<SearchCounts>& of) {
        std::vector<double> out;
        for (const auto& c : of) out.push_back(double(c.full_matches));
        return out;
    };
    const std::vector<double> full_sizes = sizes(counts), shape_sizes = sizes(shape_counts);
    const Latency p = summarize(plain_ms), a = summarize(all_ms), s = summarize(shape_ms), c = summarize(core_ms);
    const std::string label = args.label.empty() ? args.db : args.label;
    // Summary row: | db | frames | clips | segments | index MB | load | cold |
    //   shape p50/p95/p99 | its scan p50 | scan/shape | its full matches median/max |
    //   paper p50/p95/p99 | SELECT * p50/p95/p99 | core p50 | its scan p50 | scan/paper | its full matches | checked |
    std::printf("SUMMARY| %s | %s | %s | %s | %s | %s | %s | %s / %s / %s | %s | %s× | %s / %s | %s / %s / %s | %s / %s / %s | %s | %s | %s× | %s / %s | %s |\n",
                label.c_str(), grouped(frames).c_str(), grouped(clips).c_str(),
                grouped(long(index->segment_count())).c_str(), fmt(index->memory_bytes() / 1e6, 0).c_str(),
                fmt(load_ms, 0).c_str(), fmt(cold_ms, 0).c_str(), fmt(s.p50, 3).c_str(), fmt(s.p95, 3).c_str(),
                fmt(s.p99, 3).c_str(), fmt(percentile(shape_scan.ms, 0.5), 0).c_str(),
                fmt(percentile(shape_scan.ratio, 0.5), 0).c_str(), grouped(long(percentile(shape_sizes, 0.5))).c_str(),
                grouped(long(percentile(shape_sizes, 1.0))).c_str(), fmt(p.p50, 3).c_str(), fmt(p.p95, 3).c_str(),
                fmt(p.p99, 3).c_str(), fmt(a.p50).c_str(), fmt(a.p95).c_str(), fmt(a.p99).c_str(),
                fmt(c.p50, 3).c_str(), fmt(percentile(paper_scan.ms, 0.5), 0).c_str(),
                fmt(percentile(paper_scan.ratio, 0.5), 0).c_str(), grouped(long(percentile(full_sizes, 0.5))).c_str(),
                grouped(long(percentile(full_sizes, 1.0))).c_str(),
                comparable ? (std::to_string(checked - mismatched) + " of " + std::to_string(checked) + " equal").c_str()
                           : "n/a (min segment duration)");

    {
        const Latency u = summarize(unfiltered_ms), f1 = summarize(filtered_1_ms), f30 = summarize(filtered_30_ms);
        // FILTER| db | unfiltered p50 | 1% p50 / p95 | 1% / unfiltered | 30% p50 / p95 | 30% / unfiltered |
        std::printf("FILTER| %s | %s | %s / %s | %s× | %s / %s | %s× |\n", label.c_str(), fmt(u.p50, 3).c_str(),
                    fmt(f1.p50, 3).c_str(), fmt(f1.p95, 3).c_str(), fmt(f1.p50 / u.p50, 2).c_str(),
                    fmt(f30.p50, 3).c_str(), fmt(f30.p95, 3).c_str(), fmt(f30.p50 / u.p50, 2).c_str());
    }

    // By answer size: median over the drawings of each one's median latency.
    const auto by_answer_size = [&](const char* ranking, const std::vector<SearchCounts>& of,
                                    const std::vector<std::vector<double>>& times) {
        std::map<long, std::vector<std::size_t>> buckets;
        for (std::size_t i = 0; i < sketches.size(); ++i) {
            long lo = 0;
            if (of[i].full_matches > 0) {
                lo = 1;
                while (lo * 10 <= of[i].full_matches) lo *= 10;
            }
            buckets[lo].push_back(i);
        }
        for (const auto& [lo, members] : buckets) {
            std::vector<double> med, partial;
            for (std::size_t i : members) {
                med.push_back(percentile(times[i], 0.5));
                partial.push_back(double(of[i].partial_matches));
            }
            std::printf("BUCKET| %s | %s | %s | %zu | %s | %s | %s |\n", label.c_str(), ranking,
                        answer_bucket(members.empty() ? 0 : of[members[0]].full_matches).c_str(), members.size(),
                        fmt(percentile(med, 0.5), 3).c_str(), fmt(percentile(med, 1.0), 3).c_str(),
                        grouped(long(percentile(partial, 0.5))).c_str());
        }
    };
    by_answer_size("shape (default)", shape_counts, shape_by_sketch);
    by_answer_size("paper", counts, plain_by_sketch);
    if (args.per_sketch)
        for (std::size_t i = 0; i < sketches.size(); ++i)
            std::printf("SKETCH| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", label.c_str(),
                        sketches[i].name.c_str(), grouped(shape_counts[i].full_matches).c_str(),
                        grouped(shape_counts[i].shape_scored).c_str(),
                        fmt(percentile(shape_by_sketch[i], 0.5), 3).c_str(),
                        shape_scan.by_sketch[i] < 0 ? "" : fmt(shape_scan.by_sketch[i], 0).c_str(),
                        grouped(counts[i].full_matches).c_str(), grouped(counts[i].partial_matches).c_str(),
                        fmt(percentile(core_by_sketch[i], 0.5), 3).c_str(),
                        fmt(percentile(plain_by_sketch[i], 0.5), 3).c_str(),
                        fmt(percentile(all_by_sketch[i], 0.5), 2).c_str(),
                        paper_scan.by_sketch[i] < 0 ? "" : fmt(paper_scan.by_sketch[i], 0).c_str());
    sqlite3_close_v2(db);  // the statements above finalize after this
    return mismatched ? 2 : 0;
}

}  // namespace
}  // namespace posesketch::search_bench

int main(int argc, char** argv) {
    try {
        return posesketch::search_bench::run(posesketch::search_bench::parse_args(argc, argv));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "posesketch-bench-search: %s\n", e.what());
        return 1;
    }
}
