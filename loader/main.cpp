// posesketch-load: imports BVH files into a posesketch database through the
// same code as SQL's bvh_import(), re-indexes a database, or exports a clip
// through the same code as SQL's bvh_export().
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <unistd.h>

#include "background_checkpoint.h"
#include "base/version.h"
#include "batch_import.h"
#include "bvh_export.h"
#include "database.h"
#include "file_list.h"
#include "loader_options.h"
#include "new_database_file.h"
#include "progress.h"
#include "reindex.h"
#include "sqlite_api.h"
#include "statement.h"
#include "write_behind_vfs.h"

extern "C" int sqlite3_posesketch_init(sqlite3* db, char** error_message, const sqlite3_api_routines* api);

namespace posesketch {
namespace {

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitNothingToImport = 3;
// How long a write waits for another writer (another loader, a shell's
// import) to finish before its file fails with "database is locked". Each
// file is one transaction, so this is a wait for one file, not a whole run.
constexpr int kBusyTimeoutMs = 60000;

class Connection {
public:
    Connection(const std::string& path, int flags, const char* vfs = nullptr) {
        const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, vfs);
        if (rc != SQLITE_OK) throw_sqlite_error(db_, rc, path);
    }
    ~Connection() { sqlite3_close(db_); }
    Connection(const Connection&) = delete;
    Connection& operator=(const Connection&) = delete;
    sqlite3* get() const { return db_; }

private:
    sqlite3* db_ = nullptr;
};

std::string read_text_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void open_for_import(sqlite3* db) {
    // First: even a pragma reads the schema, and may have to wait for it.
    sqlite3_busy_timeout(db, kBusyTimeoutMs);
    // Under WAL, NORMAL gives up durability of the last commits on power loss
    // only, never consistency, and saves a sync per file.
    exec_sql(db, "PRAGMA synchronous = NORMAL");
    const int rc = sqlite3_posesketch_init(db, nullptr, nullptr);
    if (rc != SQLITE_OK) throw_sqlite_error(db, rc, "cannot register the posesketch functions");
}

int run_reindex(sqlite3* db, const LoaderOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    const long frames = reindex(db, options.reindex_json);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!options.quiet) std::printf("re-indexed %ld frames (%.2f s)\n", frames, seconds);
    return 0;
}

// Why a skipped file was skipped, when that is not plain: its content came
// from another path (a duplicate under a new name), or was imported with
// another up axis (when this run forces one) or other role overrides than
// this run's, which only --replace applies. Empty when it is the same file
// imported again as it was.
std::string skip_note(const std::string& path, const IngestResult& result, const IngestOptions& ingest) {
    const ExistingClip& old = result.existing;
    const std::string roles = role_overrides_to_json(ingest.roles);
    const bool other_path = old.source_path != path;
    const bool other_settings = (ingest.up && *ingest.up != old.up) || old.role_overrides_json != roles;
    if (!other_path && !other_settings) return {};
    std::string note = path + ": skipped: its content is already clip " + std::to_string(result.clip_id) + " '" +
                       old.name + "'";
    if (other_path) note += " (from " + (old.source_path.empty() ? std::string("a BLOB") : old.source_path) + ")";
    if (other_settings) {
        const auto with_roles = [](const std::string& roles_json) {
            return roles_json == "{}" ? std::string(" and no role overrides") : " and roles " + roles_json;
        };
        note += ", imported with up axis " + std::string(up_axis_name(old.up)) + with_roles(old.role_overrides_json) +
                "; --replace imports it again with --up " +
                (ingest.up ? std::string(up_axis_name(*ingest.up)) : std::string("auto")) + with_roles(roles);
    }
    return note;
}

