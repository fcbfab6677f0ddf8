// The keys a drawing allows (candidates.h).
#include "query/candidates.h"

#include <stdexcept>

namespace posesketch {

CandidateKeys candidate_keys_of(const Sketch& sketch, const IndexConfig& config, double tolerance_deg,
                                const SketchView& view) {
    CandidateKeys c;
    for (int p = 0; p < kPartCount; ++p) {
        const auto part = static_cast<Part>(p);
        if (!sketch.constrained(part)) continue;
        c.drawn |= part_bit(part);
        c.keys[p] = candidate_keys(sketch, part, config, tolerance_deg, view);
    }
    if (!c.drawn) throw std::invalid_argument("sketch has nothing to match: no part is fully drawn");
    return c;
}

}  // namespace posesketch
