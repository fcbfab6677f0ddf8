// sketch_search over a database made by posesketch-load, through libsqlite3
// with the extension registered statically (posesketch_sqlite, SQLITE_CORE).
#include <sqlite3.h>

#include <memory>
#include <stdexcept>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "search_backend.h"

extern "C" int sqlite3_posesketch_init(sqlite3* db, char** error_message,
                                       const sqlite3_api_routines* api);

namespace posesketch::quality {
namespace {

class SqlBackend final : public SearchBackend {
public:
    // Without map_clips only the settings are read.
    SqlBackend(const Corpus& corpus, const std::string& db_path, bool map_clips = true)
        : path_(db_path) {
        const int opened = sqlite3_open_v2(db_path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr);
        // Owned from here on, so that a throw below still closes it.
        connection_.reset(db_);
        if (opened != SQLITE_OK) fail("cannot open");
        char* message = nullptr;
        if (sqlite3_posesketch_init(db_, &message, nullptr) != SQLITE_OK) {
            const std::string text = message ? message : sqlite3_errmsg(db_);
            sqlite3_free(message);
            throw std::runtime_error(path_ + ": cannot register the extension: " + text);
        }

        sqlite3_stmt* meta = prepare("SELECT value FROM posesketch_meta WHERE key = 'index_config'");
        if (sqlite3_step(meta) != SQLITE_ROW) {
            sqlite3_finalize(meta);
            throw std::runtime_error(path_ + ": no index_config in posesketch_meta (not indexed?)");
        }
        config_ = apply_index_config_json(IndexConfig{},
                                          reinterpret_cast<const char*>(sqlite3_column_text(meta, 0)));
        sqlite3_finalize(meta);
        if (!map_clips) return;

        std::unordered_map<std::string, int> by_digest;
        for (int c = 0; c < static_cast<int>(corpus.clips.size()); ++c) by_digest[corpus.clips[c].sha256] = c;
        sqlite3_stmt* clips = prepare("SELECT clip_id, sha256 FROM clips");
        int rc;
        while ((rc = sqlite3_step(clips)) == SQLITE_ROW) {
            const std::string digest = reinterpret_cast<const char*>(sqlite3_column_text(clips, 1));
            const auto it = by_digest.find(digest);
            if (it == by_digest.end()) {
                sqlite3_finalize(clips);
                throw std::runtime_error(path_ + ": holds a clip (sha256 " + digest +
                                         ") that is not in the corpus; rebuild the database");
            }
            corpus_index_[sqlite3_column_int64(clips, 0)] = it->second;
        }
        sqlite3_finalize(clips);
        if (rc != SQLITE_DONE) fail("reading clips");
        if (corpus_index_.size() != corpus.clips.size())
            throw std::runtime_error(path_ + ": holds " + std::to_string(corpus_index_.size()) +
                                     " clips, the corpus " + std::to_string(corpus.clips.size()) +
                                     "; rebuild the database");

        // A build without the mirrored column reads every result as unmirrored.
        if (sqlite3_prepare_v2(db_,
                               "SELECT clip_id, start_frame, end_frame, matched_parts, best_frame, mirrored, score "
                               "FROM sketch_search(?1, ?2) ORDER BY rank",
                               -1, &search_, nullptr) != SQLITE_OK) {
            sqlite3_finalize(search_);
            search_ = prepare(
                "SELECT clip_id, start_frame, end_frame, matched_parts, best_frame, 0, score "
                "FROM sketch_search(?1, ?2) ORDER BY rank");
        }
        sequence_ = prepare(
            "SELECT clip_id, start_frame, end_frame, frames FROM sketch_sequence(?1, ?2) ORDER BY rank");
    }

    ~SqlBackend() override {
        sqlite3_finalize(search_);
        sqlite3_finalize(sequence_);
    }