// The first file of a database that does not exist yet, imported into a side
// file and renamed into place (new_database_file.h). Returns how many files
// of the list it dealt with: 1 when its file is now in the database, or
// failed (reported as the usual path would report it); 0 when the database is
// to be made the usual way instead (the side file could not be made, or a
// database appeared under the name meanwhile), with nothing reported.
std::size_t import_into_new_database(const LoaderOptions& options, const std::vector<std::string>& files,
                                     const IngestOptions& ingest, const BatchCallbacks& callbacks,
                                     BatchTotals& totals) {
    NewDatabaseFile::remove_abandoned(options.database);
    if (files.empty() || !NewDatabaseFile::absent(options.database)) return 0;
    NewDatabaseFile side(options.database);
    // Reported once it is known to stand, so that a file imported again the
    // usual way is not reported twice.
    std::string error;
    std::optional<IngestResult> result;
    BatchCallbacks held = callbacks;
    held.file_done = [&](const std::string&, const IngestResult* r, const std::string& e) {
        if (r) result = *r;
        error = e;
    };
    BatchTotals first;
    try {
        Connection connection(side.path(), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, write_behind_vfs());
        sqlite3* db = connection.get();
        open_for_import(db);
        // Nothing else opens this file: a journal in memory is enough for
        // ROLLBACK, and publish() syncs it once, whole.
        exec_sql(db, "PRAGMA journal_mode = MEMORY");
        exec_sql(db, "PRAGMA synchronous = OFF");
        Ingester ingester(db);
        first = import_files(ingester, db, {files.front()}, ingest, options.jobs, held);
        if (first.imported == 1) exec_sql(db, "PRAGMA journal_mode = WAL");
    } catch (const std::exception&) {
        return 0;
    }
    if (first.imported == 1 ? !side.publish() : first.failed != 1) return 0;
    totals += first;
    if (callbacks.file_done) callbacks.file_done(files.front(), result ? &*result : nullptr, error);
    if (callbacks.progress) callbacks.progress(1, totals.frames);
    return 1;
}

