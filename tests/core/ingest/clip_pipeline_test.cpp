// process_clip: the order of its events, the digest of every byte, the
// features and keys it hands on, and segments as the maximal runs of keys.
#include "ingest/clip_pipeline.h"

#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include <glm/geometric.hpp>

#include <glm/geometric.hpp>

#include <gtest/gtest.h>

#include "../extension/test_clips.h"
#include "features/kinematics.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;

struct Recorded {
    std::string events;  // "B F0 F1 S... E"
    std::vector<std::vector<double>> values;
    std::vector<BoneFrame> features;
    std::vector<std::array<PartKey, kPartCount>> keys;
    std::vector<Segment> segments;
    ClipSummary summary;
    int null_features = 0;
    RigMapping mapping;
    UpAxis up = UpAxis::y;
};

class RecordingSink final : public ClipSink {
public:
    Recorded r;
    int channels = 0;
    void begin_clip(const Skeleton& skeleton, const RigMapping& mapping, const MotionHeader&, UpAxis up) override {
        r.events += "B";
        r.up = up;
        channels = skeleton.channel_count;
        r.mapping = mapping;
    }
    void frame(long index, const double* values, const BoneFrame* features,
               const std::array<PartKey, kPartCount>* keys) override {
        r.events += " F" + std::to_string(index);
        r.values.emplace_back(values, values + channels);
        if (features && keys) {
            r.features.push_back(*features);
            r.keys.push_back(*keys);
        } else {
            ++r.null_features;
        }
    }
    void segment(const Segment& segment) override {
        r.events += " S";
        r.segments.push_back(segment);
    }
    void end_clip(const ClipSummary& summary) override {
        r.events += " E";
        r.summary = summary;
    }
};

Recorded run(const std::string& text, const ClipOptions& options = {}) {
    MemorySource source(text);
    RecordingSink sink;
    const ClipSummary summary = process_clip(source, "clip.bvh", options, sink);
    EXPECT_EQ(summary.sha256, sink.r.summary.sha256);
    return sink.r;
}

// Maximal runs of equal keys per part, computed here from the frame keys.
std::vector<Segment> runs_of(const std::vector<std::array<PartKey, kPartCount>>& keys, long min_frames) {
    std::vector<Segment> out;
    for (int p = 0; p < kPartCount; ++p) {
        long start = 0;
        for (long f = 1; f <= static_cast<long>(keys.size()); ++f) {
            if (f == static_cast<long>(keys.size()) || keys[f][p] != keys[start][p]) {
                if (f - start >= min_frames) out.push_back({static_cast<Part>(p), keys[start][p], start, f - 1, {}});
                start = f;
            }
        }
    }
    return out;
}

std::string text_of(const std::vector<Segment>& segments) {
    std::map<std::pair<int, long>, std::string> sorted;
    for (const auto& s : segments)
        sorted[{static_cast<int>(s.part), s.start_frame}] =
            std::to_string(static_cast<int>(s.part)) + ":" + std::to_string(s.key) + ":" +
            std::to_string(s.start_frame) + "-" + std::to_string(s.end_frame);
    std::string out;
    for (const auto& [k, v] : sorted) out += v + " ";
    return out;
}

TEST(ClipPipeline, EventsComeInOrderAndTheDigestCoversEveryByte) {
    ClipSpec spec;
    spec.frames = 4;
    spec.motion = 0.0;
    const std::string text = make_clip(spec).text + "\n\n  \n";  // white space after the last row
    const Recorded r = run(text);
    EXPECT_EQ(r.events, "B F0 F1 F2 F3 S S S S S E");
    EXPECT_EQ(r.summary.frame_count, 4);
    EXPECT_EQ(r.summary.byte_size, text.size());
    EXPECT_TRUE(r.summary.indexed);

    const auto dir = fresh_temp_dir("pipeline");
    write_text(dir / "clip.bvh", text);
    std::string output;
    ASSERT_EQ(run_command("sha256sum " + shell_quote((dir / "clip.bvh").string()), &output), 0);
    EXPECT_EQ(r.summary.sha256, output.substr(0, 64));
    std::filesystem::remove_all(dir);
}

