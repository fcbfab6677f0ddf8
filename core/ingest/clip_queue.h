// Moves one clip's events from the thread that parses it to the one thread
// that writes the database, in their exact order, through a bounded buffer:
// the parser blocks while the writer is behind, so memory stays a few MB per
// clip in flight whatever the file's size. Frames are encoded (frame_encoding.h)
// on the parser's side, so that the writer only stores bytes.
#pragma once

#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ingest/clip_pipeline.h"

namespace posesketch {

// A ClipSink that also takes frames already encoded: the writer side of a queue.
class EncodedClipSink : public ClipSink {
public:
    // channels: a channel blob; vectors: kVectorBlobSize bytes, or null with
    // keys null when the skeleton is not indexed.
    virtual void encoded_frame(long index, std::string_view channels, const unsigned char* vectors,
                               const std::array<PartKey, kPartCount>* keys) = 0;
};

// Thrown on the parser's side once the writer has given the clip up.
class ClipQueueCancelled : public std::runtime_error {
public:
    ClipQueueCancelled() : std::runtime_error("clip import cancelled") {}
};

class ClipQueue {
public:
    static constexpr std::size_t kDefaultCapacityBytes = 2u << 20;

    explicit ClipQueue(std::size_t capacity_bytes = kDefaultCapacityBytes);
    ~ClipQueue();
    ClipQueue(const ClipQueue&) = delete;
    ClipQueue& operator=(const ClipQueue&) = delete;

    // ---- parser side -------------------------------------------------------
    // The file's sha256 when it was hashed before parsing. Blocks until the
    // writer has looked it up; false means: do not parse, the clip is skipped.
    bool send_content_hash(const std::string& sha256);
    // The sink to run process_clip into. Its calls throw ClipQueueCancelled
    // once the writer has cancelled.
    ClipSink& sink();
    // The parse failed (or anything before it did): replay() rethrows error.
    void fail(std::exception_ptr error);

    // ---- writer side -------------------------------------------------------
    // Delivers every event into target, in order, until end_clip. On a
    // content hash, calls on_content_hash and answers the parser with its
    // result; false ends the replay at once. Rethrows the parser's error. Any
    // exception, from the parser or from target, cancels the queue first.
    void replay(EncodedClipSink& target, const std::function<bool(const std::string&)>& on_content_hash);
    // Frees the parser: its next call throws ClipQueueCancelled.
    void cancel();

private:
    struct Batch;
    class Producer;

    void push(std::unique_ptr<Batch> batch);
    std::unique_ptr<Batch> pop();

    std::size_t capacity_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::unique_ptr<Batch>> batches_;
    std::size_t queued_bytes_ = 0;
    bool cancelled_ = false;
    int hash_answer_ = -1;  // -1 unanswered, 0 skip, 1 parse
    std::unique_ptr<Producer> producer_;
};

}  // namespace posesketch
