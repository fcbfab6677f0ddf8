// sketch_sequence(sketches_json [, options_json]): a search for a sequence
// of drawings (METHOD §7; core/query/sequence.h) as a table-valued function,
// an eponymous-only virtual table like sketch_search, whose two hidden
// columns take the arguments:
//
//   SELECT * FROM sketch_sequence(json_array(json(:arms_up), json(:arms_down)), '{"max_gap_s": 1}');
//
// Each row is one occurrence in one clip: the first drawing's pose, then the
// next one's within the gap bounds, and so on. Every drawing is searched as
// sketch_search searches it, over the same index in memory; the poses are
// joined in time clip by clip. A NULL or bad argument is an SQL error naming
// the problem, and a bad drawing's message says which one of the array it is.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "query/sequence.h"
#include "search_table.h"
#include "sql_translation.h"
#include "sqlite_api.h"

namespace posesketch {
namespace {

enum Column {
    kRank, kClipId, kStartFrame, kEndFrame, kFrames, kScore, kMatchedParts, kDurationSeconds,
    kSketchesArgument, kOptionsArgument,
};

constexpr const char* kDeclaration =
    "CREATE TABLE x(rank INTEGER, clip_id INTEGER, start_frame INTEGER, end_frame INTEGER, frames TEXT, "
    "score REAL, matched_parts INTEGER, duration_s REAL, sketches_json HIDDEN, options HIDDEN)";

constexpr const char* kName = "sketch_sequence";

struct CursorState {
    std::vector<SequenceResult> rows;
    std::size_t at = 0;
    std::optional<std::string> sketches, options;  // the arguments, for the hidden columns
};

int sequence_best_index(sqlite3_vtab* vtab, sqlite3_index_info* info) {
    static const SearchArguments arguments{
        kSketchesArgument, kOptionsArgument, kClipId, kRank, kName,
        "the sketches argument is missing: call sketch_sequence(sketches_json [, options_json])"};
    return best_index_of_arguments(vtab, info, arguments);
}

int sequence_filter(sqlite3_vtab_cursor* base, int idx_num, const char*, int argc, sqlite3_value** argv) {
    CursorState& state = cursor_state<CursorState>(base);
    state.rows.clear();
    state.at = 0;
    state.sketches.reset();
    state.options.reset();
    AllowedClips allowed;
    const int rc = read_search_arguments(idx_num, argc, argv, state.sketches, state.options, allowed);
    if (rc != SQLITE_OK) return rc;
    if (!state.sketches) {
        set_table_error(base->pVtab, kName, "the sketches are NULL; pass a JSON array of 2 to 8 drawings");
        return SQLITE_ERROR;
    }
    SearchTableState& connection = table_state(base->pVtab);
    return run_table_method(base->pVtab, kName, [&] {
        const SequenceOptions options = parse_sequence_options(state.options.value_or(""));
        const auto sketches = parse_sketches_json(*state.sketches, SketchParseOptions{options.search.canvas_coordinates});
        AcquiredIndex acquired(connection.index());
        state.rows = search_sequence(sketches, options, connection.index().config(), connection.index().index(),
                                     connection.frames(), allowed);
    });
}

std::string frames_json(const std::vector<long>& frames) {
    std::string json = "[";
    for (std::size_t i = 0; i < frames.size(); ++i) json += (i ? "," : "") + std::to_string(frames[i]);
    return json + "]";
}

int sequence_column(sqlite3_vtab_cursor* base, sqlite3_context* ctx, int column) {
    const CursorState& state = cursor_state<CursorState>(base);
    if (column == kSketchesArgument) {
        result_argument(ctx, state.sketches);
        return SQLITE_OK;
    }
    if (column == kOptionsArgument) {
        result_argument(ctx, state.options);
        return SQLITE_OK;
    }
    const SequenceResult& r = state.rows[state.at];
    switch (column) {
        case kRank: sqlite3_result_int64(ctx, r.rank); break;
        case kClipId: sqlite3_result_int64(ctx, r.clip_id); break;
        case kStartFrame: sqlite3_result_int64(ctx, r.start_frame); break;
        case kEndFrame: sqlite3_result_int64(ctx, r.end_frame); break;
        case kFrames: result_text(ctx, frames_json(r.frames)); break;
        case kScore:
            if (std::isnan(r.score)) sqlite3_result_null(ctx);
            else sqlite3_result_double(ctx, r.score);
            break;
        case kMatchedParts: sqlite3_result_int(ctx, r.matched_parts); break;
        case kDurationSeconds: sqlite3_result_double(ctx, r.duration_s); break;
        default: sqlite3_result_null(ctx);
    }
    return SQLITE_OK;
}

int sequence_connect(sqlite3* db, void*, int, const char* const*, sqlite3_vtab** out, char** error) {
    return connect_search_table(db, kDeclaration, kName, out, error);
}

const sqlite3_module& sequence_module() {
    static const sqlite3_module module = [] {
        sqlite3_module m{};
        m.iVersion = 0;
        m.xCreate = nullptr;  // eponymous only: no CREATE VIRTUAL TABLE
        m.xConnect = sequence_connect;
        m.xBestIndex = sequence_best_index;
        m.xDisconnect = disconnect_search_table;
        m.xOpen = open_search_cursor<CursorState>;
        m.xClose = close_search_cursor<CursorState>;
        m.xFilter = sequence_filter;
        m.xNext = next_search_row<CursorState>;
        m.xEof = search_rows_done<CursorState>;
        m.xColumn = sequence_column;
        m.xRowid = search_row_id<CursorState>;
        return m;
    }();
    return module;
}

}  // namespace

int register_sketch_sequence(sqlite3* db) {
    return sqlite3_create_module_v2(db, "sketch_sequence", &sequence_module(), nullptr, nullptr);
}

}  // namespace posesketch
