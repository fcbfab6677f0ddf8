// The order of a search's rows (query/result_order.h, index/run_order.h),
// on hand-made rows.
#include "query/result_order.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

// Sorts by ranks_before and numbers the rows 1, 2, ..., as a search does.
void rank_results(std::vector<SearchResult>& results, RankMode mode) {
    std::sort(results.begin(), results.end(),
              [mode](const SearchResult& a, const SearchResult& b) { return ranks_before(a, b, mode); });
    for (std::size_t i = 0; i < results.size(); ++i) results[i].rank = static_cast<long>(i) + 1;
}

SearchResult result(const char* name, int parts, long frequency, long frames, std::int64_t clip, long start,
                    double score = NAN) {
    SearchResult r;
    r.parts = name;  // used here only to tell the results apart
    r.matched_parts = parts;
    r.frequency = frequency;
    r.clip_id = clip;
    r.start_frame = start;
    r.end_frame = start + frames - 1;
    r.score = score;
    return r;
}

std::string order(const std::vector<SearchResult>& v) {
    std::string s;
    for (const auto& r : v) s += r.parts;
    return s;
}

std::vector<SearchResult> hand_made() {
    return {
        result("A", 2, 1, 3, 1, 0, 5.0),    result("B", 2, 5, 1, 1, 100, 50.0),
        result("C", 2, 5, 10, 2, 0, 20.0),  result("D", 1, 100, 100, 1, 500, 1.0),
        result("E", 2, 5, 10, 1, 50, 20.0), result("F", 2, 5, 10, 1, 20, 30.0),
        result("G", 1, 100, 100, 1, 300, NAN),
    };
}

TEST(PaperRanking, FullFirstThenFrequencyThenDurationThenPosition) {
    auto v = hand_made();
    rank_results(v, RankMode::paper);
    // Full matches: F, E, C share frequency 5 and 10 frames, ordered by (clip,
    // start); B is as common but shorter; A is rarer. Partial matches last,
    // however common and long: G and D tie up to their start frames.
    EXPECT_EQ(order(v), "FECBAGD");
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(v[i].rank, long(i) + 1);
}

TEST(ShapeRanking, MatchedPartsFirstThenClosestShape) {
    auto v = hand_made();
    rank_results(v, RankMode::shape);
    // Full matches by score (E and C tie at 20: clip 1 first); then the
    // partial ones, an unscored one after the scored.
    EXPECT_EQ(order(v), "AECFBDG");
}

TEST(Ranking, IsAStrictOrder) {
    const auto v = hand_made();
    for (RankMode mode : {RankMode::paper, RankMode::shape})
        for (const auto& a : v) {
            EXPECT_FALSE(ranks_before(a, a, mode));
            for (const auto& b : v) {
                if (&a != &b) {
                    EXPECT_NE(ranks_before(a, b, mode), ranks_before(b, a, mode)) << a.parts << b.parts;
                }
            }
        }
}

}  // namespace
}  // namespace posesketch
