#include "ingest/clip_queue.h"

#include <cstring>
#include <utility>
#include <vector>

#include "features/frame_encoding.h"

namespace posesketch {

namespace {

enum class EventKind : std::uint8_t { content_hash, begin, frame, segment, end, error };

struct Event {
    EventKind kind;
    bool indexed = false;         // frame: vectors and keys follow the channel blob
    long index = 0;               // frame number
    std::uint32_t offset = 0;     // frame: where its bytes start in Batch::bytes
    std::uint32_t channels = 0;   // frame: size of its channel blob
    Segment segment{};
};

struct ClipStart {
    Skeleton skeleton;
    RigMapping mapping;
    MotionHeader motion;
    UpAxis up;
};

constexpr std::size_t kKeyBytes = sizeof(std::array<PartKey, kPartCount>);

}  // namespace

// A run of consecutive events. Frame bytes live in one buffer per batch, so a
// batch of hundreds of frames costs two allocations.
struct ClipQueue::Batch {
    std::vector<Event> events;
    std::string bytes;
    std::unique_ptr<ClipStart> start;
    ClipSummary summary;
    std::string content_hash;
    std::exception_ptr error;

    std::size_t footprint() const { return bytes.size() + events.size() * sizeof(Event); }
};

class ClipQueue::Producer final : public ClipSink {
public:
    Producer(ClipQueue& queue, std::size_t batch_bytes) : queue_(queue), batch_bytes_(batch_bytes) {}

    void begin_clip(const Skeleton& skeleton, const RigMapping& mapping, const MotionHeader& motion,
                    UpAxis up) override {
        channel_count_ = skeleton.channel_count;
        current().start = std::make_unique<ClipStart>(ClipStart{skeleton, mapping, motion, up});
        current().events.push_back(Event{EventKind::begin});
    }

    void frame(long index, const double* values, const BoneFrame* features,
               const std::array<PartKey, kPartCount>* keys) override {
        Batch& batch = current();
        Event event{EventKind::frame};
        event.index = index;
        event.offset = static_cast<std::uint32_t>(batch.bytes.size());
        append_channels(values, channel_count_, batch.bytes);
        event.channels = static_cast<std::uint32_t>(batch.bytes.size() - event.offset);
        event.indexed = features != nullptr && keys != nullptr;
        if (event.indexed) {
            const std::size_t at = batch.bytes.size();
            batch.bytes.resize(at + kVectorBlobSize + kKeyBytes);
            auto* out = reinterpret_cast<unsigned char*>(batch.bytes.data()) + at;
            encode_vectors(*features, out);
            std::memcpy(out + kVectorBlobSize, keys->data(), kKeyBytes);
        }
        batch.events.push_back(event);
        if (batch.footprint() >= batch_bytes_) flush();
    }

    void segment(const Segment& segment) override {
        Event event{EventKind::segment};
        event.segment = segment;
        current().events.push_back(event);
    }

    void end_clip(const ClipSummary& summary) override {
        current().summary = summary;
        current().events.push_back(Event{EventKind::end});
        flush();
    }

    Batch& current() {
        if (!batch_) {
            batch_ = std::make_unique<Batch>();
            // One allocation per batch instead of a doubling series.
            batch_->bytes.reserve(batch_bytes_ + (64u << 10));
        }
        return *batch_;
    }

    void flush() {
        if (batch_) queue_.push(std::move(batch_));
    }

private:
    ClipQueue& queue_;
    std::size_t batch_bytes_;
    int channel_count_ = 0;
    std::unique_ptr<Batch> batch_;
};

ClipQueue::ClipQueue(std::size_t capacity_bytes)
    : capacity_(capacity_bytes),
      // Several batches fit, so that the parser fills one while the writer
      // drains another.
      producer_(std::make_unique<Producer>(*this, capacity_bytes / 8 + 1)) {}

ClipQueue::~ClipQueue() = default;

ClipSink& ClipQueue::sink() { return *producer_; }

bool ClipQueue::send_content_hash(const std::string& sha256) {
    Batch& batch = producer_->current();
    batch.content_hash = sha256;
    batch.events.push_back(Event{EventKind::content_hash});
    producer_->flush();
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return cancelled_ || hash_answer_ >= 0; });
    return !cancelled_ && hash_answer_ == 1;
}

void ClipQueue::fail(std::exception_ptr error) {
    // The events before the error go first, as they would have reached a sink
    // on the parser's own thread: the writer then does exactly the same work,
    // rolled back the same way, and the database file comes out the same.
    Batch& batch = producer_->current();
    batch.error = std::move(error);
    batch.events.push_back(Event{EventKind::error});
    try {
        producer_->flush();
    } catch (const ClipQueueCancelled&) {
        // The writer has already given up on this clip; nobody waits for the error.
    }
}

void ClipQueue::push(std::unique_ptr<Batch> batch) {
    const std::size_t size = batch->footprint();
    std::unique_lock<std::mutex> lock(mutex_);
    // One batch always fits, however large, so that a huge frame row still moves.
    changed_.wait(lock, [&] { return cancelled_ || batches_.empty() || queued_bytes_ + size <= capacity_; });
    if (cancelled_) throw ClipQueueCancelled();
    queued_bytes_ += size;
    batches_.push_back(std::move(batch));
    changed_.notify_all();
}

std::unique_ptr<ClipQueue::Batch> ClipQueue::pop() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !batches_.empty(); });
    auto batch = std::move(batches_.front());
    batches_.pop_front();
    queued_bytes_ -= batch->footprint();
    changed_.notify_all();
    return batch;
}

void ClipQueue::cancel() {
    std::lock_guard<std::mutex> lock(mutex_);
    cancelled_ = true;
    batches_.clear();
    queued_bytes_ = 0;
    changed_.notify_all();
}

void ClipQueue::replay(EncodedClipSink& target, const std::function<bool(const std::string&)>& on_content_hash) {
    std::unique_ptr<ClipStart> start;  // begin_clip's arguments stay alive until the clip ends
    try {
        for (;;) {
            std::unique_ptr<Batch> batch = pop();
            for (const Event& event : batch->events) {
                switch (event.kind) {
                    case EventKind::content_hash: {
                        const bool parse = on_content_hash(batch->content_hash);
                        {
                            std::lock_guard<std::mutex> lock(mutex_);
                            hash_answer_ = parse ? 1 : 0;
                            changed_.notify_all();
                        }
                        if (!parse) {
                            cancel();
                            return;
                        }
                        break;
                    }
                    case EventKind::begin:
                        start = std::move(batch->start);
                        target.begin_clip(start->skeleton, start->mapping, start->motion, start->up);
                        break;
                    case EventKind::frame: {
                        const char* bytes = batch->bytes.data() + event.offset;
                        const std::string_view channels(bytes, event.channels);
                        if (event.indexed) {
                            const auto* vectors = reinterpret_cast<const unsigned char*>(bytes + event.channels);
                            std::array<PartKey, kPartCount> keys;
                            std::memcpy(keys.data(), vectors + kVectorBlobSize, kKeyBytes);
                            target.encoded_frame(event.index, channels, vectors, &keys);
                        } else {
                            target.encoded_frame(event.index, channels, nullptr, nullptr);
                        }
                        break;
                    }
                    case EventKind::segment:
                        target.segment(event.segment);
                        break;
                    case EventKind::end:
                        target.end_clip(batch->summary);
                        return;
                    case EventKind::error:
                        std::rethrow_exception(batch->error);
                }
            }
        }
    } catch (...) {
        cancel();
        throw;
    }
}

}  // namespace posesketch