TEST(ClipPipeline, RestPoseFeaturesAndKeysAreTheHandWorkedOnes) {
    ClipSpec spec;
    spec.frames = 2;
    spec.motion = 0.0;
    const Recorded r = run(make_clip(spec).text);
    ASSERT_EQ(r.features.size(), 2u);
    EXPECT_EQ(r.features[1].root_vector, glm::vec3(0, 0, 1));
    EXPECT_EQ(r.features[1].bones[static_cast<int>(Bone::right_thigh)], glm::vec3(-1, -40, 3));
    EXPECT_EQ(r.features[1].bones[static_cast<int>(Bone::torso)], glm::vec3(1, 50, 2));
    const std::array<PartKey, kPartCount> expected = {pack_key({3, 1, 3, 1}), pack_key({0, 1, 0, 1}),
                                                      pack_key({3, 1, 2, 1}), pack_key({0, 1, 1, 1}),
                                                      pack_key({0, 0, 3, 0})};
    EXPECT_EQ(r.keys[0], expected);
    EXPECT_EQ(r.keys[1], expected);
}

TEST(ClipPipeline, ValuesAreHandedOnAsParsed) {
    ClipSpec spec;
    spec.frames = 5;
    spec.digits = 9;
    const GeneratedClip clip = make_clip(spec);
    EXPECT_EQ(run(clip.text).values, clip.values);
}

// Kinematics runs over the joints the roles need only; the vectors must be
// those of the whole skeleton's kinematics.
TEST(ClipPipeline, FeaturesEqualThoseOfTheWholeSkeleton) {
    ClipSpec spec;
    spec.frames = 30;
    const GeneratedClip clip = make_clip(spec);
    const Recorded r = run(clip.text);

    MemorySource source(clip.text);
    BvhReader reader(source, "clip.bvh");
    const Skeleton& skeleton = reader.read_header();
    const RigMapping mapping = map_rig(skeleton);
    ForwardKinematics kinematics(skeleton);
    std::vector<double> values(skeleton.channel_count);
    std::vector<glm::dvec3> world;
    BoneFrame previous{};
    for (int f = 0; reader.next_frame(values.data()); ++f) {
        kinematics.solve(values.data(), world);
        const BoneFrame expected = extract_bone_frame(mapping, world, UpAxis::y, f ? &previous.root_vector : nullptr);
        ASSERT_LT(f, static_cast<int>(r.features.size()));
        EXPECT_EQ(r.features[f].root_vector, expected.root_vector) << f;
        for (int b = 0; b < kBoneCount; ++b) EXPECT_EQ(r.features[f].bones[b], expected.bones[b]) << f << " " << b;
        previous = expected;
    }
}

TEST(ClipPipeline, SegmentsAreTheMaximalRunsOfEachPartsKey) {
    ClipSpec spec;
    spec.frames = 240;
    const Recorded r = run(make_clip(spec).text);
    ASSERT_EQ(r.keys.size(), 240u);
    EXPECT_GT(r.segments.size(), 5u * 3);  // the motion changes keys
    EXPECT_EQ(text_of(r.segments), text_of(runs_of(r.keys, 1)));
}

TEST(ClipPipeline, ShortRunsAreDroppedByTheMinimumDuration) {
    ClipSpec spec;
    spec.frames = 240;
    ClipOptions options;
    options.index.min_segment_seconds = 0.1;  // 3 frames at 30 fps
    const Recorded r = run(make_clip(spec).text, options);
    const auto expected = runs_of(r.keys, 3);
    EXPECT_LT(expected.size(), runs_of(r.keys, 1).size());
    EXPECT_EQ(text_of(r.segments), text_of(expected));
}

