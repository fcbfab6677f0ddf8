// posesketch-bench-ingest-writes: where an import's time goes once SQLite is
// in, statement by statement. The files are imported into a fresh database
// on one thread through Ingester::ingest_file (the path behind bvh_import()
// and posesketch-load), with posesketch-load's settings (WAL, synchronous =
// NORMAL); SQLite's trace hook times every statement (wall time: reading this
// thread's CPU clock costs a system call, some 1.7 µs, as much as a small
// INSERT; triggers count in the statement that fired them), a WAL
// hook times the checkpoints SQLite would make on its own (every 1000 pages),
// and the last checkpoint and the close are timed apart. What no statement
// holds is the pipeline itself (read, parse, kinematics, index, encoding).
// posesketch-load differs in running the pipeline on a parser thread and the
// checkpoints on a thread of their own; the work is the same.
//
//   posesketch-bench-ingest-writes [--repeat N] DB FILE...
//     DB is deleted (with its -wal and -shm) before each run.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <string>
#include <unordered_map>
#include <vector>

#include "ingest.h"
#include "sqlite_api.h"
#include "statement.h"

namespace {

using namespace posesketch;
using Clock = std::chrono::steady_clock;

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

double wall_seconds() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

enum Bucket { kFrames, kVectors, kKeys, kSegments, kCommit, kCheckpoint, kOther, kFinal, kPipeline, kBucketCount };
constexpr std::array<const char*, kBucketCount> kBucketNames = {
    "INSERT frames",         "INSERT frame_vectors", "INSERT frame_keys",
    "INSERT segments",       "BEGIN/COMMIT",         "checkpoints (every 1000 pages)",
    "other statements",      "last checkpoint + close", "pipeline (outside SQLite)"};

struct Elapsed {
    double wall = 0.0;
    long count = 0;
};

Bucket bucket_of(const char* sql) {
    if (!sql) return kOther;
    const auto has = [sql](const char* s) { return std::strstr(sql, s) != nullptr; };
    if (has("INTO frames(")) return kFrames;
    if (has("INTO frame_vectors(")) return kVectors;
    if (has("INTO frame_keys(")) return kKeys;
    if (has("INTO segments(")) return kSegments;
    if (has("COMMIT") || has("BEGIN")) return kCommit;
    return kOther;
}

// Times each top-level statement from its start (SQLITE_TRACE_STMT) to its
// end (SQLITE_TRACE_PROFILE). Trigger programs report a start of their own
// ("-- trigger"), which is inside their statement's and not counted twice.
struct StatementTimer {
    std::array<Elapsed, kBucketCount> elapsed{};
    std::unordered_map<sqlite3_stmt*, double> started;

    static int on_trace(unsigned type, void* self, void* p, void* x) {
        auto* timer = static_cast<StatementTimer*>(self);
        auto* stmt = static_cast<sqlite3_stmt*>(p);
        if (type == SQLITE_TRACE_STMT) {
            const char* text = static_cast<const char*>(x);
            if (text && std::strncmp(text, "--", 2) == 0) return 0;
            timer->started[stmt] = wall_seconds();
        } else if (type == SQLITE_TRACE_PROFILE) {
            const auto found = timer->started.find(stmt);
            if (found == timer->started.end()) return 0;
            Elapsed& e = timer->elapsed[bucket_of(sqlite3_sql(stmt))];
            e.wall += wall_seconds() - found->second;
            ++e.count;
            timer->started.erase(found);
        }
        return 0;
    }