int run_import(const LoaderOptions& options) {
    IngestOptions ingest;
    ingest.up = options.up;
    ingest.limits = options.limits;
    ingest.replace = options.replace;
    if (!options.roles_file.empty()) ingest.roles = read_role_overrides(read_text_file(options.roles_file));

    const FileList list = list_bvh_files(options.paths);
    for (const std::string& error : list.errors) std::fprintf(stderr, "%s\n", error.c_str());
    if (!options.quiet)
        for (const std::string& dir : list.empty_directories)
            std::fprintf(stderr, "%s: no *.bvh file in this directory or below it\n", dir.c_str());

    Progress progress(stderr, !options.quiet && isatty(fileno(stderr)), static_cast<long>(list.files.size()));
    BatchCallbacks callbacks;
    callbacks.file_done = [&](const std::string& path, const IngestResult* result, const std::string& error) {
        if (!result) {
            progress.clear();
            std::fprintf(stderr, "%s\n", error.c_str());
            return;
        }
        if (!result->imported) {
            const std::string note = options.quiet ? std::string() : skip_note(path, *result, ingest);
            if (!note.empty()) {
                progress.clear();
                std::fprintf(stderr, "%s\n", note.c_str());
            }
            return;
        }
        if (options.quiet || (result->warnings.empty() && result->indexed)) return;
        progress.clear();
        for (const ClipWarning& warning : result->warnings)
            std::fprintf(stderr, "%s\n", warning_text(path, warning).c_str());
        if (!result->indexed)
            std::fprintf(stderr, "%s: not indexed: no joint for %s\n", path.c_str(), result->missing_roles.c_str());
    };
    callbacks.progress = [&](long files_done, long frames) { progress.update(files_done, frames); };

    const auto start = std::chrono::steady_clock::now();
    BatchTotals totals;
    const std::size_t done = import_into_new_database(options, list.files, ingest, callbacks, totals);
    const std::vector<std::string> rest(list.files.begin() + static_cast<std::ptrdiff_t>(done), list.files.end());
    {
        Connection connection(options.database, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, write_behind_vfs());
        sqlite3* db = connection.get();
        open_for_import(db);
        Ingester ingester(db);
        // One writer; readers (a search in the shell, say) may work meanwhile.
        exec_sql(db, "PRAGMA journal_mode = WAL");
        BatchCallbacks after_first = callbacks;
        const long frames_before = totals.frames;
        after_first.progress = [&](long files_done, long frames) {
            progress.update(static_cast<long>(done) + files_done, frames_before + frames);
        };
        {
            const BackgroundCheckpoint checkpoint(db);
            totals += import_files(ingester, db, rest, ingest, options.jobs, after_first);
        }
        // The last commits' pages still sit in the WAL; copying them belongs to
        // the time the import took. Passive: a reader in another process is not
        // waited for (closing the connection tries again).
        sqlite3_wal_checkpoint_v2(db, "main", SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.finish();
    totals.failed += static_cast<long>(list.errors.size());
    // The warnings' count only when there are some, so that a clean run's
    // summary reads as it always has.
    const std::string warned = totals.warnings ? ", warnings " + std::to_string(totals.warnings) : std::string();
    if (!options.quiet)
        std::printf("imported %ld, skipped %ld, failed %ld%s (%ld frames, %.2f s, %.0f frames/s)\n", totals.imported,
                    totals.skipped, totals.failed, warned.c_str(), totals.frames, seconds,
                    seconds > 0 ? totals.frames / seconds : 0.0);
    if (totals.failed > 0) return kExitFailed;
    if (list.files.empty()) {
        std::fprintf(stderr, "posesketch-load: nothing to import: no *.bvh file in the paths given\n");
        return kExitNothingToImport;
    }
    return 0;
}

// Written beside OUT and renamed into place, so that a failure never leaves
// a partial file under the name asked for.
int run_export(sqlite3* db, const LoaderOptions& options) {
    std::optional<FrameRange> range;
    if (options.export_first) range = FrameRange{*options.export_first, *options.export_last};
    // One read transaction: the clip's rows are read from one snapshot.
    exec_sql(db, "BEGIN");
    long frames = 0;
    if (options.export_path == "-") {
        frames = write_clip_bvh(db, options.export_clip_id, range, std::cout);
        std::cout.flush();
        if (!std::cout) throw std::runtime_error("cannot write to standard output");
    } else {
        const std::filesystem::path partial = options.export_path + ".partial";
        try {
            std::ofstream out(partial, std::ios::binary | std::ios::trunc);
            if (!out) throw std::runtime_error(partial.string() + ": cannot open for writing");
            frames = write_clip_bvh(db, options.export_clip_id, range, out);
            out.close();
            if (!out) throw std::runtime_error(partial.string() + ": write failed");
            std::filesystem::rename(partial, options.export_path);
        } catch (...) {
            std::error_code ignored;
            std::filesystem::remove(partial, ignored);
            throw;
        }
    }
    exec_sql(db, "COMMIT");
    if (!options.quiet && options.export_path != "-")
        std::printf("exported clip %lld, %ld frames, to %s\n", static_cast<long long>(options.export_clip_id), frames,
                    options.export_path.c_str());
    return 0;
}

int run(int argc, const char* const* argv) {
    LoaderOptions options;
    try {
        options = parse_loader_options(argc, argv);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "posesketch-load: %s\n%s", e.what(), loader_usage());
        return kExitUsage;
    }
    if (options.help) {
        std::fputs(loader_usage(), stdout);
        return 0;
    }
    if (options.version) {
        std::printf("posesketch-load %s (SQLite %s)\n", version(), sqlite3_libversion());
        return 0;
    }
    try {
        if (options.export_clip) {
            // Read-only: a mistyped DB is an error, not a new empty database.
            Connection connection(options.database, SQLITE_OPEN_READONLY);
            return run_export(connection.get(), options);
        }
        if (!options.reindex) return run_import(options);
        Connection connection(options.database, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, write_behind_vfs());
        open_for_import(connection.get());
        return run_reindex(connection.get(), options);
    } catch (const SqliteError& e) {
        // Errors of a file being imported are reported with the file; what
        // gets here is about the database ("file is not a database"): say which.
        const std::string what = e.code() == SQLITE_NOTADB ? "file is not a database" : e.what();
        std::fprintf(stderr, "posesketch-load: %s: %s\n", options.database.c_str(), what.c_str());
        return kExitFailed;
    } catch (const SchemaError& e) {
        std::fprintf(stderr, "posesketch-load: %s: %s\n", options.database.c_str(), e.what());
        return kExitFailed;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "posesketch-load: %s\n", e.what());
        return kExitFailed;
    }
}

}  // namespace
}  // namespace posesketch

int main(int argc, char** argv) { return posesketch::run(argc, argv); }
