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

// idxNum bits: which arguments xFilter receives, in this order.
constexpr int kHasJoints = 1;
constexpr int kHasOptions = 2;
// and kClipIdEquals or kClipIdIn (clip_id_filter.h)

struct ClipInfo {
    double frame_time = 0.0;
    UpAxis up = UpAxis::y;
};

class SqlFrames : public FrameSource {
public:
    SqlFrames(Statement& frames, Statement& clip) : frames_(frames), clip_(clip) {}

    void frames(std::int64_t clip_id, long start_frame, long end_frame, std::vector<BoneFrame>& out) override {
        frames_.reset();
        frames_.bind(1, clip_id).bind(2, static_cast<std::int64_t>(start_frame)).bind(3, static_cast<std::int64_t>(end_frame));
        long expected = start_frame;
        while (frames_.step()) {
            // A gap would shift every later frame onto the wrong number.
            if (frames_.column_int64(0) != expected) {
                frames_.reset();
                throw InconsistentIndex("frame vectors of clip " + std::to_string(clip_id) + " lack frame " +
                                        std::to_string(expected));
            }
            out.push_back(decode_vectors(frames_.column_blob(1), frames_.column_bytes(1)));
            ++expected;
        }
    }
    double frame_time(std::int64_t clip_id) override { return info(clip_id).frame_time; }
    UpAxis up_axis(std::int64_t clip_id) override { return info(clip_id).up; }

    const ClipInfo& info(std::int64_t clip_id) {
        auto it = clips_.find(clip_id);
        if (it != clips_.end()) return it->second;
        clip_.reset();
        clip_.bind(1, clip_id);
        if (!clip_.step())
            throw InconsistentIndex("clip " + std::to_string(clip_id) + " has segments but no row in clips");
        ClipInfo info;
        info.frame_time = clip_.column_double(0);
        const std::string up = clip_.column_text(1);
        clip_.reset();
        if (up == "z") info.up = UpAxis::z;
        else if (up != "y")
            throw std::runtime_error("clip " + std::to_string(clip_id) + " has an unknown up axis " + quoted_excerpt(up));
        if (!(info.frame_time > 0.0 && std::isfinite(info.frame_time)))
            throw std::runtime_error("clip " + std::to_string(clip_id) + " has frame_time " +
                                     std::to_string(info.frame_time) + " (a positive number of seconds)");
        return clips_.emplace(clip_id, info).first->second;
    }

    void forget_clips() { clips_.clear(); }

private:
    Statement& frames_;
    Statement& clip_;
    std::unordered_map<std::int64_t, ClipInfo> clips_;
};

// What the connection keeps between searches: the segments in memory
// (segment_index_cache.h), the clips' details and the lookup statements.
class SearchTableState {
public:
    explicit SearchTableState(sqlite3* db) : db_(db), index_(db) {}

    SegmentIndexCache& index() { return index_; }

    // Prepared on the first search rather than at connect time: the schema
    // may only be created (by the first import) after the extension loads.
    // Call with the index acquired: clip details older than it are dropped.
    SqlFrames& frames() {
        // Each one separately: a failure (a table missing) leaves the others for the next try.
        if (!frames_statement_)
            frames_statement_.emplace(db_, sql::kVectorsOfClipBetween, true);
        if (!clip_statement_)
            clip_statement_.emplace(db_, sql::kClipTimeAndUpAxis, true);
        if (!frames_) frames_.emplace(*frames_statement_, *clip_statement_);
        if (frames_generation_ != index_.generation()) {
            frames_->forget_clips();
            frames_generation_ = index_.generation();
        }
        return *frames_;
    }

private:
    sqlite3* db_;
    SegmentIndexCache index_;
    std::optional<Statement> frames_statement_, clip_statement_;
    std::optional<SqlFrames> frames_;
    std::uint64_t frames_generation_ = 0;
};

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

// SQLite sees only the leading C structs; the C++ state hangs off them.
struct SearchTable {
    sqlite3_vtab base;
    SearchTableState* state;
};