TEST(ClipPipeline, IndexSettingsAndUpAxisReachTheKeys) {
    ClipSpec spec;
    spec.frames = 3;
    spec.motion = 0.0;
    ClipOptions options;
    options.index.cells[static_cast<int>(Part::left_arm)][0].horizontal_deg = 45;
    const Recorded r = run(make_clip(spec).text, options);
    // Left upper arm θ = atan2(10, 5) = 63.4°: cell 1 of 45°.
    EXPECT_EQ(unpack_key(r.keys[0][static_cast<int>(Part::left_arm)]), (KeyCells{1, 1, 0, 1}));

    options = {};
    options.up = UpAxis::z;
    const Recorded z = run(make_clip(spec).text, options);
    // With Z up the front is -Y and the left +X: the torso (1, 50, 2) has
    // θ = atan2(1, -50), φ = atan2(|(1, 50)|, 2); the head (-1, 10, 1) has
    // θ = atan2(-1, -10) + 360, φ = atan2(|(-1, 10)|, 1).
    EXPECT_EQ(unpack_key(z.keys[0][static_cast<int>(Part::torso)]), (KeyCells{1, 0, 2, 0}));
}

TEST(ClipPipeline, UnmappedRigStreamsFramesWithoutFeaturesOrSegments) {
    ClipSpec spec;
    spec.legs = false;
    spec.frames = 6;
    const Recorded r = run(make_clip(spec).text);
    EXPECT_EQ(r.events, "B F0 F1 F2 F3 F4 F5 E");
    EXPECT_EQ(r.null_features, 6);
    EXPECT_FALSE(r.summary.indexed);
    EXPECT_FALSE(r.mapping.complete());
}

TEST(ClipPipeline, BadInputThrowsBeforeEndClip) {
    ClipSpec spec;
    spec.broken_frame = 2;
    const std::string broken = make_clip(spec).text;
    MemorySource source(broken);
    RecordingSink sink;
    EXPECT_THROW(process_clip(source, "clip.bvh", {}, sink), BvhError);
    EXPECT_EQ(sink.r.events.rfind("B F0 F1", 0), 0u) << sink.r.events;
    EXPECT_EQ(sink.r.events.find("F2"), std::string::npos) << sink.r.events;
    EXPECT_EQ(sink.r.events.find(" E"), std::string::npos) << sink.r.events;

    ClipOptions options;
    options.role_overrides = parse_role_overrides(R"({"head": "Hat"})");
    const std::string text = make_clip({}).text;
    MemorySource good(text);
    RecordingSink untouched;
    EXPECT_THROW(process_clip(good, "clip.bvh", options, untouched), std::invalid_argument);
    EXPECT_EQ(untouched.r.events, "");
}

std::string error_of(const std::string& text) {
    try {
        run(text);
    } catch (const BvhError& e) {
        return e.what();
    }
    return "(no error)";
}

// The first frame row's value number `value` replaced by `by`.
std::string with_first_row_value(const GeneratedClip& clip, int value, const std::string& by) {
    std::string text = clip.text;
    std::size_t at = 0;
    for (int line = 0; line < clip.header_lines; ++line) at = text.find('\n', at) + 1;
    for (int v = 0; v < value; ++v) at = text.find(' ', at) + 1;
    return text.replace(at, text.find_first_of(" \n", at) - at, by);
}

