// sketch_search(joints_json [, options_json]): the search of METHOD §5 as a
// table-valued function, an eponymous-only virtual table whose two hidden
// columns take the arguments (the design of SQLite's generate_series).
//
//   SELECT * FROM sketch_search(?);
//   SELECT s.rank, c.name FROM sketch_search(?, '{"limit": 10}') AS s JOIN clips AS c USING (clip_id);
//   SELECT q.id, s.* FROM sketches AS q, sketch_search(q.joints) AS s;
//   SELECT * FROM sketch_search(?) WHERE clip_id IN (SELECT clip_id FROM my_takes WHERE ...);
//
// A constraint clip_id = ? or clip_id IN (...) is taken by the search
// (xBestIndex; an IN list all at once through sqlite3_vtab_in) and applied
// while it selects, so that `limit` counts only those clips.
//
// A NULL or bad sketch is an SQL error naming the problem, never an empty
// answer that would read as "no match". Each call runs the whole search in xFilter and
// the cursor walks the ranked results. The segments are read into memory on
// the first search of a connection and again only after the database changed
// (segment_index_cache.h); the statements are prepared once per connection
// and kept in the table object. With the paper ranking, score and best_frame
// are computed when a row's column is first read.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "base/excerpt.h"
#include "clip_id_filter.h"
#include "database.h"
#include "features/frame_encoding.h"
#include "index/inconsistent_index.h"
#include "query/closest_frame.h"
#include "query/search.h"
#include "query/shape_score.h"
#include "query/sketch.h"
#include "search_table.h"
#include "segment_index_cache.h"
#include "sql_text.h"
#include "sql_translation.h"
#include "sqlite_api.h"
#include "statement.h"

