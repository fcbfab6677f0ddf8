// Fuzz target for the index images a database keeps (core/index/
// segment_index_image.h): any bytes are decoded as one clip's image, or
// refused with BadIndexImage; an image that decodes gives an index that
// searches, and encodes back to the very bytes it came from.
#include <cstdlib>
#include <cstring>
#include <string>

#include "fuzz_targets.h"
#include "index/combination_index.h"
#include "index/segment_index_image.h"

namespace posesketch::fuzz {

int index_image(const std::uint8_t* data, std::size_t size) {
    // The clip id the image names, so that the check that it is stored under
    // its own id passes and the rest of the decoder is reached.
    std::uint64_t named = 1;
    if (size >= 12) {
        named = 0;
        for (int i = 0; i < 8; ++i) named |= std::uint64_t(data[4 + i]) << (8 * i);
    }
    const auto clip_id = static_cast<std::int64_t>(named);
    SegmentIndexImageReader reader;
    try {
        reader.add(clip_id, data, size);
    } catch (const BadIndexImage& e) {
        abort_if_long(e.what());
        return 0;
    }
    const auto index = reader.finish();
    if (index->clip_count() != 1) std::abort();
    const std::string again = encode_clip_image(*index, 0);
    if (again.size() != size || std::memcmp(again.data(), data, size) != 0) std::abort();
    // Every set's runs, and with directions every frame's cells, read.
    long frames = 0;
    for (PartMask parts = 1; parts < 32; ++parts) frames += long(index->combinations(parts).run_count());
    if (index->has_directions(0)) {
        const IndexedSegment* last = index->end(Part::torso, 0) - 1;
        for (std::int32_t f = 0; f <= last->end_frame; ++f) frames += index->directions(0, f)[kBoneCount - 1];
    }
    return frames < 0 ? 1 : 0;
}

}  // namespace posesketch::fuzz
