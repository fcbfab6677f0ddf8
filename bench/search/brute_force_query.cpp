#include "brute_force_query.h"

#include <string>
#include <vector>

#include "features/part_keys.h"

namespace posesketch::search_bench {

std::string brute_force_full_matches_sql(const Sketch& sketch, const IndexConfig& config, double tolerance_deg) {
    std::string where, columns;
    for (int p = 0; p < kPartCount; ++p) {
        const auto part = static_cast<Part>(p);
        if (!sketch.constrained(part)) continue;
        std::string in;
        for (PartKey key : candidate_keys(sketch, part, config, tolerance_deg))
            in += (in.empty() ? "" : ",") + std::to_string(key);
        where += std::string(where.empty() ? " WHERE " : " AND ") + part_name(part) + " IN (" + in + ")";
        columns += std::string(", ") + part_name(part);
    }
    return "SELECT clip_id, min(frame), max(frame) FROM ("
           "SELECT clip_id, frame" + columns + ", frame - row_number() OVER (PARTITION BY clip_id" + columns +
           " ORDER BY frame) AS run FROM frame_keys" + where + ") GROUP BY clip_id" + columns + ", run";
}

}  // namespace posesketch::search_bench
