// SQL functions that write or describe the database: bvh_import,
// posesketch_reindex, posesketch_index_config, posesketch_version (and the
// blob decoders of decode_functions.cpp).
#include <string>

#include <nlohmann/json.hpp>

#include "base/version.h"
#include "database.h"
#include "decode_functions.h"
#include "ingest.h"
#include "json/json_input.h"
#include "reindex.h"
#include "ingest/up_axis_detection.h"
#include "sql_translation.h"
#include "sqlite_api.h"

namespace posesketch {

namespace {

// SQLite opens no transaction or savepoint while a statement that writes is
// running, so a clip cannot be written from inside INSERT ... SELECT
// bvh_import(...). Said plainly instead of SQLite's "statements in progress".
bool inside_a_writing_statement(sqlite3* db) {
    for (sqlite3_stmt* stmt = sqlite3_next_stmt(db, nullptr); stmt; stmt = sqlite3_next_stmt(db, stmt))
        if (sqlite3_stmt_busy(stmt) && !sqlite3_stmt_readonly(stmt)) return true;
    return false;
}

const char* const kCallFromSelect =
    "cannot run inside a statement that writes (INSERT ... SELECT, UPDATE, ...); call it from a SELECT "
    "and store its result with a statement of its own";

// A limit on the hierarchy (BvhLimits): a whole number from 1 up.
long parse_limit(const std::string& key, const nlohmann::json& value) {
    if (!value.is_number_integer() || value.get<long long>() < 1 || value.get<long long>() > 1000000000)
        throw std::invalid_argument(key + ": expected a whole number from 1 to 1000000000, got " + json_excerpt(value));
    return static_cast<long>(value.get<long long>());
}

// {"up": "auto"|"y"|"z", "replace": true, "roles": {...}, "name": "...",
//  "max_joints": N, "max_depth": N}
IngestOptions parse_import_options(const std::string& text) {
    IngestOptions options;
    const nlohmann::json doc = read_json_input(text, "the text");
    if (!doc.is_object()) throw std::invalid_argument("expected a JSON object, got " + json_excerpt(doc));
    for (const auto& [key, value] : doc.items()) {
        if (key == "up") {
            if (!value.is_string() || !parse_up_setting(value.get<std::string>(), options.up))
                throw std::invalid_argument("up: expected \"auto\", \"y\" or \"z\", got " + json_excerpt(value));
        } else if (key == "replace") {
            if (!value.is_boolean())
                throw std::invalid_argument("replace: expected true or false, got " + json_excerpt(value));
            options.replace = value.get<bool>();
        } else if (key == "roles") {
            if (!value.is_object())
                throw std::invalid_argument("roles: expected an object {\"role\": \"joint name\"}, got " +
                                            json_excerpt(value));
            // Bounded in depth by parse_json_input above, so dump() cannot recurse far.
            options.roles = read_role_overrides(value.dump());
        } else if (key == "name") {
            if (!value.is_string() || value.get<std::string>().empty())
                throw std::invalid_argument("name: expected a non-empty string, got " + json_excerpt(value));
            options.name = value.get<std::string>();
        } else if (key == "max_joints") {
            options.limits.max_joints = parse_limit(key, value);
        } else if (key == "max_depth") {
            options.limits.max_depth = parse_limit(key, value);
        } else {
            throw std::invalid_argument("unknown option " + quoted_excerpt(key) +
                                        " (expected up, replace, roles, name, max_joints or max_depth)");
        }
    }
    return options;
}

// A read-only connection (mode=ro, a read-only file) can write nothing, so
// the file is not even opened: bvh_import must not become a way to read
// files through a connection that was meant only to read the database.
bool read_only(sqlite3* db) { return sqlite3_db_readonly(db, "main") == 1; }

const char* const kReadOnly =
    "the database is read-only (opened with mode=ro, or a file it cannot write)";

void result_import(sqlite3_context* ctx, const IngestResult& result) {
    if (result.imported)
        sqlite3_result_int64(ctx, result.clip_id);
    else
        sqlite3_result_null(ctx);
}

// bvh_import(path [, options_json]) imports a file; bvh_import(blob [,
// options_json]) the BVH text a BLOB holds (readfile(), an upload), which
// needs "name" in the options. The new clip's id, NULL when the content is
// already imported.
void bvh_import(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
    sqlite3* db = sqlite3_context_db_handle(ctx);
    const int type = sqlite3_value_type(argv[0]);
    if (type == SQLITE_NULL) {
        result_error(ctx, "bvh_import", "path is NULL");
        return;
    }
    IngestOptions options;
    if (argc > 1 && sqlite3_value_type(argv[1]) != SQLITE_NULL) {
        bool parsed = false;
        run_function(ctx, "bvh_import options", [&] {
            options = parse_import_options(*text_argument(argv[1]));
            parsed = true;
        });
        if (!parsed) return;
    }
    if (read_only(db)) {
        result_error(ctx, "bvh_import", std::string(kReadOnly) + "; no file was opened");
        return;
    }
    if (inside_a_writing_statement(db)) {
        result_error(ctx, "bvh_import", kCallFromSelect);
        return;
    }
    if (type == SQLITE_BLOB) {
        if (options.name.empty()) {
            result_error(ctx, "bvh_import",
                         "BVH text given as a BLOB needs a clip name: bvh_import(data, '{\"name\": \"walk\"}')");
            return;
        }
        const auto* data = static_cast<const char*>(sqlite3_value_blob(argv[0]));
        const std::string_view bvh(data ? data : "", static_cast<std::size_t>(sqlite3_value_bytes(argv[0])));
        // An import's errors name the file (or clip) first and stand alone.
        run_function(ctx, "", [&] {
            Ingester ingester(db);
            result_import(ctx, ingester.ingest_bytes(bvh, options));
        });
        return;
    }
    const std::string path = *text_argument(argv[0]);  // not NULL: refused above
    // SQLite text may hold a NUL, which would end the path early for open().
    if (path.find('\0') != std::string::npos) {
        result_error(ctx, "bvh_import", "the path holds a NUL byte (at byte " + std::to_string(path.find('\0')) + ")");
        return;
    }
#ifdef POSESKETCH_NO_FILE_ACCESS
    result_error(ctx, "bvh_import",
                 "this build of posesketch has no file access; pass the BVH text as a BLOB: "
                 "bvh_import(data, '{\"name\": \"walk\"}')");
#else
    run_function(ctx, "", [&] {
        Ingester ingester(db);
        result_import(ctx, ingester.ingest_file(path, options));
    });
#endif
}

// posesketch_reindex(json): the number of frames re-indexed.
void reindex_function(sqlite3_context* ctx, int, sqlite3_value** argv) {
    const std::string changes = text_argument(argv[0]).value_or("{}");
    if (read_only(sqlite3_context_db_handle(ctx))) {
        result_error(ctx, "posesketch_reindex", kReadOnly);
        return;
    }
    if (inside_a_writing_statement(sqlite3_context_db_handle(ctx))) {
        result_error(ctx, "posesketch_reindex", kCallFromSelect);
        return;
    }
    run_function(ctx, "posesketch_reindex",
                 [&] { sqlite3_result_int64(ctx, reindex(sqlite3_context_db_handle(ctx), changes)); });
}

// posesketch_index_config(): the stored settings as canonical JSON.
void index_config_function(sqlite3_context* ctx, int, sqlite3_value**) {
    run_function(ctx, "posesketch_index_config", [&] {
        sqlite3* db = sqlite3_context_db_handle(ctx);
        if (has_schema(db)) check_schema(db);
        result_text(ctx, read_index_config_json(db));
    });
}

void version_function(sqlite3_context* ctx, int, sqlite3_value**) {
    sqlite3_result_text(ctx, version(), -1, SQLITE_STATIC);
}

}  // namespace

int register_ingest_functions(sqlite3* db) {
    // Functions that write may only be called from top-level SQL, never from
    // a view, trigger or schema that a database file brings along.
    const int writes = SQLITE_UTF8 | SQLITE_DIRECTONLY;
    int rc = sqlite3_create_function_v2(db, "bvh_import", 1, writes, nullptr, bvh_import, nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK)
        rc = sqlite3_create_function_v2(db, "bvh_import", 2, writes, nullptr, bvh_import, nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK)
        rc = sqlite3_create_function_v2(db, "posesketch_reindex", 1, writes, nullptr, reindex_function, nullptr,
                                        nullptr, nullptr);
    if (rc == SQLITE_OK)
        rc = sqlite3_create_function_v2(db, "posesketch_index_config", 0, SQLITE_UTF8, nullptr,
                                        index_config_function, nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK)
        rc = sqlite3_create_function_v2(db, "posesketch_version", 0,
                                        SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_INNOCUOUS, nullptr,
                                        version_function, nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK) rc = register_decode_functions(db);
    return rc;
}

}  // namespace posesketch
