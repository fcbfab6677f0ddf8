// The posesketch tables of a connection's main database: creating them in a
// database that has none, refusing a schema of another version, the sections
// added in place to databases made before them, and the index settings
// stored beside them.
#pragma once

#include <stdexcept>
#include <string>

#include "features/index_config.h"
#include "sqlite_api.h"

namespace posesketch {

class SchemaError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// posesketch_meta exists in the main database.
bool has_schema(sqlite3* db);

// Throws SchemaError: "database schema version N, this posesketch reads
// version 4", or "no posesketch schema in this database" when it has none.
// Version 3 is read as it is: it is version 4 without clip_warnings, which
// only imports write.
void check_schema(sqlite3* db);

// The main database's journal mode as SQLite names it ("wal", "delete",
// "memory", ...); empty when it cannot be read.
std::string journal_mode(sqlite3* db);

// Creates the schema (sql/schema.sql and the default index settings) when the
// database has none, switching a new file to WAL (unless the connection chose
// another journal mode than the default, "delete"); upgrades a version-3
// database in place (creates clip_warnings); then check_schema(),
// ensure_index_stamp() and ensure_index_images().
void ensure_schema(sqlite3* db);

// Adds the index stamp and the triggers that move it (schema.sql's section
// "index stamp") to a database made before them; nothing when it has them.
// Writers call it, so that the connections reading a database share one
// index from then on (segment_index_cache.h).
void ensure_index_stamp(sqlite3* db);

// Adds the table of index images and the triggers that move the stamp with
// its rows (schema.sql's section "index images", index_images.h) to a
// database made before them, after the stamp; nothing when it has them.
void ensure_index_images(sqlite3* db);

// The settings the index was built with (posesketch_meta 'index_config');
// the defaults when none are stored.
IndexConfig read_index_config(sqlite3* db);
std::string read_index_config_json(sqlite3* db);
void write_index_config(sqlite3* db, const IndexConfig& config);

}  // namespace posesketch
