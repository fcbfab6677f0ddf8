// Fuzz target for the options of sketch_search and sketch_sequence: parsed
// to values within their documented ranges, or refused with a short message.
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "fuzz_targets.h"
#include "query/search.h"

namespace posesketch::fuzz {

int search_options(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const SequenceOptions sequence = parse_sequence_options(text);
        if (!(sequence.min_gap_s >= 0.0 && sequence.min_gap_s <= sequence.max_gap_s && sequence.max_gap_s <= 60.0) ||
            sequence.pose_limit < 1 || sequence.pose_limit > 100000)
            std::abort();
    } catch (const std::invalid_argument& e) {
        abort_if_long(e.what());
    }
    SearchOptions options;
    try {
        options = parse_search_options(text);
    } catch (const std::invalid_argument& e) {
        abort_if_long(e.what());
        return 0;
    }
    if (options.limit < 1 || options.limit > 100000 || options.min_frames < 1 || options.min_frames > 1000000000L ||
        !(options.tolerance_deg >= 0.0 && options.tolerance_deg <= 45.0))
        std::abort();
    if (options.rank != RankMode::shape && options.rank != RankMode::paper) std::abort();
    return 0;
}

}  // namespace posesketch::fuzz
