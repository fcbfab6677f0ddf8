// ClipQueue: a parser thread's events reach the writer in order and intact,
// errors and content hashes travel with them, cancelling frees the parser,
// and a slow writer holds the parser back instead of buffering the file.
#include "ingest/clip_queue.h"

#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "../extension/test_clips.h"
#include "features/frame_encoding.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;

// Writes every event as text; frames decoded from their blobs.
class TextSink final : public EncodedClipSink {
public:
    std::string log;
    int channels = 0;
    void begin_clip(const Skeleton& skeleton, const RigMapping& mapping, const MotionHeader& motion,
                    UpAxis up) override {
        channels = skeleton.channel_count;
        log += "begin " + std::to_string(skeleton.joints.size()) + " " + std::to_string(mapping.complete()) + " " +
               std::to_string(motion.frame_count) + " up " + up_axis_name(up) + "\n";
    }
    void frame(long index, const double* values, const BoneFrame* features,
               const std::array<PartKey, kPartCount>* keys) override {
        std::string blob;
        encode_channels(values, channels, blob);
        unsigned char vectors[kVectorBlobSize];
        if (features) encode_vectors(*features, vectors);
        encoded_frame(index, blob, features ? vectors : nullptr, keys);
    }
    void encoded_frame(long index, std::string_view channel_blob, const unsigned char* vectors,
                       const std::array<PartKey, kPartCount>* keys) override {
        log += "frame " + std::to_string(index);
        for (double v : decode_channels(channel_blob.data(), channel_blob.size())) log += " " + std::to_string(v);
        if (vectors) {
            const BoneFrame f = decode_vectors(vectors, kVectorBlobSize);
            log += " r " + std::to_string(f.root_vector.x) + " " + std::to_string(f.root_vector.z) + " b9 " +
                   std::to_string(f.bones[9].y);
        }
        if (keys)
            for (PartKey k : *keys) log += " " + std::to_string(k);
        log += "\n";
    }
    void segment(const Segment& s) override {
        log += "segment " + std::to_string(static_cast<int>(s.part)) + " " + std::to_string(s.key) + " " +
               std::to_string(s.start_frame) + " " + std::to_string(s.end_frame) + "\n";
    }
    void end_clip(const ClipSummary& summary) override {
        log += "end " + summary.sha256 + " " + std::to_string(summary.byte_size) + " " +
               std::to_string(summary.frame_count) + "\n";
    }
};

// Counts the bytes the parser has taken.
class CountingSource final : public ByteSource {
public:
    explicit CountingSource(std::string_view data) : inner_(data) {}
    std::size_t read(char* buf, std::size_t n) override {
        const std::size_t got = inner_.read(buf, n);
        bytes += got;
        return got;
    }
    std::atomic<std::size_t> bytes{0};

private:
    MemorySource inner_;
};

std::string direct_log(const std::string& text) {
    MemorySource source(text);
    TextSink sink;
    process_clip(source, "clip.bvh", {}, sink);
    return sink.log;
}

const auto kParse = [](const std::string&) { return true; };

TEST(ClipQueue, ReplaysEveryEventInOrder) {
    for (bool legs : {true, false}) {
        ClipSpec spec;
        spec.frames = 1500;
        spec.legs = legs;
        spec.digits = legs ? 6 : 12;
        const std::string text = make_clip(spec).text;
        ClipQueue queue(32 * 1024);
        std::thread parser([&] {
            MemorySource source(text);
            process_clip(source, "clip.bvh", {}, queue.sink());
        });
        TextSink sink;
        queue.replay(sink, kParse);
        parser.join();
        EXPECT_EQ(sink.log, direct_log(text));
        EXPECT_NE(sink.log.find("\nend "), std::string::npos);
    }
}

TEST(ClipQueue, ParserErrorArrivesAfterTheEventsBeforeIt) {
    ClipSpec spec;
    spec.frames = 400;
    spec.broken_frame = 250;
    const std::string text = make_clip(spec).text;
    ClipQueue queue;
    std::thread parser([&] {
        try {
            MemorySource source(text);
            process_clip(source, "broken.bvh", {}, queue.sink());
        } catch (...) {
            queue.fail(std::current_exception());
        }
    });
    TextSink sink;
    try {
        queue.replay(sink, kParse);
        FAIL() << "no error";
    } catch (const BvhError& e) {
        EXPECT_NE(std::string(e.what()).find("broken.bvh:"), std::string::npos) << e.what();
    }
    parser.join();
    EXPECT_NE(sink.log.find("\nframe 249 "), std::string::npos);
    EXPECT_EQ(sink.log.find("\nframe 250 "), std::string::npos);
}

