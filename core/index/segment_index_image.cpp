// A clip's part of a SegmentIndex as bytes, and back (segment_index_image.h).
#include "index/segment_index_image.h"

#include <algorithm>
#include <cstring>
#include <new>
#include <stdexcept>

namespace posesketch {

namespace {

constexpr unsigned char kMagic[4] = {'P', 'S', 'I', '1'};
// magic, clip_id, frames, directed, the five counts
constexpr std::size_t kHeaderBytes = 4 + 8 + 4 + 1 + 4 * kPartCount;
constexpr std::size_t kSegmentBytes = 16;
constexpr std::size_t kCellBytes = 2;
constexpr std::size_t kChecksumBytes = 8;

void put_u8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
void put_u32(std::string& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>(v >> (8 * i)));
}
void put_u64(std::string& out, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>(v >> (8 * i)));
}
std::uint32_t get_u32(const unsigned char* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
std::uint64_t get_u64(const unsigned char* p) { return std::uint64_t(get_u32(p)) | std::uint64_t(get_u32(p + 4)) << 32; }

std::uint64_t rotate_left(std::uint64_t v, int bits) { return (v << bits) | (v >> (64 - bits)); }

}  // namespace

std::uint64_t image_checksum(const unsigned char* bytes, std::size_t size) {
    // Four independent lanes, so that the multiplications overlap: the
    // checksum of a megabyte costs a fraction of copying it. Not a
    // cryptographic digest: it tells changed bytes, not a forger.
    constexpr std::uint64_t k1 = 0x9e3779b97f4a7c15ull, k2 = 0xc2b2ae3d27d4eb4full;
    std::uint64_t lane[4] = {k1, k2, k1 ^ k2, ~k1};
    std::size_t i = 0;
    for (; i + 32 <= size; i += 32)
        for (int j = 0; j < 4; ++j) lane[j] = rotate_left(lane[j] + get_u64(bytes + i + 8 * j) * k2, 31) * k1;
    std::uint64_t h = static_cast<std::uint64_t>(size) * k1;
    for (std::uint64_t l : lane) {
        h = (h ^ l) * k2;
        h ^= h >> 29;
    }
    for (; i < size; ++i) h = (h ^ bytes[i]) * k1;
    return h ^ (h >> 32);
}

std::string encode_clip_image(const SegmentIndex& index, std::uint32_t clip) {
    const bool directed = index.has_directions(clip);
    const std::size_t first_frame = index.clip_frames_[clip];
    const std::size_t frames = directed ? index.clip_frames_[clip + 1] - first_frame : 0;
    std::string out(kMagic, kMagic + 4);
    put_u64(out, static_cast<std::uint64_t>(index.clip_id(clip)));
    put_u32(out, static_cast<std::uint32_t>(frames));
    put_u8(out, directed ? 1 : 0);
    for (int p = 0; p < kPartCount; ++p) put_u32(out, index.clip_starts_[p][clip + 1] - index.clip_starts_[p][clip]);
    for (int p = 0; p < kPartCount; ++p)
        for (const IndexedSegment* s = index.begin(Part(p), clip); s != index.end(Part(p), clip); ++s) {
            put_u32(out, static_cast<std::uint32_t>(s->start_frame));
            put_u32(out, static_cast<std::uint32_t>(s->end_frame));
            put_u32(out, s->key);
            for (const AngleArc& arc : s->arcs) {
                put_u8(out, arc.start);
                put_u8(out, arc.extent);
            }
        }
    const DirectionCell* cells = index.frame_directions_.data() + first_frame * kBoneCount;
    for (std::size_t i = 0; i < frames * kBoneCount; ++i) {
        put_u8(out, static_cast<std::uint8_t>(cells[i]));
        put_u8(out, static_cast<std::uint8_t>(cells[i] >> 8));
    }
    put_u64(out, image_checksum(reinterpret_cast<const unsigned char*>(out.data()), out.size()));
    return out;
}

SegmentIndexImageReader::SegmentIndexImageReader() : index_(std::make_shared<SegmentIndex>()) {
    for (auto& starts : index_->clip_starts_) starts.assign(1, 0);
    index_->clip_frames_.assign(1, 0);
}

void SegmentIndexImageReader::reserve(std::size_t clips, std::size_t frames) {
    if (!index_) return;
    SegmentIndex& index = *index_;
    index.clip_ids_.reserve(clips);
    index.directed_.reserve(clips);
    index.clip_frames_.reserve(clips + 1);
    for (auto& starts : index.clip_starts_) starts.reserve(clips + 1);
    // A hint from rows a user may have written: one too large for memory is
    // ignored, not an error.
    try {
        if (frames <= (std::size_t(-1) / sizeof(DirectionCell)) / kBoneCount)
            index.frame_directions_.reserve(frames * kBoneCount);
    } catch (const std::bad_alloc&) {
    } catch (const std::length_error&) {
    }
}

