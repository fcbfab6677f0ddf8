// The up axis told from real skeletons: every clip of the shared corpus is
// Y-up (MANIFEST names no Z-up rig), so each must be detected as Y with its
// torso standing; and every clip turned into a Z-up file must be detected as
// Z and give the same keys.
#include "ingest/up_axis_detection.h"

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "base/byte_source.h"
#include "bvh/bvh_reader.h"
#include "bvh/bvh_writer.h"
#include "ingest/clip_pipeline.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;

struct Seen {
    UpAxis up = UpAxis::y;
    std::vector<std::array<PartKey, kPartCount>> keys;
    double torso_up_sum = 0.0;  // the torso bone's unit vector · the up axis, summed over frames
    std::vector<ClipWarning> warnings;
};

class UpSink final : public ClipSink {
public:
    Seen seen;
    void begin_clip(const Skeleton&, const RigMapping&, const MotionHeader&, UpAxis up) override { seen.up = up; }
    void frame(long, const double*, const BoneFrame* features, const std::array<PartKey, kPartCount>* keys) override {
        if (!features || !keys) return;
        seen.keys.push_back(*keys);
        const glm::dvec3 torso = glm::normalize(glm::dvec3(features->bones[static_cast<int>(Bone::torso)]));
        seen.torso_up_sum += glm::dot(torso, up_vector(seen.up));
    }
    void segment(const Segment&) override {}
    void end_clip(const ClipSummary& summary) override { seen.warnings = summary.warnings; }
};

Seen run(const std::string& text, const std::string& path) {
    MemorySource source(text);
    UpSink sink;
    process_clip(source, path, {}, sink);
    return sink.seen;
}

std::string file_text(const fs::path& path) {
    std::string text;
    FileSource source(path.string());
    char buf[1 << 16];
    for (std::size_t n; (n = source.read(buf, sizeof buf)) > 0;) text.append(buf, n);
    return text;
}

// The clip turned +90° about X, as a Z-up tool would write it: OFFSET
// (x, y, z) -> (x, -z, y); a Y channel becomes Z, a Z channel becomes Y with
// its value negated (Rz(a) turns into Ry(-a), a Z position into -Y). World
// positions are then the Y-up ones turned, whatever the rotation orders.
std::string turned_to_z_up(const std::string& text, const std::string& path) {
    MemorySource source(text);
    BvhReader reader(source, path);
    Skeleton skeleton = reader.read_header();
    std::vector<bool> negate(static_cast<std::size_t>(skeleton.channel_count), false);
    for (Joint& joint : skeleton.joints) {
        joint.offset = glm::dvec3(joint.offset.x, -joint.offset.z, joint.offset.y);
        for (std::size_t i = 0; i < joint.channels.size(); ++i) {
            Channel& c = joint.channels[i];
            switch (c) {
                case Channel::Yposition: c = Channel::Zposition; break;
                case Channel::Zposition: c = Channel::Yposition; negate[joint.first_channel + i] = true; break;
                case Channel::Yrotation: c = Channel::Zrotation; break;
                case Channel::Zrotation: c = Channel::Yrotation; negate[joint.first_channel + i] = true; break;
                default: break;
            }
        }
    }
    std::ostringstream out;
    write_bvh_header(out, skeleton, reader.motion().frame_count, reader.motion().frame_time);
    std::vector<double> row(static_cast<std::size_t>(skeleton.channel_count));
    while (reader.next_frame(row.data())) {
        for (std::size_t i = 0; i < row.size(); ++i)
            if (negate[i]) row[i] = row[i] == 0 ? 0.0 : -row[i];
        write_bvh_frame(out, row.data(), skeleton.channel_count);
    }
    return out.str();
}

std::vector<fs::path> corpus_files() {
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(testing::corpus_dir()))
        if (entry.path().extension() == ".bvh") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

TEST(UpAxisCorpus, EveryClipIsToldYUpAndItsTorsoStands) {
    POSESKETCH_REQUIRE_CORPUS();
    const std::vector<fs::path> files = corpus_files();
    ASSERT_EQ(files.size(), 375u);  // MANIFEST
    int from_first_frame = 0;
    double least_mean = 1.0;
    for (const fs::path& path : files) {
        const std::string text = file_text(path);
        const Seen seen = run(text, path.string());
        EXPECT_EQ(seen.up, UpAxis::y) << path;
        EXPECT_TRUE(seen.warnings.empty()) << path << ": " << warning_text(path.string(), seen.warnings.at(0));
        ASSERT_FALSE(seen.keys.empty()) << path;
        // Mean of the torso bone's direction·Y: about 1 for an upright take;
        // the least, 0.75, is a sad walk bent forward. A file read with the
        // wrong axis lies near 0.
        const double mean = seen.torso_up_sum / static_cast<double>(seen.keys.size());
        EXPECT_GT(mean, 0.6) << path;
        least_mean = std::min(least_mean, mean);
        MemorySource source(text);
        BvhReader reader(source, path.string());
        const Skeleton& skeleton = reader.read_header();
        from_first_frame += !up_axis_of_rest_pose(skeleton, map_rig(skeleton));
    }
    // Bandai Namco's 296 clips lie along +X in the rest pose: their first frame tells.
    EXPECT_EQ(from_first_frame, 296);
    std::printf("least mean torso·Y of a clip: %.3f\n", least_mean);
}

TEST(UpAxisCorpus, EveryClipTurnedZUpIsToldZUpWithTheSameKeys) {
    POSESKETCH_REQUIRE_CORPUS();
    long frames = 0, differing = 0;
    for (const fs::path& path : corpus_files()) {
        const std::string text = file_text(path);
        const Seen y = run(text, path.string());
        const Seen z = run(turned_to_z_up(text, path.string()), path.string() + " (turned)");
        EXPECT_EQ(z.up, UpAxis::z) << path;
        EXPECT_TRUE(z.warnings.empty()) << path;
        ASSERT_EQ(z.keys.size(), y.keys.size()) << path;
        for (std::size_t f = 0; f < y.keys.size(); ++f) differing += z.keys[f] != y.keys[f];
        frames += static_cast<long>(y.keys.size());
    }
    EXPECT_EQ(frames, 82286);
    // The turn permutes the kinematics' numbers and flips signs, nothing
    // more, and the keys come out the same to the last frame.
    EXPECT_EQ(differing, 0) << differing << " of " << frames << " frames' keys differ";
    std::printf("keys differing after the turn: %ld of %ld frames\n", differing, frames);
}

}  // namespace
}  // namespace posesketch
