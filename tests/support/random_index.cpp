#include "random_index.h"

#include <cstdint>
#include <vector>

namespace posesketch::testing {

std::shared_ptr<SegmentIndex> random_index_with_directions(std::mt19937& rng, int clips, long max_frames) {
    auto index = std::make_shared<SegmentIndex>();
    std::int64_t id = 1 + rng() % 5;
    for (int c = 0; c < clips; ++c, id += 1 + rng() % 40) {
        const long frames = 1 + static_cast<long>(rng() % static_cast<unsigned long>(max_frames));
        const long min_frames = rng() % 4 == 0 ? 2 : 1;
        for (int p = 0; p < kPartCount; ++p) {
            std::vector<PartKey> keys(frames);
            std::vector<std::uint16_t> cells(2 * frames);
            PartKey key = 1 + rng() % 3;
            std::uint16_t a = rng(), b = rng();
            for (long f = 0; f < frames; ++f) {
                if (rng() % 6 == 0) key = 1 + rng() % 3;
                a += static_cast<std::uint16_t>(rng() % 2001) - 1000;
                b += static_cast<std::uint16_t>(rng() % 301) - 150;
                keys[f] = key;
                cells[2 * f] = rng() % 50 == 0 ? 0 : a;
                cells[2 * f + 1] = b ? b : 1;
            }
            for (long f = 0; f < frames;) {
                long g = f;
                while (g < frames && keys[g] == keys[f]) ++g;
                if (g - f >= min_frames) index->add(Part(p), keys[f], id, f, g - 1, cells.data() + 2 * f);
                f = g;
            }
        }
    }
    index->finish();
    return index;
}

}  // namespace posesketch::testing