// Finite numbers can still give geometry that cannot be indexed: OFFSETs
// whose sum overflows (Inf, then NaN bones), or a root so far out that every
// offset vanishes in it (all bones zero, key 0,0,0,0). Either is an error
// naming the frame row and the joint; nothing of it is indexed.
TEST(ClipPipeline, GeometryBeyondWhatCanBeIndexedIsAnError) {
    ClipSpec spec;
    spec.frames = 3;
    spec.motion = 0.0;  // the rest pose: the Hips at (0, 90, 0), the Spine 10 above
    const GeneratedClip clip = make_clip(spec);
    const std::string row = "clip.bvh:" + std::to_string(clip.header_lines + 1) + ": frame 0: forward kinematics puts ";
    const std::string far = ", farther than 1e12 from the origin: so far out the bones keep no precision";
    std::string text = clip.text;
    text.replace(text.find("OFFSET 0 10 0"), 13, "OFFSET 0 1e308 0");
    EXPECT_EQ(error_of(text), row + "joint 'Spine' at (0, 1e+308, 0)" + far);
    EXPECT_EQ(error_of(with_first_row_value(clip, 0, "1e308")), row + "joint 'Hips' at (1e+308, 90, 0)" + far);
    EXPECT_EQ(error_of(with_first_row_value(clip, 1, "-1.5e12")), row + "joint 'Hips' at (0, -1.5e+12, 0)" + far);
    // Two finite numbers that add up to Inf.
    text = with_first_row_value(clip, 0, "1.7e308");
    text.replace(text.find("OFFSET 0 0 0"), 12, "OFFSET 1.7e308 0 0");
    EXPECT_EQ(error_of(text), row + "joint 'Hips' at (inf, 90, 0): OFFSET or position values too large to add up");
    // Within the bound all is as usual, and any rotation is a rotation: its
    // angle is reduced exactly, modulo 360.
    EXPECT_EQ(run(with_first_row_value(clip, 0, "9.9e11")).keys.size(), 3u);
    const Recorded turned = run(with_first_row_value(clip, 3, "1e308"));
    ASSERT_EQ(turned.features.size(), 3u);
    for (const auto& bone : turned.features[0].bones)
        EXPECT_TRUE(std::isfinite(bone.x) && std::isfinite(bone.y) && std::isfinite(bone.z) && glm::length(bone) > 1.0f);
}

}  // namespace
}  // namespace posesketch

