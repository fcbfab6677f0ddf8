#include "database.h"

#include "base/version.h"
#include "schema_sql.h"
#include "sql_text.h"
#include "statement.h"
#include "transaction.h"

namespace posesketch {

namespace {

// Version 3 is this version without clip_warnings: readers take it as it
// is, and a writer adds the table.
constexpr int kUpgradableVersion = 3;

// The text between "-- begin: NAME" and "-- end: NAME" in sql/schema.sql,
// so that a section added to an older database is the very text a new one
// runs.
std::string schema_section(const std::string& name) {
    const std::string schema = kSchemaSql;
    const std::string begin = "-- begin: " + name + "\n", end = "-- end: " + name + "\n";
    const std::size_t from = schema.find(begin), to = schema.find(end);
    if (from == std::string::npos || to == std::string::npos || to < from)
        throw SchemaError("schema.sql has no section '" + name + "'");
    return schema.substr(from + begin.size(), to - from - begin.size());
}

bool has_index_stamp(sqlite3* db) {
    Statement query(db, sql::kHasIndexStamp);
    const bool found = query.step();
    query.reset();
    return found;
}

bool has_index_images(sqlite3* db) {
    Statement query(db, sql::kHasIndexImages);
    const bool found = query.step();
    query.reset();
    return found;
}

// Adds schema.sql's section `name` to a database made before it (present()
// false), under the write lock and checked again there, as the upgrade
// below: two writers may meet the same older database.
void add_section(sqlite3* db, const char* name, bool (*present)(sqlite3*)) {
    if (present(db)) return;
    try {
        Transaction transaction(db, "posesketch_schema");
        if (!present(db)) exec_sql(db, schema_section(name).c_str());
        transaction.commit();
    } catch (const SqliteError& e) {
        throw SchemaError(std::string("cannot add the ") + name + " to the posesketch schema: " + e.what());
    }
}

// The stored schema_version, -1 when it is not an integer.
std::int64_t stored_version(sqlite3* db) {
    Statement query(db, sql::kReadSchemaVersion);
    if (!query.step()) throw SchemaError("database has posesketch_meta but no schema_version");
    const bool integer = sqlite3_column_type(query.get(), 0) == SQLITE_INTEGER;
    const std::int64_t version = integer ? query.column_int64(0) : -1;
    query.reset();
    return version;
}

// CREATE TABLE clip_warnings(...) as sql/schema.sql writes it, so that an
// upgraded database holds the very table a new one does.
std::string clip_warnings_sql() {
    const std::string schema = kSchemaSql;
    const std::size_t start = schema.find("CREATE TABLE clip_warnings(");
    const std::size_t end = schema.find(';', start);
    if (start == std::string::npos || end == std::string::npos)
        throw SchemaError("schema.sql has no CREATE TABLE clip_warnings");
    return schema.substr(start, end - start + 1);
}

void upgrade_from_version_3(sqlite3* db) {
    try {
        // Under the write lock and checked again, as the schema's creation:
        // two loaders may meet the same version-3 database.
        Transaction transaction(db, "posesketch_schema");
        if (stored_version(db) == kUpgradableVersion) {
            exec_sql(db, clip_warnings_sql().c_str());
            exec_sql(db, ("UPDATE posesketch_meta SET value = " + std::to_string(kSchemaVersion) +
                          " WHERE key = 'schema_version'")
                             .c_str());
        }
        transaction.commit();
    } catch (const SqliteError& e) {
        throw SchemaError(std::string("cannot upgrade the posesketch schema from version 3: ") + e.what());
    }
}

}  // namespace

std::string journal_mode(sqlite3* db) {
    sqlite3_stmt* stmt = nullptr;
    std::string mode;
    if (sqlite3_prepare_v2(db, "PRAGMA main.journal_mode", -1, &stmt, nullptr) == SQLITE_OK &&
        sqlite3_step(stmt) == SQLITE_ROW) {
        const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
        if (text) mode = text;
    }
    sqlite3_finalize(stmt);
    return mode;
}

bool has_schema(sqlite3* db) {
    Statement query(db, sql::kHasMetaTable);
    const bool found = query.step();
    query.reset();
    return found;
}

void check_schema(sqlite3* db) {
    if (!has_schema(db)) throw SchemaError("no posesketch schema in this database (import a clip first)");
    Statement query(db, sql::kReadSchemaVersion);
    if (!query.step()) throw SchemaError("database has posesketch_meta but no schema_version");
    const bool integer = sqlite3_column_type(query.get(), 0) == SQLITE_INTEGER;
    const std::string text = query.column_text(0);
    const std::int64_t version = query.column_int64(0);
    query.reset();
    if (!integer || (version != kSchemaVersion && version != kUpgradableVersion))
        throw SchemaError("database schema version " + text + ", this posesketch reads version " +
                          std::to_string(kSchemaVersion) +
                          (integer && version < kSchemaVersion ? " (import the clips again into a new database)" : ""));
}

void ensure_schema(sqlite3* db) {
    if (!has_schema(db)) {
        // Both only take effect where they can: the page size in a database
        // that has no pages yet, WAL outside a transaction. Elsewhere the
        // database keeps what it has, which is not an error.
        if (sqlite3_get_autocommit(db)) {
            // Frame rows are a few hundred bytes of varying size; 8 KiB pages
            // waste less of themselves around them than 4 KiB ones (7% less
            // file on the shared corpus). 16 KiB ones cost 1% more file than
            // 8 KiB but halve the system calls of an import, which writes
            // every page to the WAL (two writes) and copies it back at the
            // checkpoint (a read and a write): about a tenth of its CPU time
            // (docs/ingest-bench.md).
            sqlite3_exec(db, "PRAGMA main.page_size = 16384", nullptr, nullptr, nullptr);
            // WAL unless the connection has chosen another journal mode than
            // SQLite's default: the loader builds a new database beside its
            // path with the journal in memory, and switches it to WAL itself
            // once its first file is in (loader/new_database_file.h).
            if (journal_mode(db) == "delete")
                sqlite3_exec(db, "PRAGMA main.journal_mode = WAL", nullptr, nullptr, nullptr);
        }
        try {
            // Checked again under the write lock: another connection (a second
            // loader on the same new file) may have created it meanwhile,
            // and creating it twice would fail one of them whole.
            Transaction transaction(db, "posesketch_schema");
            if (!has_schema(db)) {
                exec_sql(db, kSchemaSql);
                write_index_config(db, IndexConfig{});
                // No segments, no images: they are whole, and the first import
                // writes only its own clip's.
                exec_sql(db, sql::kMarkIndexImagesCurrent);
            }
            transaction.commit();
        } catch (const SqliteError& e) {
            throw SchemaError(std::string("cannot create the posesketch schema: ") + e.what());
        }
    }
    check_schema(db);
    if (stored_version(db) == kUpgradableVersion) upgrade_from_version_3(db);
    ensure_index_stamp(db);
    ensure_index_images(db);
}

void ensure_index_stamp(sqlite3* db) { add_section(db, "index stamp", has_index_stamp); }

void ensure_index_images(sqlite3* db) { add_section(db, "index images", has_index_images); }

std::string read_index_config_json(sqlite3* db) {
    if (!has_schema(db)) return IndexConfig{}.to_json();
    Statement query(db, sql::kReadIndexConfig);
    std::string json = query.step() ? query.column_text(0) : IndexConfig{}.to_json();
    query.reset();
    return json;
}

IndexConfig read_index_config(sqlite3* db) {
    const std::string json = read_index_config_json(db);
    try {
        return apply_index_config_json(IndexConfig{}, json);
    } catch (const std::invalid_argument& e) {
        throw SchemaError(std::string("stored index_config is not valid: ") + e.what());
    }
}

void write_index_config(sqlite3* db, const IndexConfig& config) {
    Statement write(db, sql::kWriteIndexConfig);
    write.bind_text(1, config.to_json());
    write.run();
}

}  // namespace posesketch