namespace posesketch {
namespace {

enum Column {
    kRank, kClipId, kStartFrame, kEndFrame, kFrameCount, kStartSeconds, kDurationSeconds,
    kMatchedParts, kParts, kFrequency, kScore, kBestFrame, kMirrored, kIncompleteParts,
    kJointsArgument, kOptionsArgument,
};

constexpr const char* kDeclaration =
    "CREATE TABLE x(rank INTEGER, clip_id INTEGER, start_frame INTEGER, end_frame INTEGER, "
    "frame_count INTEGER, start_s REAL, duration_s REAL, matched_parts INTEGER, parts TEXT, "
    "frequency INTEGER, score REAL, best_frame INTEGER, mirrored INTEGER, incomplete_parts TEXT, "
    "joints_json HIDDEN, options HIDDEN)";

// idxNum: kHasDrawing, kHasOptions (search_table.h), and kClipIdEquals or
// kClipIdIn (clip_id_filter.h).

struct ResultRow {
    SearchResult result;
    double frame_time;
    bool scored;  // score and best_frame are final
};

struct CursorState {
    std::vector<ResultRow> rows;
    std::size_t at = 0;
    std::optional<std::string> joints, options;  // the arguments, for the hidden columns
    std::optional<DrawingCells> drawing;  // the sketch's, for scoring rows on demand
};

constexpr const char* kName = "sketch_search";

int search_connect(sqlite3* db, void*, int, const char* const*, sqlite3_vtab** out, char** error) {
    return connect_search_table(db, kDeclaration, kName, out, error);
}

int search_best_index(sqlite3_vtab* vtab, sqlite3_index_info* info) {
    static const SearchArguments arguments{
        kJointsArgument, kOptionsArgument, kClipId, kRank, kName,
        "the sketch argument is missing: call sketch_search(joints_json [, options_json])"};
    return best_index_of_arguments(vtab, info, arguments);
}

// The paper ranking does not need the shape score, so a row is scored only
// when its score or best_frame column is read; from the index's direction
// cells, so that it reads frame vectors only for a clip the index holds no
// cells of.
std::vector<ResultRow> run_search(SearchTableState& table, const Sketch& sketch, const SearchOptions& options,
                                  const AllowedClips& allowed) {
    AcquiredIndex acquired(table.index());
    SqlFrames& frames = table.frames();
    const bool shape = options.rank == RankMode::shape;
    std::vector<ResultRow> rows;
    for (auto& r : search(sketch, options, table.index().config(), table.index().index(),
                          shape ? &frames : nullptr, nullptr, allowed)) {
        const double frame_time = frames.frame_time(r.clip_id);
        rows.push_back({std::move(r), frame_time, shape});
    }
    return rows;
}

void score_row(SearchTableState& table, const DrawingCells& drawing, ResultRow& row) {
    SearchResult& r = row.result;
    AcquiredIndex acquired(table.index());
    SqlFrames& frames = table.frames();
    std::vector<BoneFrame> buffer;
    const ShapeFit fit =
        closest_frame(drawing, table.index().index(), frames, r.clip_id, r.start_frame, r.end_frame, buffer);
    r.score = fit.score;
    r.best_frame = fit.best_frame;
    row.scored = true;
}

int search_filter(sqlite3_vtab_cursor* base, int idx_num, const char*, int argc, sqlite3_value** argv) {
    CursorState& state = cursor_state<CursorState>(base);
    state.rows.clear();
    state.at = 0;
    state.joints.reset();
    state.options.reset();
    state.drawing.reset();
    AllowedClips allowed;
    const int rc = read_search_arguments(idx_num, argc, argv, state.joints, state.options, allowed);
    if (rc != SQLITE_OK) return rc;
    // A NULL sketch is an error, not "no rows": an empty answer would read as
    // "nothing matches" (a lateral join over a table with a missing drawing).
    if (!state.joints) {
        set_table_error(base->pVtab, kName, "the sketch is NULL; pass a JSON object of joints");
        return SQLITE_ERROR;
    }

    SearchTableState& table = table_state(base->pVtab);
    return run_table_method(base->pVtab, kName, [&] {
        const SearchOptions options = parse_search_options(state.options.value_or(""));
        const Sketch sketch = parse_sketch_json(*state.joints, SketchParseOptions{options.canvas_coordinates});
        state.drawing.emplace(sketch);
        state.rows = run_search(table, sketch, options, allowed);
    });
}

int search_column(sqlite3_vtab_cursor* base, sqlite3_context* ctx, int column) {
    CursorState& state = cursor_state<CursorState>(base);
    if (column == kJointsArgument) {
        result_argument(ctx, state.joints);
        return SQLITE_OK;
    }
    if (column == kOptionsArgument) {
        result_argument(ctx, state.options);
        return SQLITE_OK;
    }
    ResultRow& row = state.rows[state.at];
    if ((column == kScore || column == kBestFrame) && !row.scored) {
        try {
            score_row(table_state(base->pVtab), *state.drawing, row);
        } catch (...) {
            std::string message;
            const int code = sqlite_code_of_current_exception(message);
            if (code == SQLITE_NOMEM) sqlite3_result_error_nomem(ctx);
            else result_error(ctx, kName, message);
            return code;
        }
    }
    const SearchResult& r = row.result;
    const long frame_count = r.end_frame - r.start_frame + 1;
    switch (column) {
        case kRank: sqlite3_result_int64(ctx, r.rank); break;
        case kClipId: sqlite3_result_int64(ctx, r.clip_id); break;
        case kStartFrame: sqlite3_result_int64(ctx, r.start_frame); break;
        case kEndFrame: sqlite3_result_int64(ctx, r.end_frame); break;
        case kFrameCount: sqlite3_result_int64(ctx, frame_count); break;
        case kStartSeconds: sqlite3_result_double(ctx, r.start_frame * row.frame_time); break;
        case kDurationSeconds: sqlite3_result_double(ctx, frame_count * row.frame_time); break;
        case kMatchedParts: sqlite3_result_int(ctx, r.matched_parts); break;
        case kParts: sqlite3_result_text(ctx, r.parts.c_str(), static_cast<int>(r.parts.size()), SQLITE_TRANSIENT); break;
        case kFrequency: sqlite3_result_int64(ctx, r.frequency); break;
        case kScore:
            if (std::isnan(r.score)) sqlite3_result_null(ctx);
            else sqlite3_result_double(ctx, r.score);
            break;
        case kBestFrame: sqlite3_result_int64(ctx, r.best_frame); break;
        case kMirrored: sqlite3_result_int(ctx, r.mirrored ? 1 : 0); break;
        case kIncompleteParts:
            sqlite3_result_text(ctx, r.incomplete.c_str(), static_cast<int>(r.incomplete.size()), SQLITE_TRANSIENT);
            break;
        default: sqlite3_result_null(ctx);
    }
    return SQLITE_OK;
}

const sqlite3_module& search_module() {
    static const sqlite3_module module = [] {
        sqlite3_module m{};
        m.iVersion = 0;
        m.xCreate = nullptr;  // eponymous only: no CREATE VIRTUAL TABLE
        m.xConnect = search_connect;
        m.xBestIndex = search_best_index;
        m.xDisconnect = disconnect_search_table;
        m.xDestroy = nullptr;
        m.xOpen = open_search_cursor<CursorState>;
        m.xClose = close_search_cursor<CursorState>;
        m.xFilter = search_filter;
        m.xNext = next_search_row<CursorState>;
        m.xEof = search_rows_done<CursorState>;
        m.xColumn = search_column;
        m.xRowid = search_row_id<CursorState>;
        return m;
    }();
    return module;
}

}  // namespace

int register_sketch_search(sqlite3* db) {
    return sqlite3_create_module_v2(db, "sketch_search", &search_module(), nullptr, nullptr);
}

}  // namespace posesketch
