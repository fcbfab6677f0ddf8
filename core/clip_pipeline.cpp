#include "clip_pipeline.h"

#include <vector>

#include "kinematics.h"
#include "sha256.h"

namespace posesketch {

namespace {

// The reader stops at the last announced frame once only white space is left;
// reading on to the end makes the digest cover every byte whatever it checked.
void drain(ByteSource& source) {
    char buf[4096];
    while (source.read(buf, sizeof buf) > 0) {
    }
}

}  // namespace

ClipSummary process_clip(ByteSource& source, const std::string& display_path,
                         const ClipOptions& options, ClipSink& sink) {
    HashingSource hashing(source);
    BvhReader reader(hashing, display_path);
    const Skeleton& skeleton = reader.read_header();
    const MotionHeader motion = reader.motion();
    const RigMapping mapping = map_rig(skeleton, options.role_overrides);
    const bool indexed = mapping.complete();

    sink.begin_clip(skeleton, mapping, motion);

    std::vector<double> values(static_cast<std::size_t>(skeleton.channel_count));
    long frame = 0;
    if (indexed) {
        ForwardKinematics kinematics(skeleton);
        std::vector<glm::dvec3> world;
        SegmentBuilder segments(min_segment_frames(options.index.min_segment_seconds, motion.frame_time),
                                [&sink](const Segment& s) { sink.segment(s); });
        BoneFrame features;
        while (reader.next_frame(values.data())) {
            kinematics.solve(values.data(), world);
            // The front of frame n-1 stands in when frame n's hips give none.
            features = extract_bone_frame(mapping, world, options.up, frame > 0 ? &features.root_vector : nullptr);
            const auto keys = frame_keys(compute_angles(features, options.up), options.index);
            sink.frame(frame, values.data(), &features, &keys);
            segments.add_frame(keys);
            ++frame;
        }
        segments.finish();
    } else {
        while (reader.next_frame(values.data())) {
            sink.frame(frame, values.data(), nullptr, nullptr);
            ++frame;
        }
    }
    drain(hashing);

    ClipSummary summary;
    summary.sha256 = hashing.hex_digest();
    summary.byte_size = hashing.bytes();
    summary.frame_count = frame;
    summary.indexed = indexed;
    sink.end_clip(summary);
    return summary;
}

}  // namespace posesketch