struct SearchCursor {
    sqlite3_vtab_cursor base;
    CursorState* state;
};

constexpr const char* kName = "sketch_search";

int search_connect(sqlite3* db, void*, int, const char* const*, sqlite3_vtab** out, char** error) {
    int rc = sqlite3_declare_vtab(db, kDeclaration);
    if (rc != SQLITE_OK) return rc;
    // It only reads the posesketch tables: safe wherever SQL may appear.
    sqlite3_vtab_config(db, SQLITE_VTAB_INNOCUOUS);
    auto* table = new (std::nothrow) SearchTable{};
    if (!table) return SQLITE_NOMEM;
    table->state = new (std::nothrow) SearchTableState(db);
    if (!table->state) {
        delete table;
        *error = sqlite3_mprintf("sketch_search: out of memory");
        return SQLITE_NOMEM;
    }
    *out = &table->base;
    return SQLITE_OK;
}

int search_disconnect(sqlite3_vtab* vtab) {
    auto* table = reinterpret_cast<SearchTable*>(vtab);
    delete table->state;  // finalizes the cached statements
    delete table;
    return SQLITE_OK;
}

int search_best_index(sqlite3_vtab* vtab, sqlite3_index_info* info) {
    int joints = -1, options = -1;
    int unusable = 0;
    bool joints_mentioned = false;
    for (int i = 0; i < info->nConstraint; ++i) {
        const auto& c = info->aConstraint[i];
        if (c.iColumn != kJointsArgument && c.iColumn != kOptionsArgument) continue;
        const int bit = c.iColumn == kJointsArgument ? kHasJoints : kHasOptions;
        if (c.iColumn == kJointsArgument && c.op == SQLITE_INDEX_CONSTRAINT_EQ) joints_mentioned = true;
        if (!c.usable) {
            unusable |= bit;
        } else if (c.op == SQLITE_INDEX_CONSTRAINT_EQ) {
            (bit == kHasJoints ? joints : options) = i;
        }
    }
    if (!joints_mentioned) {
        set_table_error(vtab, kName, "the sketch argument is missing: call sketch_search(joints_json [, options_json])");
        return SQLITE_ERROR;
    }
    const int given = (joints >= 0 ? kHasJoints : 0) | (options >= 0 ? kHasOptions : 0);
    // An argument that depends on a table not yet in the loop: tell the
    // planner this plan cannot work so that it puts that table first.
    if (unusable & ~given) return SQLITE_CONSTRAINT;

    // The first usable clip_id = (or IN) constraint filters the search.
    const int clip = clip_id_constraint(info, kClipId);
    int next_argument = 1;
    for (int i : {joints, options, clip}) {
        if (i < 0) continue;
        info->aConstraintUsage[i].argvIndex = next_argument++;
        info->aConstraintUsage[i].omit = 1;
    }
    int filter = 0;
    // An IN list comes whole to one xFilter rather than one value a call.
    if (clip >= 0) filter = clip_id_filter_kind(info, clip);
    info->idxNum = given | filter;
    // One search per call, returning up to `limit` (default 100) rows.
    info->estimatedCost = 10000.0;
    info->estimatedRows = 100;
    if (info->nOrderBy == 1 && info->aOrderBy[0].iColumn == kRank && !info->aOrderBy[0].desc)
        info->orderByConsumed = 1;
    return SQLITE_OK;
}

int search_open(sqlite3_vtab*, sqlite3_vtab_cursor** out) {
    auto* cursor = new (std::nothrow) SearchCursor{};
    if (!cursor) return SQLITE_NOMEM;
    cursor->state = new (std::nothrow) CursorState;
    if (!cursor->state) {
        delete cursor;
        return SQLITE_NOMEM;
    }
    *out = &cursor->base;
    return SQLITE_OK;
}

