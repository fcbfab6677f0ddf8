// What the two search tables (sketch_search, sketch_sequence) share: their
// virtual-table plumbing (connect, cursors, rows walked in order), their
// xBestIndex over two hidden argument columns, and what a connection keeps
// between searches: the segments in memory (segment_index_cache.h), the
// clips' details and the statements that read frame vectors, prepared once
// per connection.
#pragma once

#include <cstdint>
#include <new>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "features/body_frame.h"
#include "query/allowed_clips.h"
#include "query/search_options.h"
#include "segment_index_cache.h"
#include "sqlite_api.h"
#include "statement.h"

namespace posesketch {

// A search table's two hidden argument columns: the drawing(s), required,
// and the options. xFilter receives the given ones in this order; idxNum
// says which (the bits below).
struct SearchArguments {
    int drawing_column;
    int options_column;
    int clip_id_column;  // its = or IN constraint filters the search (clip_id_filter.h)
    int rank_column;  // ORDER BY it ascending is consumed
    const char* name;  // the table's, for messages
    std::string missing;  // the message when the drawing argument is missing
};
constexpr int kHasDrawing = 1;
constexpr int kHasOptions = 2;

// xBestIndex: = constraints on the argument columns are taken, and the first
// usable clip_id = or IN constraint as the third argument (idxNum
// kClipIdEquals or kClipIdIn: read_search_arguments reads it). Without
// the drawing the statement fails with `missing`. A constraint that is not
// usable (it depends on a table not yet in the loop: the lateral form
// FROM t, sketch_search(t.joints)) answers SQLITE_CONSTRAINT, so that the
// planner puts that table first. One search a call: cost 10,000, 100 rows.
int best_index_of_arguments(sqlite3_vtab* vtab, sqlite3_index_info* info, const SearchArguments& arguments);

// xFilter's arguments, as best_index_of_arguments asked for them: the
// drawing and options texts (nullopt when not given or NULL) and the clips
// allowed. Returns an SQLite error code from reading an IN list, else SQLITE_OK.
int read_search_arguments(int idx_num, int argc, sqlite3_value** argv, std::optional<std::string>& drawing,
                          std::optional<std::string>& options, AllowedClips& allowed);

struct ClipInfo {
    double frame_time = 0.0;
    UpAxis up = UpAxis::y;
};

// The core's FrameSource over the frame_vectors and clips tables.
class SqlFrames : public FrameSource {
public:
    SqlFrames(Statement& frames, Statement& clip) : frames_(frames), clip_(clip) {}

    // Throws InconsistentIndex when a frame of the range has no vectors.
    void frames(std::int64_t clip_id, long start_frame, long end_frame, std::vector<BoneFrame>& out) override;
    double frame_time(std::int64_t clip_id) override { return info(clip_id).frame_time; }
    UpAxis up_axis(std::int64_t clip_id) override { return info(clip_id).up; }

    // Read once per clip and kept until forget_clips().
    const ClipInfo& info(std::int64_t clip_id);
    void forget_clips() { clips_.clear(); }

private:
    Statement& frames_;
    Statement& clip_;
    std::unordered_map<std::int64_t, ClipInfo> clips_;
};

class SearchTableState {
public:
    explicit SearchTableState(sqlite3* db) : db_(db), index_(db) {}

    SegmentIndexCache& index() { return index_; }

    // Prepared on the first search rather than at connect time: the schema
    // may only be created (by the first import) after the extension loads.
    // Call with the index acquired: clip details older than it are dropped.
    SqlFrames& frames();

private:
    sqlite3* db_;
    SegmentIndexCache index_;
    std::optional<Statement> frames_statement_, clip_statement_;
    std::optional<SqlFrames> frames_;
    std::uint64_t frames_generation_ = 0;
};

// SQLite sees only the leading C structs; the C++ state hangs off them.
struct SearchTable {
    sqlite3_vtab base;
    SearchTableState* state;
};

template <class State>
struct SearchCursor {
    sqlite3_vtab_cursor base;
    State* state;
};

inline SearchTableState& table_state(sqlite3_vtab* vtab) { return *reinterpret_cast<SearchTable*>(vtab)->state; }

template <class State>
State& cursor_state(sqlite3_vtab_cursor* cursor) {
    return *reinterpret_cast<SearchCursor<State>*>(cursor)->state;
}

// xConnect: declares the table, marks it innocuous (it only reads the
// posesketch tables: safe wherever SQL may appear) and gives it a
// SearchTableState; xDisconnect frees it (and its statements).
int connect_search_table(sqlite3* db, const char* declaration, const char* name, sqlite3_vtab** out, char** error);
int disconnect_search_table(sqlite3_vtab* vtab);

// xOpen, xClose, xNext, xEof and xRowid of a cursor whose State holds the
// materialised `rows` and the one it is `at`.
template <class State>
int open_search_cursor(sqlite3_vtab*, sqlite3_vtab_cursor** out) {
    auto* cursor = new (std::nothrow) SearchCursor<State>{};
    if (!cursor) return SQLITE_NOMEM;
    cursor->state = new (std::nothrow) State;
    if (!cursor->state) {
        delete cursor;
        return SQLITE_NOMEM;
    }
    *out = &cursor->base;
    return SQLITE_OK;
}

template <class State>
int close_search_cursor(sqlite3_vtab_cursor* base) {
    auto* cursor = reinterpret_cast<SearchCursor<State>*>(base);
    delete cursor->state;
    delete cursor;
    return SQLITE_OK;
}

template <class State>
int next_search_row(sqlite3_vtab_cursor* base) {
    ++cursor_state<State>(base).at;
    return SQLITE_OK;
}

template <class State>
int search_rows_done(sqlite3_vtab_cursor* base) {
    const State& state = cursor_state<State>(base);
    return state.at >= state.rows.size();
}

template <class State>
int search_row_id(sqlite3_vtab_cursor* base, sqlite3_int64* out) {
    *out = static_cast<sqlite3_int64>(cursor_state<State>(base).at) + 1;
    return SQLITE_OK;
}

// An argument column's value: the text given, or NULL.
void result_argument(sqlite3_context* ctx, const std::optional<std::string>& text);

}  // namespace posesketch
