// Fuzz target for the whole ingest path over memory, as bvh_import(blob)
// runs it: parse, kinematics, rig mapping, features, keys, segments and the
// SQLite writes, into an in-memory database. Each input is imported inside a
// savepoint that is rolled back afterwards, so that every input meets the
// same empty database. An input either imports whole (as many frame rows as
// it says, vectors and keys for every frame when indexed, each part's
// segments covering every frame) or fails with "BLOB 'fuzz'..." and leaves
// nothing behind.
#include <sqlite3.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "database.h"
#include "fuzz_targets.h"
#include "ingest.h"
#include "statement.h"

namespace posesketch::fuzz {

namespace {

sqlite3* open_database() {
    sqlite3* db = nullptr;
    if (sqlite3_open(":memory:", &db) != SQLITE_OK) std::abort();
    ensure_schema(db);
    return db;
}

std::int64_t count(sqlite3* db, const char* sql) {
    Statement query(db, sql);
    if (!query.step()) std::abort();
    const std::int64_t n = query.column_int64(0);
    query.reset();
    return n;
}

}  // namespace

int ingest(const std::uint8_t* data, std::size_t size) {
    static sqlite3* const db = open_database();
    static Ingester ingester(db);
    const std::string_view bvh(reinterpret_cast<const char*>(data), size);
    IngestOptions options;
    options.name = "fuzz";
    // The last byte picks the up axis (told from the skeleton, or forced to
    // either convention), so that all three ways are fuzzed.
    const int pick = size > 0 ? data[size - 1] % 3 : 0;
    if (pick) options.up = pick == 1 ? UpAxis::y : UpAxis::z;
    exec_sql(db, "SAVEPOINT fuzz");
    try {
        const IngestResult result = ingester.ingest_bytes(bvh, options);
        if (!result.imported || result.clip_id != 1) std::abort();
        const std::int64_t frames = count(db, "SELECT frame_count FROM clips");
        if (frames != result.frame_count || count(db, "SELECT count(*) FROM frames") != frames) std::abort();
        if (result.indexed) {
            if (count(db, "SELECT count(*) FROM frame_vectors") != frames) std::abort();
            if (count(db, "SELECT count(*) FROM frame_keys") != frames) std::abort();
            if (count(db, "SELECT count(*) FROM (SELECT part FROM segments GROUP BY part "
                          "HAVING sum(end_frame - start_frame + 1) = (SELECT frame_count FROM clips))") !=
                (frames ? 5 : 0))
                std::abort();
        }
    } catch (const IngestError& e) {
        const std::string what = e.what();
        if (what.rfind("BLOB 'fuzz'", 0) != 0) std::abort();
        abort_if_long(what);
        if (count(db, "SELECT (SELECT count(*) FROM clips) + (SELECT count(*) FROM frames) + "
                      "(SELECT count(*) FROM skeletons) + (SELECT count(*) FROM segments)") != 0)
            std::abort();
    }
    exec_sql(db, "ROLLBACK TO fuzz; RELEASE fuzz");
    return 0;
}

}  // namespace posesketch::fuzz