// A parser thread on a clip far larger than queue, which sets cancelled when
// the queue gives it ClipQueueCancelled.
std::thread start_cancellable_parser(ClipQueue& queue, const std::string& text, std::atomic<bool>& cancelled) {
    return std::thread([&queue, &text, &cancelled] {
        try {
            MemorySource source(text);
            process_clip(source, "clip.bvh", {}, queue.sink());
        } catch (const ClipQueueCancelled&) {
            cancelled = true;
        }
    });
}

std::string clip_of_3000_frames() {
    ClipSpec spec;
    spec.frames = 3000;
    return make_clip(spec).text;
}

TEST(ClipQueue, CancellingFreesABlockedParser) {
    const std::string text = clip_of_3000_frames();
    ClipQueue queue(16 * 1024);
    std::atomic<bool> cancelled{false};
    std::thread parser = start_cancellable_parser(queue, text, cancelled);
    queue.cancel();
    parser.join();
    EXPECT_TRUE(cancelled);
}

TEST(ClipQueue, WriterThrowingCancelsTheParser) {
    const std::string text = clip_of_3000_frames();
    ClipQueue queue(16 * 1024);
    std::atomic<bool> cancelled{false};
    std::thread parser = start_cancellable_parser(queue, text, cancelled);
    struct Failing final : EncodedClipSink {
        void begin_clip(const Skeleton&, const RigMapping&, const MotionHeader&, UpAxis) override {}
        void frame(long, const double*, const BoneFrame*, const std::array<PartKey, kPartCount>*) override {}
        void encoded_frame(long index, std::string_view, const unsigned char*,
                           const std::array<PartKey, kPartCount>*) override {
            if (index == 100) throw std::runtime_error("disk full");
        }
        void segment(const Segment&) override {}
        void end_clip(const ClipSummary&) override {}
    } failing;
    EXPECT_THROW(queue.replay(failing, kParse), std::runtime_error);
    parser.join();
    EXPECT_TRUE(cancelled);
}

TEST(ClipQueue, ContentHashGetsTheWritersAnswer) {
    for (bool answer : {false, true}) {
        const std::string text = make_clip({}).text;
        ClipQueue queue;
        bool parsed = false;
        std::thread parser([&] {
            if (!queue.send_content_hash("abc123")) return;
            parsed = true;
            MemorySource source(text);
            process_clip(source, "clip.bvh", {}, queue.sink());
        });
        std::string seen;
        TextSink sink;
        queue.replay(sink, [&](const std::string& sha) {
            seen = sha;
            return answer;
        });
        parser.join();
        EXPECT_EQ(seen, "abc123");
        EXPECT_EQ(parsed, answer);
        EXPECT_EQ(sink.log.empty(), !answer);
    }
}

// A writer that has not started yet holds the parser back after a bounded
// amount of the file; then the whole clip still arrives.
TEST(ClipQueue, ParserWaitsForASlowWriter) {
    ClipSpec spec;
    spec.frames = 10000;  // several MB of text and of encoded frames
    const std::string text = make_clip(spec).text;
    ASSERT_GT(text.size(), 4u << 20);
    ClipQueue queue(64 * 1024);
    CountingSource source(text);
    std::thread parser([&] { process_clip(source, "clip.bvh", {}, queue.sink()); });
    // Let the parser run into the full queue.
    std::size_t last = 0;
    for (int i = 0; i < 100; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (source.bytes == last && last > 0) break;
        last = source.bytes;
    }
    EXPECT_LT(source.bytes.load(), text.size() / 2) << "the parser read on while nobody consumed";
    TextSink sink;
    queue.replay(sink, kParse);
    parser.join();
    EXPECT_EQ(source.bytes.load(), text.size());
    EXPECT_NE(sink.log.find("\nframe 9999 "), std::string::npos);
}

}  // namespace
}  // namespace posesketch
