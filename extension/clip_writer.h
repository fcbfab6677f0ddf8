// Writes one clip's rows as its events stream in: the skeleton (shared by
// every clip of the same rig, up axis and role overrides), its joints and
// roles, each frame's channels, vectors and keys, the segments and the clip's
// index image (index_images.h), and last the clips row and the clip's warnings. Statements are prepared once and reused for every clip; the
// caller owns the transaction. Segments are held back to the clip's end and
// written then, in their primary key's order (see PendingSegment).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "features/frame_encoding.h"
#include "index/segment_index.h"
#include "ingest/clip_queue.h"
#include "sqlite_api.h"
#include "statement.h"

namespace posesketch {

// The single-row INSERTs of a frame's keys and of a segment, which re-indexing
// writes as well: prepared once, then run per row.
Statement prepare_frame_keys_insert(sqlite3* db);
void insert_frame_keys(Statement& insert, std::int64_t clip_id, std::int64_t frame,
                       const std::array<PartKey, kPartCount>& keys);
Statement prepare_segment_insert(sqlite3* db);
void insert_segment(Statement& insert, std::int64_t clip_id, const Segment& segment);

// What the clips row says beyond the parse's summary.
struct ClipIdentity {
    std::int64_t clip_id = 0;
    std::string name;
    std::string source_path;
    std::string role_overrides_json = "{}";  // canonical (role_overrides_to_json)
};

class ClipWriter final : public EncodedClipSink {
public:
    explicit ClipWriter(sqlite3* db);

    // Call before each clip's begin_clip.
    void start(const ClipIdentity& identity);
    // Called with the clip's frame count every few thousand frames.
    void set_progress(std::function<void(long frames)> progress) { progress_ = std::move(progress); }

    void begin_clip(const Skeleton& skeleton, const RigMapping& mapping, const MotionHeader& motion,
                    UpAxis up) override;
    void frame(long index, const double* values, const BoneFrame* features,
               const std::array<PartKey, kPartCount>* keys) override;
    void encoded_frame(long index, std::string_view channels, const unsigned char* vectors,
                       const std::array<PartKey, kPartCount>* keys) override;
    void segment(const Segment& segment) override;
    void end_clip(const ClipSummary& summary) override;

    // Removes every row of a clip, and its skeleton when no other clip (nor
    // the one being written) uses it.
    void delete_clip(std::int64_t clip_id);

private:
    // Frames are inserted kRowsPerInsert at a time: one multi-row INSERT costs
    // SQLite far less per row than as many single-row ones.
    static constexpr int kRowsPerInsert = 64;
    // A clip's segments arrive in time order but sit in the table in (part,
    // key) order: written as they come, each lands on another page. Sorted
    // first, they walk the table once, kSegmentRowsPerInsert rows a
    // statement. They are all written at the clip's end, after its frames:
    // written in batches along the way, each batch changed again the pages
    // of the batches before it (and posesketch_meta's, through the stamp
    // trigger), which by then had left SQLite's cache for the WAL. A page
    // written to the WAL twice in one transaction makes the commit read back
    // and checksum every frame after the first such page: on a 60 MB file,
    // 85% of the WAL read again, at the commit, with nothing else to do
    // (docs/ingest-bench.md). The clip's segments already sit in memory
    // whole for its index image; held here too they cost 4 bytes a frame
    // per part and 40 a segment.
    static constexpr int kSegmentRowsPerInsert = 32;
    static constexpr std::size_t kSegmentsForImageThread = 4096;
    // Each segment row written moves the index stamp through a trigger
    // (schema.sql, "index stamp"): an UPDATE of posesketch_meta per row, 35 ms
    // of the 60 MB file's 25,000 segments, at its end with nothing beside it.
    // A clip of this many segments or more writes them with the triggers off
    // and moves the stamp once itself, in the same transaction; a shorter one
    // keeps the triggers, as the connection's statements are prepared again
    // after each change of the setting (a user's trigger on segments does not
    // fire for a long clip's rows either: the table is the index's own).
    static constexpr std::size_t kSegmentsForOneStamp = 4096;
    struct PendingSegment {
        Part part;
        PartKey key;
        long start_frame;
        long end_frame;
        std::size_t directions_offset;  // into segment_bytes_
        std::size_t directions_size;
    };
    struct PendingFrame {
        std::int64_t frame;
        std::size_t channels_offset;  // into pending_bytes_
        std::size_t channels_size;
        bool indexed;
        unsigned char vectors[kVectorBlobSize];
        std::array<PartKey, kPartCount> keys;
    };

    // Queues a frame whose channel blob ends pending_bytes_ from channels_offset on.
    void add_pending(long index, std::size_t channels_offset, const unsigned char* vectors,
                     const std::array<PartKey, kPartCount>* keys);
    std::int64_t find_or_insert_skeleton(const Skeleton& skeleton, const RigMapping& mapping, UpAxis up);
    void write_pending();
    void write_pending_one_by_one();
    void write_segments();

    sqlite3* db_;
    ClipIdentity identity_;
    std::int64_t skeleton_id_ = 0;
    int channel_count_ = 0;
    long frames_written_ = 0;
    double frame_time_ = 0.0;
    std::function<void(long)> progress_;

    std::vector<PendingFrame> pending_;
    std::string pending_bytes_;

    Statement insert_frame_;
    Statement insert_vectors_;
    Statement insert_keys_;
    Statement insert_frames_batch_;
    Statement insert_vectors_batch_;
    Statement insert_keys_batch_;
    Statement insert_segment_;
    Statement insert_segments_batch_;

    std::vector<PendingSegment> segments_;
    std::vector<unsigned char> segment_bytes_;  // the clip's direction blobs, end to end
    // The clip's segments as the in-memory index holds them, for its image.
    std::unique_ptr<SegmentIndex> clip_index_;
};

}  // namespace posesketch
