// A SegmentIndex kept as bytes, one image per clip, so that a new connection
// loads the index with a few large reads and copies instead of reading every
// segment row, sorting them and computing their arcs and the frames' cells
// again (docs/search-bench.md, "Cold start").
//
// An image holds exactly what the index holds of one clip, in the index's own
// layout: per part its segments (start, end, key, the two arcs), and for a
// clip with directions the ten cells of every frame. The images of a
// database's clips, read in increasing clip_id order, give the index that
// building from the segment rows gives, to the byte (tests/core/index/
// segment_index_image_test.cpp).
//
// Layout, little-endian: "PSI1"; clip_id int64; frames uint32 (0 without
// directions); directed uint8; five segment counts uint32 (Part order); the
// segments, 16 bytes each (start int32, end int32, key uint32, then start and
// extent of the first bone's arc and of the second's, a byte each); with
// directions, frames × 10 cells uint16 (Bone order); last a 64-bit checksum
// of every byte before it.
//
// Images are read from a database a user may write to: decoding checks the
// size, every count, every frame number, the segments' order and coverage
// and the checksum before it keeps anything, and throws BadIndexImage naming
// the clip and what is wrong; it never reads outside the bytes given.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "index/segment_index.h"

namespace posesketch {

class BadIndexImage : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The image of one clip (dense number) of a finished index.
std::string encode_clip_image(const SegmentIndex& index, std::uint32_t clip);

// Assembles an index from the images of its clips, given in increasing
// clip_id order.
class SegmentIndexImageReader {
public:
    SegmentIndexImageReader();
    // Room for this many clips and frames of cells, so that the arrays are
    // filled in place, never copied to a larger one (megabytes at a million
    // frames). A hint only: more still fit, at the price of a copy.
    void reserve(std::size_t clips, std::size_t frames);
    // clip_id: the clip the image is stored under, which it must name too.
    // Throws BadIndexImage; the reader is then unusable.
    void add(std::int64_t clip_id, const void* bytes, std::size_t size);
    // The finished index; the reader is empty afterwards.
    std::shared_ptr<SegmentIndex> finish();

private:
    std::shared_ptr<SegmentIndex> index_;
};

// The checksum images end with: 64 bits over the bytes, 8 at a time.
std::uint64_t image_checksum(const unsigned char* bytes, std::size_t size);

}  // namespace posesketch