void SegmentIndexImageReader::add(std::int64_t clip_id, const void* data, std::size_t size) {
    if (!index_) throw std::logic_error("SegmentIndexImageReader::add after finish() or a bad image");
    SegmentIndex& index = *index_;
    const auto* bytes = static_cast<const unsigned char*>(data);
    const std::string where = "index image of clip " + std::to_string(clip_id);
    const auto bad = [&](const std::string& what) {
        index_.reset();
        throw BadIndexImage(where + " " + what);
    };
    if (size < kHeaderBytes + kChecksumBytes) bad("has " + std::to_string(size) + " bytes, too few for its header");
    if (std::memcmp(bytes, kMagic, 4) != 0) bad("does not start with PSI1");
    if (get_u64(bytes + size - kChecksumBytes) != image_checksum(bytes, size - kChecksumBytes))
        bad("does not match its checksum");
    if (static_cast<std::int64_t>(get_u64(bytes + 4)) != clip_id)
        bad("names clip " + std::to_string(static_cast<std::int64_t>(get_u64(bytes + 4))));
    if (!index.clip_ids_.empty() && clip_id <= index.clip_ids_.back())
        bad("comes after clip " + std::to_string(index.clip_ids_.back()) + " (images go in increasing clip_id order)");
    const std::uint32_t frames = get_u32(bytes + 12);
    const std::uint8_t directed = bytes[16];
    if (directed > 1) bad("has directed flag " + std::to_string(directed));
    if (!directed && frames != 0) bad("has " + std::to_string(frames) + " frames of cells but no directions");
    // Each count is checked against the bytes left before any is multiplied.
    std::uint64_t segments = 0;
    std::uint32_t counts[kPartCount];
    const std::uint64_t room = size - kHeaderBytes - kChecksumBytes;
    for (int p = 0; p < kPartCount; ++p) {
        counts[p] = get_u32(bytes + 17 + 4 * p);
        segments += counts[p];
        if (segments > room / kSegmentBytes) bad("counts more segments than its bytes hold");
    }
    if (segments == 0) bad("has no segments");
    const std::uint64_t cell_bytes = std::uint64_t(frames) * kBoneCount * kCellBytes;
    if (segments * kSegmentBytes + cell_bytes != room)
        bad("has " + std::to_string(size) + " bytes, not the " +
            std::to_string(kHeaderBytes + segments * kSegmentBytes + cell_bytes + kChecksumBytes) + " its counts give");

    const unsigned char* at = bytes + kHeaderBytes;
    std::int32_t last_frame = -1;
    for (int p = 0; p < kPartCount; ++p) {
        auto& out = index.segments_[p];
        std::int64_t covered = 0, previous_end = -1;
        for (std::uint32_t i = 0; i < counts[p]; ++i, at += kSegmentBytes) {
            const std::int64_t start = static_cast<std::int32_t>(get_u32(at));
            const std::int64_t end = static_cast<std::int32_t>(get_u32(at + 4));
            if (start < 0 || end < start || end > kMaxFrameNumber || start <= previous_end)
                bad(std::string("has a ") + part_name(Part(p)) + " segment of frames " + std::to_string(start) + ".." +
                    std::to_string(end) + " after one ending at " + std::to_string(previous_end));
            previous_end = end;
            covered += end - start + 1;
            IndexedSegment s{static_cast<std::int32_t>(start), static_cast<std::int32_t>(end), get_u32(at + 8), {}};
            s.arcs[0] = {at[12], at[13]};
            s.arcs[1] = {at[14], at[15]};
            out.push_back(s);
        }
        if (directed && covered != std::int64_t(frames))
            bad(std::string("has directions but its ") + part_name(Part(p)) + " segments cover " +
                std::to_string(covered) + " of its " + std::to_string(frames) + " frames");
        last_frame = std::max<std::int32_t>(last_frame, static_cast<std::int32_t>(previous_end));
        index.clip_starts_[p].push_back(static_cast<std::uint32_t>(out.size()));
    }
    if (directed && std::int64_t(last_frame) + 1 != std::int64_t(frames))
        bad("has " + std::to_string(frames) + " frames of cells but segments up to frame " + std::to_string(last_frame));
    // Not zeroed first (LargeArray): every cell is written just below.
    const std::size_t first_cell = index.frame_directions_.size();
    index.frame_directions_.resize(first_cell + std::size_t(frames) * kBoneCount);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    // Not for a clip without directions: the cells may be empty, their data() null.
    if (cell_bytes > 0)
        std::memcpy(index.frame_directions_.data() + first_cell, at, static_cast<std::size_t>(cell_bytes));
#else
    for (std::size_t i = 0; i < std::size_t(frames) * kBoneCount; ++i)
        index.frame_directions_[first_cell + i] = static_cast<DirectionCell>(at[2 * i] | at[2 * i + 1] << 8);
#endif
    index.clip_ids_.push_back(clip_id);
    index.directed_.push_back(directed);
    index.clip_frames_.push_back(index.clip_frames_.back() + frames);
}

std::shared_ptr<SegmentIndex> SegmentIndexImageReader::finish() {
    if (!index_) throw std::logic_error("SegmentIndexImageReader::finish after a bad image");
    index_->finished_ = true;
    return std::move(index_);
}

}  // namespace posesketch
