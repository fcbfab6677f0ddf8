// Frame vectors and clip details as a search reads them (search_table.h).
#include "search_table.h"

#include <cmath>
#include <new>
#include <stdexcept>
#include <string>

#include "base/excerpt.h"
#include "clip_id_filter.h"
#include "features/frame_encoding.h"
#include "index/inconsistent_index.h"
#include "sql_text.h"
#include "sql_translation.h"

namespace posesketch {

void SqlFrames::frames(std::int64_t clip_id, long start_frame, long end_frame, std::vector<BoneFrame>& out) {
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

const ClipInfo& SqlFrames::info(std::int64_t clip_id) {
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

int best_index_of_arguments(sqlite3_vtab* vtab, sqlite3_index_info* info, const SearchArguments& arguments) {
    int drawing = -1, options = -1;
    int unusable = 0;
    bool drawing_mentioned = false;
    for (int i = 0; i < info->nConstraint; ++i) {
        const auto& c = info->aConstraint[i];
        if (c.iColumn != arguments.drawing_column && c.iColumn != arguments.options_column) continue;
        const int bit = c.iColumn == arguments.drawing_column ? kHasDrawing : kHasOptions;
        if (c.iColumn == arguments.drawing_column && c.op == SQLITE_INDEX_CONSTRAINT_EQ) drawing_mentioned = true;
        if (!c.usable) {
            unusable |= bit;
        } else if (c.op == SQLITE_INDEX_CONSTRAINT_EQ) {
            (bit == kHasDrawing ? drawing : options) = i;
        }
    }
    if (!drawing_mentioned) {
        set_table_error(vtab, arguments.name, arguments.missing);
        return SQLITE_ERROR;
    }
    const int given = (drawing >= 0 ? kHasDrawing : 0) | (options >= 0 ? kHasOptions : 0);
    // An argument that depends on a table not yet in the loop: tell the
    // planner this plan cannot work so that it puts that table first.
    if (unusable & ~given) return SQLITE_CONSTRAINT;

    // The first usable clip_id = (or IN) constraint filters the search.
    const int clip = clip_id_constraint(info, arguments.clip_id_column);
    int next_argument = 1;
    for (int i : {drawing, options, clip}) {
        if (i < 0) continue;
        info->aConstraintUsage[i].argvIndex = next_argument++;
        info->aConstraintUsage[i].omit = 1;
    }
    // An IN list comes whole to one xFilter rather than one value a call.
    info->idxNum = given | (clip >= 0 ? clip_id_filter_kind(info, clip) : 0);
    // One search per call, returning up to `limit` (default 100) rows.
    info->estimatedCost = 10000.0;
    info->estimatedRows = 100;
    if (info->nOrderBy == 1 && info->aOrderBy[0].iColumn == arguments.rank_column && !info->aOrderBy[0].desc)
        info->orderByConsumed = 1;
    return SQLITE_OK;
}

int connect_search_table(sqlite3* db, const char* declaration, const char* name, sqlite3_vtab** out, char** error) {
    int rc = sqlite3_declare_vtab(db, declaration);
    if (rc != SQLITE_OK) return rc;
    sqlite3_vtab_config(db, SQLITE_VTAB_INNOCUOUS);
    auto* table = new (std::nothrow) SearchTable{};
    if (!table) return SQLITE_NOMEM;
    table->state = new (std::nothrow) SearchTableState(db);
    if (!table->state) {
        delete table;
        *error = sqlite3_mprintf("%s: out of memory", name);
        return SQLITE_NOMEM;
    }
    *out = &table->base;
    return SQLITE_OK;
}

int disconnect_search_table(sqlite3_vtab* vtab) {
    auto* table = reinterpret_cast<SearchTable*>(vtab);
    delete table->state;  // finalizes the cached statements
    delete table;
    return SQLITE_OK;
}

int read_search_arguments(int idx_num, int argc, sqlite3_value** argv, std::optional<std::string>& drawing,
                          std::optional<std::string>& options, AllowedClips& allowed) {
    int next = 0;
    if ((idx_num & kHasDrawing) && next < argc) drawing = text_argument(argv[next++]);
    if ((idx_num & kHasOptions) && next < argc) options = text_argument(argv[next++]);
    if ((idx_num & (kClipIdEquals | kClipIdIn)) && next < argc)
        return read_allowed_clips(argv[next++], idx_num & (kClipIdEquals | kClipIdIn), allowed);
    return SQLITE_OK;
}

void result_argument(sqlite3_context* ctx, const std::optional<std::string>& text) {
    if (text) sqlite3_result_text(ctx, text->c_str(), static_cast<int>(text->size()), SQLITE_TRANSIENT);
    else sqlite3_result_null(ctx);
}

SqlFrames& SearchTableState::frames() {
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

}  // namespace posesketch
