// Index images: an index assembled from its clips' images is the index built
// from the segments (every segment, arc, frame cell and the runs of every
// part set), for random clips with and without directions; every kind of
// damage is refused with BadIndexImage naming the clip, never read past.
#include "index/segment_index_image.h"

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "index/combination_index.h"
#include "random_index.h"

namespace posesketch {
namespace {

// Up to six clips of up to 90 frames (random_index.h).
std::shared_ptr<SegmentIndex> random_index(std::mt19937& rng) {
    return testing::random_index_with_directions(rng, 1 + rng() % 6, 90);
}

// reserve: the frames hint given to the reader (a hint only: none, too few,
// too many, or more than memory holds, the index read is the same).
enum class Hint { kNone, kExact, kTooFew, kTooMany, kBeyondMemory, kOverflowing };

std::shared_ptr<SegmentIndex> from_images(const SegmentIndex& index, Hint hint = Hint::kNone) {
    SegmentIndexImageReader reader;
    std::size_t frames = 0;
    for (std::uint32_t c = 0; c < index.clip_count(); ++c) {
        std::int32_t last = -1;
        for (int p = 0; p < kPartCount; ++p)
            if (index.begin(Part(p), c) != index.end(Part(p), c)) last = std::max(last, (index.end(Part(p), c) - 1)->end_frame);
        frames += index.has_directions(c) ? std::size_t(last + 1) : 0;
    }
    switch (hint) {
        case Hint::kNone: break;
        case Hint::kExact: reader.reserve(index.clip_count(), frames); break;
        case Hint::kTooFew: reader.reserve(index.clip_count() / 2, frames / 3); break;
        case Hint::kTooMany: reader.reserve(3 * index.clip_count(), 5 * frames + 100); break;
        case Hint::kBeyondMemory: reader.reserve(7, std::size_t(1) << 40); break;  // 20 TB of cells
        case Hint::kOverflowing: reader.reserve(7, std::size_t(-1) / 4); break;
    }
    for (std::uint32_t c = 0; c < index.clip_count(); ++c) {
        const std::string image = encode_clip_image(index, c);
        reader.add(index.clip_id(c), image.data(), image.size());
    }
    return reader.finish();
}

void expect_same(const SegmentIndex& built, const SegmentIndex& read) {
    ASSERT_EQ(read.clip_count(), built.clip_count());
    ASSERT_EQ(read.segment_count(), built.segment_count());
    for (std::uint32_t c = 0; c < built.clip_count(); ++c) {
        EXPECT_EQ(read.clip_id(c), built.clip_id(c));
        ASSERT_EQ(read.has_directions(c), built.has_directions(c));
        std::int32_t frames = 0;
        for (int p = 0; p < kPartCount; ++p) {
            ASSERT_EQ(read.end(Part(p), c) - read.begin(Part(p), c), built.end(Part(p), c) - built.begin(Part(p), c));
            for (auto *r = read.begin(Part(p), c), *b = built.begin(Part(p), c); b != built.end(Part(p), c); ++r, ++b) {
                EXPECT_EQ(r->start_frame, b->start_frame);
                EXPECT_EQ(r->end_frame, b->end_frame);
                EXPECT_EQ(r->key, b->key);
                EXPECT_EQ(r->arcs, b->arcs);
                frames = std::max(frames, b->end_frame + 1);
            }
        }
        if (built.has_directions(c)) {
            for (std::int32_t f = 0; f < frames; ++f)
                for (int bone = 0; bone < kBoneCount; ++bone)
                    ASSERT_EQ(read.directions(c, f)[bone], built.directions(c, f)[bone]) << "clip " << c << " frame " << f;
        }
    }
    for (PartMask parts = 1; parts < 32; ++parts) {
        const CombinationIndex &r = read.combinations(parts), &b = built.combinations(parts);
        ASSERT_EQ(r.combination_count(), b.combination_count());
        ASSERT_EQ(r.run_count(), b.run_count());
    }
}

TEST(SegmentIndexImage, AssembledFromImagesIsTheIndexBuiltFromSegments) {
    std::mt19937 rng(1717);
    int with_directions = 0, without = 0;
    for (int trial = 0; trial < 150; ++trial) {
        const auto built = random_index(rng);
        const auto read = from_images(*built, Hint(trial % 6));
        expect_same(*built, *read);
        for (std::uint32_t c = 0; c < built->clip_count(); ++c) (built->has_directions(c) ? with_directions : without)++;
        // Images of what was read are the images it was read from.
        for (std::uint32_t c = 0; c < built->clip_count(); ++c)
            EXPECT_EQ(encode_clip_image(*read, c), encode_clip_image(*built, c));
    }
    EXPECT_GT(with_directions, 50);
    EXPECT_GT(without, 50);
}

TEST(SegmentIndexImage, AnEmptyIndexHasNoImagesAndReadsBackEmpty) {
    SegmentIndexImageReader reader;
    const auto index = reader.finish();
    EXPECT_EQ(index->clip_count(), 0u);
    EXPECT_EQ(index->combinations(0b11111).run_count(), 0u);
}

// A clip of two parts' segments, with directions.
std::string one_clip_image(std::int64_t clip_id = 7) {
    SegmentIndex index;
    const std::vector<std::uint16_t> cells(2 * 10, 300);
    for (int p = 0; p < kPartCount; ++p) {
        index.add(Part(p), 5, clip_id, 0, 3, cells.data());
        index.add(Part(p), 6, clip_id, 4, 9, cells.data());
    }
    index.finish();
    return encode_clip_image(index, 0);
}

// The image with its checksum made again, as a forger would.
std::string with_checksum(std::string image) {
    const std::uint64_t sum =
        image_checksum(reinterpret_cast<const unsigned char*>(image.data()), image.size() - 8);
    for (int i = 0; i < 8; ++i) image[image.size() - 8 + i] = static_cast<char>(sum >> (8 * i));
    return image;
}

std::string refusal(const std::string& image, std::int64_t clip_id = 7, const std::string* before = nullptr) {
    SegmentIndexImageReader reader;
    try {
        if (before) reader.add(clip_id, before->data(), before->size());
        reader.add(clip_id, image.data(), image.size());
    } catch (const BadIndexImage& e) {
        return e.what();
    }
    return "(accepted)";
}

void put32(std::string& image, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) image[at + i] = static_cast<char>(v >> (8 * i));
}

TEST(SegmentIndexImage, DamageIsRefusedNamingTheClip) {
    const std::string good = one_clip_image();
    EXPECT_EQ(refusal(good), "(accepted)");
    // Header: magic 0..3, clip 4..11, frames 12..15, directed 16, counts 17..36; segments from 37.
    std::string changed = good;
    changed[40] ^= 1;
    EXPECT_EQ(refusal(changed), "index image of clip 7 does not match its checksum");
    EXPECT_EQ(refusal(good.substr(0, 20)), "index image of clip 7 has 20 bytes, too few for its header");
    EXPECT_EQ(refusal(good.substr(0, good.size() - 1)), "index image of clip 7 does not match its checksum");
    EXPECT_EQ(refusal(std::string()), "index image of clip 7 has 0 bytes, too few for its header");
    EXPECT_EQ(refusal(good, 8), "index image of clip 8 names clip 7");
    EXPECT_EQ(refusal(good, 7, &good), "index image of clip 7 comes after clip 7 (images go in increasing clip_id order)");

    std::string forged = good;
    forged[0] = 'X';
    EXPECT_EQ(refusal(with_checksum(forged)), "index image of clip 7 does not start with PSI1");
    forged = good;
    forged[16] = 2;
    EXPECT_EQ(refusal(with_checksum(forged)), "index image of clip 7 has directed flag 2");
    forged = good;
    put32(forged, 17, 0xffffffffu);  // more segments than bytes, without overflow
    EXPECT_EQ(refusal(with_checksum(forged)), "index image of clip 7 counts more segments than its bytes hold");
    forged = good;
    put32(forged, 12, 11);  // one frame more than the cells held
    EXPECT_EQ(refusal(with_checksum(forged)), "index image of clip 7 has 405 bytes, not the 425 its counts give");
    forged = good;
    put32(forged, 37 + 16, 3);  // the second right_arm segment starts inside the first
    EXPECT_EQ(refusal(with_checksum(forged)),
              "index image of clip 7 has a right_arm segment of frames 3..9 after one ending at 3");
    forged = good;
    put32(forged, 37 + 4, 2);  // the first ends early: a gap in a clip with directions
    EXPECT_EQ(refusal(with_checksum(forged)),
              "index image of clip 7 has directions but its right_arm segments cover 9 of its 10 frames");
    forged = good;
    put32(forged, 37, 0xfffffff0u);  // a negative start
    EXPECT_EQ(refusal(with_checksum(forged)),
              "index image of clip 7 has a right_arm segment of frames -16..3 after one ending at -1");
    forged = good;
    forged[16] = 0;  // no directions, yet frames of cells
    EXPECT_EQ(refusal(with_checksum(forged)), "index image of clip 7 has 10 frames of cells but no directions");
}

}  // namespace
}  // namespace posesketch