int search_close(sqlite3_vtab_cursor* base) {
    auto* cursor = reinterpret_cast<SearchCursor*>(base);
    delete cursor->state;
    delete cursor;
    return SQLITE_OK;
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
    auto* cursor = reinterpret_cast<SearchCursor*>(base);
    CursorState& state = *cursor->state;
    state.rows.clear();
    state.at = 0;
    state.joints.reset();
    state.options.reset();
    state.drawing.reset();
    int next = 0;
    if ((idx_num & kHasJoints) && next < argc) state.joints = text_argument(argv[next++]);
    if ((idx_num & kHasOptions) && next < argc) state.options = text_argument(argv[next++]);
    AllowedClips allowed;
    if ((idx_num & (kClipIdEquals | kClipIdIn)) && next < argc) {
        const int rc = read_allowed_clips(argv[next++], idx_num & (kClipIdEquals | kClipIdIn), allowed);
        if (rc != SQLITE_OK) return rc;
    }
    // A NULL sketch is an error, not "no rows": an empty answer would read as
    // "nothing matches" (a lateral join over a table with a missing drawing).
    if (!state.joints) {
        set_table_error(base->pVtab, kName, "the sketch is NULL; pass a JSON object of joints");
        return SQLITE_ERROR;
    }

    auto* table = reinterpret_cast<SearchTable*>(base->pVtab);
    return run_table_method(base->pVtab, kName, [&] {
        const SearchOptions options = parse_search_options(state.options.value_or(""));
        const Sketch sketch = parse_sketch_json(*state.joints, SketchParseOptions{options.canvas_coordinates});
        state.drawing.emplace(sketch);
        state.rows = run_search(*table->state, sketch, options, allowed);
    });
}

int search_next(sqlite3_vtab_cursor* base) {
    ++reinterpret_cast<SearchCursor*>(base)->state->at;
    return SQLITE_OK;
}

int search_eof(sqlite3_vtab_cursor* base) {
    const CursorState& state = *reinterpret_cast<SearchCursor*>(base)->state;
    return state.at >= state.rows.size();
}

void result_text(sqlite3_context* ctx, const std::optional<std::string>& text) {
    if (text) sqlite3_result_text(ctx, text->c_str(), static_cast<int>(text->size()), SQLITE_TRANSIENT);
    else sqlite3_result_null(ctx);
}

int search_column(sqlite3_vtab_cursor* base, sqlite3_context* ctx, int column) {
    CursorState& state = *reinterpret_cast<SearchCursor*>(base)->state;
    if (column == kJointsArgument) {
        result_text(ctx, state.joints);
        return SQLITE_OK;
    }
    if (column == kOptionsArgument) {
        result_text(ctx, state.options);
        return SQLITE_OK;
    }
    ResultRow& row = state.rows[state.at];
    if ((column == kScore || column == kBestFrame) && !row.scored) {
        try {
            score_row(*reinterpret_cast<SearchTable*>(base->pVtab)->state, *state.drawing, row);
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

int search_rowid(sqlite3_vtab_cursor* base, sqlite3_int64* out) {
    *out = static_cast<sqlite3_int64>(reinterpret_cast<SearchCursor*>(base)->state->at) + 1;
    return SQLITE_OK;
}

const sqlite3_module& search_module() {
    static const sqlite3_module module = [] {
        sqlite3_module m{};
        m.iVersion = 0;
        m.xCreate = nullptr;  // eponymous only: no CREATE VIRTUAL TABLE
        m.xConnect = search_connect;
        m.xBestIndex = search_best_index;
        m.xDisconnect = search_disconnect;
        m.xDestroy = nullptr;
        m.xOpen = search_open;
        m.xClose = search_close;
        m.xFilter = search_filter;
        m.xNext = search_next;
        m.xEof = search_eof;
        m.xColumn = search_column;
        m.xRowid = search_rowid;
        return m;
    }();
    return module;
}

}  // namespace

int register_sketch_search(sqlite3* db) {
    return sqlite3_create_module_v2(db, "sketch_search", &search_module(), nullptr, nullptr);
}

}  // namespace posesketch
