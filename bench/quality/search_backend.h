// Where the benchmark sends a drawing: the SQL function sketch_search over a
// database built by posesketch-load (what users run), or the core search run
// in process over the corpus held in memory (no database needed; the same
// core code sketch_search calls). Results come back with corpus clip indices.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "corpus.h"
#include "features/index_config.h"
#include "quality_scores.h"
#include "query_generator.h"

namespace posesketch::quality {

// One result of a sequence search, with the corpus clip index.
struct SequenceMatch {
    int clip = -1;
    long start_frame = 0;
    long end_frame = 0;
    std::vector<long> frames;  // each drawing's best frame
};

class SearchBackend {
public:
    virtual ~SearchBackend() = default;
    // options_json as sketch_search takes it, e.g. {"rank":"shape","limit":10}.
    // best_frame_distance_deg is left for the caller. Throws on any error.
    virtual std::vector<RankedResult> search(const DrawnQuery& query,
                                             const std::string& options_json) = 0;
    // sketch_sequence of the drawings, options_json as it takes them.
    virtual std::vector<SequenceMatch> sequence(const std::vector<DrawnQuery>& drawings,
                                                const std::string& options_json) = 0;
    // The index settings searched.
    virtual const IndexConfig& index_config() const = 0;
    virtual std::string description() const = 0;
};

std::unique_ptr<SearchBackend> make_core_backend(const Corpus& corpus, const IndexConfig& config);

// The index settings stored in a database's posesketch_meta. Throws
// std::runtime_error when the database cannot be read or was never indexed.
IndexConfig read_index_config(const std::string& db_path);

// Opens db_path read-only. Throws std::runtime_error when it cannot be opened,
// has no index_config, or holds a clip the corpus lacks (matched by sha256).
std::unique_ptr<SearchBackend> make_sql_backend(const Corpus& corpus, const std::string& db_path);

}  // namespace posesketch::quality