    // What SQLite's automatic checkpoint does (PASSIVE past 1000 WAL pages), timed.
    static int on_commit(void* self, sqlite3* db, const char* schema, int wal_pages) {
        if (wal_pages < 1000) return SQLITE_OK;
        auto* timer = static_cast<StatementTimer*>(self);
        const double wall = wall_seconds();
        sqlite3_wal_checkpoint_v2(db, schema, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
        Elapsed& e = timer->elapsed[kCheckpoint];
        e.wall += wall_seconds() - wall;
        ++e.count;
        return SQLITE_OK;
    }
};

struct Run {
    std::array<Elapsed, kBucketCount> elapsed{};
    double cpu = 0.0, wall = 0.0;
    long frames = 0, segments = 0, clips = 0, failed = 0;
};

Run run_once(const std::string& db_path, const std::vector<std::string>& files) {
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((db_path + suffix).c_str());
    Run run;
    StatementTimer timer;
    const double cpu0 = thread_cpu_seconds(), wall0 = wall_seconds();
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK)
        throw std::runtime_error(db_path + ": cannot open");
    try {
        exec_sql(db, "PRAGMA synchronous = NORMAL");
        Ingester ingester(db);
        exec_sql(db, "PRAGMA journal_mode = WAL");
        sqlite3_trace_v2(db, SQLITE_TRACE_STMT | SQLITE_TRACE_PROFILE, &StatementTimer::on_trace, &timer);
        sqlite3_wal_hook(db, &StatementTimer::on_commit, &timer);
        IngestOptions options;
        for (const std::string& f : files) {
            try {
                const IngestResult result = ingester.ingest_file(f, options);
                if (result.imported) {
                    ++run.clips;
                    run.frames += result.frame_count;
                }
            } catch (const IngestError& e) {
                ++run.failed;  // as posesketch-load, the others still import
            }
        }
        sqlite3_trace_v2(db, 0, nullptr, nullptr);
        Statement count(db, "SELECT count(*) FROM segments");
        count.step();
        run.segments = count.column_int64(0);
        count.reset();
    } catch (...) {
        sqlite3_close(db);
        throw;
    }
    const double wall1 = wall_seconds();
    sqlite3_wal_checkpoint_v2(db, "main", SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    sqlite3_close(db);
    run.cpu = thread_cpu_seconds() - cpu0;
    run.wall = wall_seconds() - wall0;
    run.elapsed = timer.elapsed;
    run.elapsed[kFinal] = {run.wall - (wall1 - wall0), 1};
    double in_sqlite = 0.0;
    for (int b = 0; b < kPipeline; ++b) in_sqlite += run.elapsed[b].wall;
    run.elapsed[kPipeline] = {run.wall - in_sqlite, 0};
    return run;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int usage() {
    std::fprintf(stderr, "usage: posesketch-bench-ingest-writes [--repeat N] DB FILE...\n"
                         "DB is deleted before each run\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    int repeat = 3;
    std::vector<std::string> args;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--repeat" && i + 1 < argc)
            repeat = std::max(1, std::atoi(argv[++i]));
        else if (!arg.empty() && arg[0] == '-')
            return usage();
        else
            args.push_back(arg);
    }
    if (args.size() < 2) return usage();
    const std::string db_path = args[0];
    const std::vector<std::string> files(args.begin() + 1, args.end());

    try {
        std::array<std::vector<double>, kBucketCount> wall_ns;
        std::vector<double> total_cpu, total_wall;
        Run last;
        for (int r = 0; r < repeat; ++r) {
            const Run run = run_once(db_path, files);
            if (run.frames == 0) throw std::runtime_error("no frames imported");
            for (int b = 0; b < kBucketCount; ++b) {
                wall_ns[b].push_back(run.elapsed[b].wall * 1e9 / run.frames);
            }
            total_cpu.push_back(run.cpu * 1e9 / run.frames);
            total_wall.push_back(run.wall * 1e9 / run.frames);
            last = run;
        }
        std::printf("%ld clips (%ld files failed), %ld frames, %ld segments, one thread, %d runs; ns per frame, "
                    "medians:\n",
                    last.clips, last.failed, last.frames, last.segments, repeat);
        std::printf("  %-34s %9s %9s\n", "stage", "wall", "times");
        for (int b = 0; b < kBucketCount; ++b)
            std::printf("  %-34s %9.1f %9ld\n", kBucketNames[b], median(wall_ns[b]), last.elapsed[b].count);
        const double cpu = median(total_cpu), wall = median(total_wall);
        std::printf("  %-34s %9.1f   (CPU %.1f)\n", "whole import", wall, cpu);
        std::printf("  whole import: %.0f frames per CPU-s (%.0f per wall s)\n", 1e9 / cpu, 1e9 / wall);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "posesketch-bench-ingest-writes: %s\n", e.what());
        return 1;
    }
    return 0;
}
