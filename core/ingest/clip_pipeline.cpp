#include "ingest/clip_pipeline.h"

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "base/excerpt.h"
#include "base/sha256.h"
#include "features/kinematics.h"
#include "ingest/straight_limbs.h"
#include "ingest/up_axis_detection.h"

namespace posesketch {

namespace {

// The reader stops at the last announced frame once only white space is left;
// reading on to the end makes the digest cover every byte whatever it checked.
void drain(ByteSource& source) {
    char buf[4096];
    while (source.read(buf, sizeof buf) > 0) {
    }
}

// The joints the bone vectors depend on: the mapped ones and their ancestors.
// Fingers, toes, faces and End Sites are often most of a rig (a 100-joint
// Character Creator rig needs 25), and kinematics over them would be wasted.
// Joints keep their order and their channels' places in the frame row.
struct KinematicChain {
    Skeleton skeleton;
    RigMapping mapping;  // indices into skeleton
};

KinematicChain needed_joints(const Skeleton& full, const RigMapping& mapping) {
    std::vector<bool> needed(full.joints.size(), false);
    for (int role = 0; role < kRoleCount; ++role)
        for (int j = mapping.joint[role]; j >= 0 && !needed[j]; j = full.joints[j].parent) needed[j] = true;
    KinematicChain chain;
    chain.skeleton.channel_count = full.channel_count;
    std::vector<int> new_index(full.joints.size(), -1);
    for (std::size_t j = 0; j < full.joints.size(); ++j) {
        if (!needed[j]) continue;
        new_index[j] = static_cast<int>(chain.skeleton.joints.size());
        Joint joint = full.joints[j];
        joint.parent = joint.parent >= 0 ? new_index[joint.parent] : -1;
        chain.skeleton.joints.push_back(std::move(joint));
    }
    for (int role = 0; role < kRoleCount; ++role) {
        const int j = mapping.joint[role];
        chain.mapping.joint[role] = j >= 0 ? new_index[j] : -1;
    }
    return chain;
}

// How far from the origin a joint may be. Bone vectors are differences of
// world positions in double precision; at 1e12 units those still carry
// 1e-4 units, finer than any bone. Beyond it, and certainly at 1e308, the
// offsets vanish in the root position and every bone came out zero (key
// 0,0,0,0), or an overflow made them Inf or NaN: stored silently before.
constexpr double kMaxCoordinate = 1e12;

// Throws BvhError at the row's line when a joint of the chain is not finite
// or too far out.
void check_positions(const std::vector<glm::dvec3>& world, const Skeleton& chain, const std::string& path,
                     long line, long frame) {
    for (std::size_t j = 0; j < world.size(); ++j) {
        const glm::dvec3& p = world[j];
        if (std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate && std::abs(p.z) <= kMaxCoordinate)
            continue;  // NaN fails each comparison, so it falls through too
        const std::string joint = "joint " + quoted_excerpt(chain.joints[j].name);
        const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
        char where[128];
        std::snprintf(where, sizeof where, "(%g, %g, %g)", p.x, p.y, p.z);
        throw BvhError(path, line,
                       "frame " + std::to_string(frame) + ": forward kinematics puts " + joint + " at " + where +
                           (finite ? ", farther than 1e12 from the origin: so far out the bones keep no precision"
                                   : ": OFFSET or position values too large to add up"));
    }
}

}  // namespace

ClipIndexer::ClipIndexer(const IndexConfig& config, UpAxis up, double frame_time, SegmentBuilder::Sink segment_sink)
    : config_(config),
      up_(up),
      segments_(min_segment_frames(config.min_segment_seconds, frame_time), std::move(segment_sink)) {}

ClipSummary process_clip(ByteSource& source, const std::string& display_path,
                         const ClipOptions& options, ClipSink& sink) {
    HashingSource hashing(source);
    BvhReader reader(hashing, display_path, options.limits);
    const Skeleton& skeleton = reader.read_header();
    const MotionHeader motion = reader.motion();
    const RigMapping mapping = map_rig(skeleton, options.role_overrides);
    const bool indexed = mapping.complete();
    std::vector<ClipWarning> warnings;

    std::vector<double> values(static_cast<std::size_t>(skeleton.channel_count));
    long frame = 0;
    SkeletonUp skeleton_up{up_axis_of_rest_pose(skeleton, mapping), "rest pose"};
    if (indexed) {
        const KinematicChain chain = needed_joints(skeleton, mapping);
        ForwardKinematics kinematics(chain.skeleton);
        std::vector<glm::dvec3> world;
        // When the rest pose shows no up axis, the first frame is read now to
        // tell it, and indexed first below.
        bool have_row = false;
        if (!skeleton_up.axis && (have_row = reader.next_frame(values.data()))) {
            kinematics.solve(values.data(), world);
            skeleton_up = {up_axis_of_pose(chain.mapping, world), "first frame"};
        }
        const UpAxis up = choose_up_axis(options.up, skeleton_up, indexed, warnings);
        sink.begin_clip(skeleton, mapping, motion, up);

        ClipIndexer index(options.index, up, motion.frame_time, [&sink](const Segment& s) { sink.segment(s); });
        StraightLimbCheck straight;
        BoneFrame features;
        for (; have_row || reader.next_frame(values.data()); have_row = false) {
            kinematics.solve(values.data(), world);
            check_positions(world, chain.skeleton, display_path, reader.line(), frame);
            // The front of frame n-1 stands in when frame n's hips give none.
            features = extract_bone_frame(chain.mapping, world, up, frame > 0 ? &features.root_vector : nullptr);
            straight.add_frame(features);
            index.add_frame(features, [&](const std::array<PartKey, kPartCount>& keys) {
                sink.frame(frame, values.data(), &features, &keys);
            });
            ++frame;
        }
        index.finish();
        straight.report(skeleton, mapping, warnings);
    } else {
        sink.begin_clip(skeleton, mapping, motion, choose_up_axis(options.up, skeleton_up, indexed, warnings));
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
    summary.warnings = reader.warnings();
    summary.warnings.insert(summary.warnings.end(), warnings.begin(), warnings.end());
    sink.end_clip(summary);
    return summary;
}

}  // namespace posesketch
