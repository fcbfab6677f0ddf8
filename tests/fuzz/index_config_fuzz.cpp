// Fuzz target for the index settings: a change applied to the defaults gives
// settings within their ranges whose stored JSON reads back to the same
// settings and the same text; anything else is refused with a short message.
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "features/index_config.h"
#include "features/part_keys.h"
#include "fuzz_targets.h"

namespace posesketch::fuzz {

int index_config(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    IndexConfig config;
    try {
        config = apply_index_config_json(IndexConfig{}, text);
    } catch (const std::invalid_argument& e) {
        abort_if_long(e.what());
        return 0;
    }
    for (int p = 0; p < kPartCount; ++p) {
        for (const BoneCells& cells : config.cells[p])
            if (!(cells.horizontal_deg >= 1 && cells.horizontal_deg <= 360 && cells.vertical_deg >= 1 &&
                  cells.vertical_deg <= 180))
                std::abort();
        const double cap = config.polar_cap_for(static_cast<Part>(p));
        if (!(cap >= 0 && cap < 45)) std::abort();
    }
    if (!(config.min_segment_seconds >= 0 && std::isfinite(config.min_segment_seconds))) std::abort();
    const std::string stored = config.to_json();
    const IndexConfig read_back = apply_index_config_json(IndexConfig{}, stored);
    if (read_back != config || read_back.to_json() != stored) std::abort();
    // Keys of any pose under these settings fit their 9-bit cells.
    BoneAngles angles{};
    for (int b = 0; b < kBoneCount; ++b) {
        angles.horizontal_deg[b] = 359.999;
        angles.vertical_deg[b] = 180.0;
    }
    frame_keys(angles, config);
    return 0;
}

}  // namespace posesketch::fuzz
