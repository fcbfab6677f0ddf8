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

// SQLite sees only the leading C structs; the C++ state hangs off them.
struct SequenceTable {
    sqlite3_vtab base;
    SearchTableState* state;
};

struct SequenceCursor {
    sqlite3_vtab_cursor base;
    CursorState* state;
};

int sequence_connect(sqlite3* db, void*, int, const char* const*, sqlite3_vtab** out, char** error) {
    int rc = sqlite3_declare_vtab(db, kDeclaration);
    if (rc != SQLITE_OK) return rc;
    // It only reads the posesketch tables: safe wherever SQL may appear.
    sqlite3_vtab_config(db, SQLITE_VTAB_INNOCUOUS);
    auto* table = new (std::nothrow) SequenceTable{};
    if (!table) return SQLITE_NOMEM;
    table->state = new (std::nothrow) SearchTableState(db);
    if (!table->state) {
        delete table;
        *error = sqlite3_mprintf("sketch_sequence: out of memory");
        return SQLITE_NOMEM;
    }
    *out = &table->base;
    return SQLITE_OK;
}

int sequence_disconnect(sqlite3_vtab* vtab) {
    auto* table = reinterpret_cast<SequenceTable*>(vtab);
    delete table->state;  // finalizes the cached statements
    delete table;
    return SQLITE_OK;
}

int sequence_best_index(sqlite3_vtab* vtab, sqlite3_index_info* info) {
    // The seam for a clip_id filter (= and IN), as sketch_search takes it:
    // here, before the limit, once the allowed-clips piece is shared.
    static const SearchArguments arguments{
        kSketchesArgument, kOptionsArgument, kRank, kName,
        "the sketches argument is missing: call sketch_sequence(sketches_json [, options_json])"};
    return best_index_of_arguments(vtab, info, arguments);
}

int sequence_open(sqlite3_vtab*, sqlite3_vtab_cursor** out) {
    auto* cursor = new (std::nothrow) SequenceCursor{};
    if (!cursor) return SQLITE_NOMEM;
    cursor->state = new (std::nothrow) CursorState;
    if (!cursor->state) {
        delete cursor;
        return SQLITE_NOMEM;
    }
    *out = &cursor->base;
    return SQLITE_OK;
}

int sequence_close(sqlite3_vtab_cursor* base) {
    auto* cursor = reinterpret_cast<SequenceCursor*>(base);
    delete cursor->state;
    delete cursor;
    return SQLITE_OK;
}

int sequence_filter(sqlite3_vtab_cursor* base, int idx_num, const char*, int argc, sqlite3_value** argv) {
    auto* cursor = reinterpret_cast<SequenceCursor*>(base);
    CursorState& state = *cursor->state;
    state.rows.clear();
    state.at = 0;
    state.sketches.reset();
    state.options.reset();
    int next = 0;
    if ((idx_num & kHasDrawing) && next < argc) state.sketches = text_argument(argv[next++]);
    if ((idx_num & kHasOptions) && next < argc) state.options = text_argument(argv[next++]);
    if (!state.sketches) {
        set_table_error(base->pVtab, kName, "the sketches are NULL; pass a JSON array of 2 to 8 drawings");
        return SQLITE_ERROR;
    }
    auto* table = reinterpret_cast<SequenceTable*>(base->pVtab);
    return run_table_method(base->pVtab, kName, [&] {
        const SequenceOptions options = parse_sequence_options(state.options.value_or(""));
        const auto sketches = parse_sketches_json(*state.sketches, SketchParseOptions{options.search.canvas_coordinates});
        SearchTableState& connection = *table->state;
        AcquiredIndex acquired(connection.index());
        state.rows = search_sequence(sketches, options, connection.index().config(), connection.index().index(),
                                     connection.frames());
    });
}

int sequence_next(sqlite3_vtab_cursor* base) {
    ++reinterpret_cast<SequenceCursor*>(base)->state->at;
    return SQLITE_OK;
}

int sequence_eof(sqlite3_vtab_cursor* base) {
    const CursorState& state = *reinterpret_cast<SequenceCursor*>(base)->state;
    return state.at >= state.rows.size();
}

void result_text(sqlite3_context* ctx, const std::optional<std::string>& text) {
    if (text) sqlite3_result_text(ctx, text->c_str(), static_cast<int>(text->size()), SQLITE_TRANSIENT);
    else sqlite3_result_null(ctx);
}

std::string frames_json(const std::vector<long>& frames) {
    std::string json = "[";
    for (std::size_t i = 0; i < frames.size(); ++i) json += (i ? "," : "") + std::to_string(frames[i]);
    return json + "]";
}

int sequence_column(sqlite3_vtab_cursor* base, sqlite3_context* ctx, int column) {
    const CursorState& state = *reinterpret_cast<SequenceCursor*>(base)->state;
    if (column == kSketchesArgument) {
        result_text(ctx, state.sketches);
        return SQLITE_OK;
    }
    if (column == kOptionsArgument) {
        result_text(ctx, state.options);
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

int sequence_rowid(sqlite3_vtab_cursor* base, sqlite3_int64* out) {
    *out = static_cast<sqlite3_int64>(reinterpret_cast<SequenceCursor*>(base)->state->at) + 1;
    return SQLITE_OK;
}

const sqlite3_module& sequence_module() {
    static const sqlite3_module module = [] {
        sqlite3_module m{};
        m.iVersion = 0;
        m.xCreate = nullptr;  // eponymous only: no CREATE VIRTUAL TABLE
        m.xConnect = sequence_connect;
        m.xBestIndex = sequence_best_index;
        m.xDisconnect = sequence_disconnect;
        m.xOpen = sequence_open;
        m.xClose = sequence_close;
        m.xFilter = sequence_filter;
        m.xNext = sequence_next;
        m.xEof = sequence_eof;
        m.xColumn = sequence_column;
        m.xRowid = sequence_rowid;
        return m;
    }();
    return module;
}

}  // namespace

int register_sketch_sequence(sqlite3* db) {
    return sqlite3_create_module_v2(db, "sketch_sequence", &sequence_module(), nullptr, nullptr);
}

}  // namespace posesketch