namespace posesketch {
namespace {

// ---- the up axis, told from the skeleton -----------------------------------

TEST(ClipPipelineUpAxis, ZUpAndYUpSkeletonsAreToldApartWithoutBeingAsked) {
    ClipSpec spec;
    spec.frames = 120;
    const Recorded y = run(make_clip(spec).text);
    spec.z_up = true;
    const Recorded z = run(make_clip(spec).text);
    EXPECT_EQ(y.up, UpAxis::y);
    EXPECT_EQ(z.up, UpAxis::z);
    EXPECT_TRUE(y.summary.warnings.empty());
    EXPECT_TRUE(z.summary.warnings.empty());
    // The Z-up file is the Y-up one turned +90° about X: its bones are the
    // Y-up bones turned (x, y, z) -> (x, -z, y), and so its keys are equal.
    ASSERT_EQ(z.keys.size(), y.keys.size());
    EXPECT_EQ(z.keys, y.keys);
    for (std::size_t f = 0; f < y.features.size(); f += 17) {
        for (int b = 0; b < kBoneCount; ++b) {
            const glm::vec3 v = y.features[f].bones[b];
            const glm::vec3 turned(v.x, -v.z, v.y);
            EXPECT_LT(glm::length(z.features[f].bones[b] - turned), 1e-4f * (1.0f + glm::length(v))) << f << " " << b;
        }
    }
    // Read as Y-up, the same file lies flat: the torso is horizontal.
    ClipOptions forced;
    forced.up = UpAxis::y;
    const Recorded flat = run(make_clip(spec).text, forced);
    EXPECT_EQ(flat.up, UpAxis::y);
    EXPECT_NE(flat.keys, y.keys);
}

TEST(ClipPipelineUpAxis, AForcedAxisTheSkeletonDisagreesWithIsUsedAndSaidSo) {
    ClipSpec spec;
    spec.frames = 12;
    ClipOptions options;
    options.up = UpAxis::z;
    const Recorded r = run(make_clip(spec).text, options);
    EXPECT_EQ(r.up, UpAxis::z);
    ASSERT_EQ(r.summary.warnings.size(), 1u);
    EXPECT_EQ(r.summary.warnings[0].kind, WarningKind::up_axis);
    EXPECT_EQ(r.summary.warnings[0].message,
              "up axis z was given, but the skeleton stands along +Y (pelvis to head, rest pose); indexed with z as "
              "given (leave the up axis to auto to use y)");
    // Forcing what the skeleton shows says nothing.
    options.up = UpAxis::y;
    EXPECT_TRUE(run(make_clip(spec).text, options).summary.warnings.empty());
    spec.z_up = true;
    const Recorded z = run(make_clip(spec).text, options);
    ASSERT_EQ(z.summary.warnings.size(), 1u);
    EXPECT_NE(z.summary.warnings[0].message.find("stands along +Z"), std::string::npos);
}

// Bandai Namco's rigs lie along +X in the rest pose, and their root rotation
// stands them up: the first frame tells the axis.
TEST(ClipPipelineUpAxis, ARestPoseLyingAlongXLeavesItToTheFirstFrame) {
    ClipSpec spec;
    spec.frames = 4;
    spec.motion = 0.0;
    const std::string upright = make_clip(spec).text;
    // Every OFFSET (x, y, z) turned -90° about Z to (y, -x, z), and the
    // root's Zrotation (the fourth value of a row) +90° to turn it back.
    std::istringstream in(upright);
    std::string text, line;
    bool motion = false;
    while (std::getline(in, line)) {
        const auto at = line.find("OFFSET ");
        if (at != std::string::npos) {
            std::istringstream xyz(line.substr(at + 7));
            double x = 0, y = 0, z = 0;
            xyz >> x >> y >> z;
            std::ostringstream turned;
            turned << line.substr(0, at + 7) << y << " " << (x == 0 ? 0.0 : -x) << " " << z;
            line = turned.str();
        } else if (motion) {
            std::istringstream values(line);
            std::string v, row;
            for (int c = 0; values >> v; ++c) row += (c ? " " : "") + (c == 3 ? std::string("90") : v);
            line = row;
        }
        if (line.rfind("Frame Time", 0) == 0) motion = true;
        text += line + "\n";
    }
    const Recorded r = run(text);
    EXPECT_EQ(r.up, UpAxis::y);
    EXPECT_TRUE(r.summary.warnings.empty());
    const Recorded reference = run(upright);
    ASSERT_EQ(r.keys.size(), 4u);
    EXPECT_EQ(r.keys, reference.keys);
    EXPECT_EQ(r.events, reference.events);  // the first frame read early is indexed once, first

    // With no frames either, nothing tells: Y, and a warning.
    std::string rest_only = text.substr(0, text.find("Frames: 4")) + "Frames: 0\nFrame Time: 0.0333333\n";
    const Recorded none = run(rest_only);
    EXPECT_EQ(none.up, UpAxis::y);
    ASSERT_EQ(none.summary.warnings.size(), 1u);
    EXPECT_EQ(none.summary.warnings[0].message,
              "the skeleton stands along neither +Y nor +Z (pelvis to head, rest pose); indexed with y (give the "
              "up axis, y or z, to choose)");
}

TEST(ClipPipelineUpAxis, AnUnmappedRigKeepsTheRestPosesAxisWithoutAWord) {
    ClipSpec spec;
    spec.legs = false;  // no pelvis
    spec.z_up = true;
    const Recorded r = run(make_clip(spec).text);
    EXPECT_FALSE(r.summary.indexed);
    EXPECT_EQ(r.up, UpAxis::y);
    EXPECT_TRUE(r.summary.warnings.empty());
}

// ---- warnings reach the summary, the reader's first ---------------------------

TEST(ClipPipelineWarnings, TheReadersAndThePipelinesInOneList) {
    ClipSpec spec;
    spec.frames = 3;
    spec.end_site_name = "Toe_end";
    spec.extra_row = true;
    const GeneratedClip clip = make_clip(spec);
    ClipOptions options;
    options.up = UpAxis::z;
    const Recorded r = run(clip.text, options);
    EXPECT_EQ(r.summary.frame_count, 3);
    ASSERT_EQ(r.summary.warnings.size(), 3u);
    EXPECT_EQ(r.summary.warnings[0].kind, WarningKind::named_end_site);
    EXPECT_EQ(r.summary.warnings[1].kind, WarningKind::extra_frame_row);
    EXPECT_EQ(r.summary.warnings[1].line, clip.header_lines + 4);
    EXPECT_EQ(r.summary.warnings[2].kind, WarningKind::up_axis);
}

}  // namespace
}  // namespace posesketch