    std::vector<RankedResult> search(const DrawnQuery& query, const std::string& options_json) override {
        sqlite3_reset(search_);
        sqlite3_bind_text(search_, 1, query.joints_json.c_str(), -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(search_, 2, options_json.c_str(), -1, SQLITE_TRANSIENT);
        std::vector<RankedResult> out;
        int rc;
        while ((rc = sqlite3_step(search_)) == SQLITE_ROW) {
            RankedResult r;
            const auto it = corpus_index_.find(sqlite3_column_int64(search_, 0));
            if (it == corpus_index_.end()) fail("sketch_search returned an unknown clip_id");
            r.clip = it->second;
            r.start_frame = static_cast<long>(sqlite3_column_int64(search_, 1));
            r.end_frame = static_cast<long>(sqlite3_column_int64(search_, 2));
            r.matched_parts = sqlite3_column_int(search_, 3);
            r.best_frame = static_cast<long>(sqlite3_column_int64(search_, 4));
            r.mirrored = sqlite3_column_int(search_, 5) != 0;
            r.score = sqlite3_column_double(search_, 6);
            out.push_back(r);
        }
        if (rc != SQLITE_DONE) fail("sketch_search");
        return out;
    }

    std::vector<SequenceMatch> sequence(const std::vector<DrawnQuery>& drawings,
                                        const std::string& options_json) override {
        std::string sketches = "[";
        for (std::size_t i = 0; i < drawings.size(); ++i) sketches += (i ? "," : "") + drawings[i].joints_json;
        sketches += "]";
        sqlite3_reset(sequence_);
        sqlite3_bind_text(sequence_, 1, sketches.c_str(), -1, SQLITE_TRANSIENT);
        sqlite3_bind_text(sequence_, 2, options_json.c_str(), -1, SQLITE_TRANSIENT);
        std::vector<SequenceMatch> out;
        int rc;
        while ((rc = sqlite3_step(sequence_)) == SQLITE_ROW) {
            SequenceMatch m;
            const auto it = corpus_index_.find(sqlite3_column_int64(sequence_, 0));
            if (it == corpus_index_.end()) fail("sketch_sequence returned an unknown clip_id");
            m.clip = it->second;
            m.start_frame = static_cast<long>(sqlite3_column_int64(sequence_, 1));
            m.end_frame = static_cast<long>(sqlite3_column_int64(sequence_, 2));
            for (const auto& f : nlohmann::json::parse(reinterpret_cast<const char*>(sqlite3_column_text(sequence_, 3))))
                m.frames.push_back(f.get<long>());
            out.push_back(std::move(m));
        }
        if (rc != SQLITE_DONE) fail("sketch_sequence");
        return out;
    }

    const IndexConfig& index_config() const override { return config_; }
    std::string description() const override { return "sketch_search on " + path_; }

private:
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error(path_ + ": " + what + ": " + (db_ ? sqlite3_errmsg(db_) : "no database"));
    }

    sqlite3_stmt* prepare(const char* sql) {
        sqlite3_stmt* stmt = nullptr;
        if (sqlite3_prepare_v2(db_, sql, -1, &stmt, nullptr) != SQLITE_OK) fail(std::string("preparing ") + sql);
        return stmt;
    }

    std::string path_;
    sqlite3* db_ = nullptr;
    // close_v2 waits for statements still open, in whatever order they go.
    std::unique_ptr<sqlite3, int (*)(sqlite3*)> connection_{nullptr, sqlite3_close_v2};
    sqlite3_stmt* search_ = nullptr;
    sqlite3_stmt* sequence_ = nullptr;
    IndexConfig config_;
    std::unordered_map<sqlite3_int64, int> corpus_index_;
};

}  // namespace

IndexConfig read_index_config(const std::string& db_path) {
    return SqlBackend(Corpus{}, db_path, false).index_config();
}

std::unique_ptr<SearchBackend> make_sql_backend(const Corpus& corpus, const std::string& db_path) {
    return std::make_unique<SqlBackend>(corpus, db_path);
}

}  // namespace posesketch::quality
