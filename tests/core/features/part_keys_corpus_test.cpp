// Keys on real frames: every rig of the shared corpus goes through the import
// path (process_clip), and each frame's keys are checked against a separate
// computation written here from the raw joint positions: its own body basis,
// its own angle formulas (acos instead of atan2) and its own quantization.
// The two may only disagree on an angle that lies within a hair of a cell
// boundary, where rounding decides.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "base/byte_source.h"
#include "features/body_frame.h"
#include "features/index_config.h"
#include "features/kinematics.h"
#include "features/part_keys.h"
#include "ingest/clip_pipeline.h"
#include "test_data.h"

namespace posesketch {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;
// How near a boundary (in degrees) an angle must be for a disagreement to be
// a rounding tie rather than a bug.
constexpr double kTieDeg = 1e-5;

// A few clips of every folder: first, middle and last by name, which in
// cmu-daz reaches the raw-ASF-named 16_xx rig and in cmu-iclone-cc both root
// layouts.
std::vector<std::filesystem::path> sample_clips() {
    std::vector<std::filesystem::path> picked;
    std::vector<std::filesystem::path> folders;
    for (const auto& entry : std::filesystem::directory_iterator(testing::corpus_dir()))
        if (entry.is_directory()) folders.push_back(entry.path());
    std::sort(folders.begin(), folders.end());
    for (const auto& folder : folders) {
        std::vector<std::filesystem::path> clips;
        for (const auto& entry : std::filesystem::directory_iterator(folder))
            if (entry.path().extension() == ".bvh") clips.push_back(entry.path());
        std::sort(clips.begin(), clips.end());
        if (clips.empty()) continue;
        for (std::size_t i : {std::size_t{0}, clips.size() / 2, clips.size() - 1})
            if (std::find(picked.begin(), picked.end(), clips[i]) == picked.end()) picked.push_back(clips[i]);
    }
    return picked;
}

// Cells [k·size, (k+1)·size) covering [0, range], counted rather than taken
// from a ceiling; the end of the range falls in the last (maybe narrower) cell.
int reference_count(double size, double range) {
    int count = 0;
    while (count * size < range - 1e-9) ++count;
    return count;
}

int reference_cell(double angle, double size, double range) {
    int cell = static_cast<int>(angle / size);  // angle >= 0, so truncation is floor
    return std::min(cell, reference_count(size, range) - 1);
}

double distance_to_boundary(double angle, double size) {
    double r = std::fmod(angle, size);
    return std::min(r, size - r);
}

struct ReferenceBone {
    double theta, phi;
};

// METHOD §2 from scratch: the front from the hips, the ground projections, θ
// from the cosine and the side, φ from the cosine with up. Vectors are rounded
// to float first, as the stored features are (body_frame.h).
struct ReferenceFrame {
    bool usable = false;
    std::array<ReferenceBone, kBoneCount> bones;
};

ReferenceFrame reference_angles(const RigMapping& m, const std::vector<glm::dvec3>& world) {
    const glm::dvec3 up(0, 1, 0);
    ReferenceFrame out;
    glm::dvec3 across = world[m[Role::left_hip]] - world[m[Role::right_hip]];
    // cross(across, up) written out for up = +Y: (-across.z, 0, across.x).
    glm::dvec3 front(-across.z, 0.0, across.x);
    double len = std::sqrt(front.x * front.x + front.z * front.z);
    if (!(len > 1e-6 * glm::length(across))) return out;  // hips along up: the fallback decides
    glm::dvec3 f = glm::dvec3(glm::vec3(front / len));
    f.y = 0;
    f /= std::sqrt(f.x * f.x + f.z * f.z);
    glm::dvec3 left(f.z, 0.0, -f.x);  // f turned 90° counter-clockwise seen from +Y
    for (int b = 0; b < kBoneCount; ++b) {
        Bone bone = static_cast<Bone>(b);
        glm::dvec3 v = glm::dvec3(glm::vec3(world[m[bone_to(bone)]] - world[m[bone_from(bone)]]));
        double length = glm::length(v);
        if (length == 0.0) return out;
        out.bones[b].phi = std::acos(std::clamp(v.y / length, -1.0, 1.0)) * kDeg;
        glm::dvec3 ground(v.x, 0.0, v.z);
        double ground_len = glm::length(ground);
        if (ground_len == 0.0) {
            out.bones[b].theta = 0.0;
        } else {
            double c = std::clamp(glm::dot(ground, f) / ground_len, -1.0, 1.0);
            double t = std::acos(c) * kDeg;  // 0..180, the side decides which half
            out.bones[b].theta = glm::dot(ground, left) >= 0.0 ? t : 360.0 - t;
            if (out.bones[b].theta >= 360.0) out.bones[b].theta = 0.0;
        }
    }
    out.usable = true;
    return out;
}

struct Tally {
    long frames = 0;
    long checked = 0;
    long ties = 0;         // disagreements on a boundary
    long mismatches = 0;   // disagreements elsewhere: bugs
};

class CheckingSink : public ClipSink {
public:
    CheckingSink(const IndexConfig& config, const std::string& clip, Tally& tally)
        : config_(config), clip_(clip), tally_(tally) {}

    void begin_clip(const Skeleton& skeleton, const RigMapping& mapping, const MotionHeader&, UpAxis) override {
        mapping_ = mapping;
        kinematics_ = std::make_unique<ForwardKinematics>(skeleton);
    }

    void frame(long index, const double* values, const BoneFrame* features,
               const std::array<PartKey, kPartCount>* keys) override {
        ASSERT_NE(keys, nullptr) << clip_ << ": the rig was not indexed";
        ASSERT_NE(features, nullptr);
        ++tally_.frames;
        frame_keys_.push_back(*keys);
        kinematics_->solve(values, world_);
        ReferenceFrame ref = reference_angles(mapping_, world_);
        if (!ref.usable) return;
        ++tally_.checked;
        for (int p = 0; p < kPartCount; ++p) compare_part(index, static_cast<Part>(p), ref, (*keys)[p]);
    }

    void segment(const Segment& s) override { segments_.push_back(s); }
    void end_clip(const ClipSummary&) override {}

    // The segments the import cut must be the maximal runs of its own keys.
    void check_segments() const {
        for (int p = 0; p < kPartCount; ++p) {
            long next = 0;
            PartKey previous = -1;
            for (const auto& s : segments_) {
                if (s.part != static_cast<Part>(p)) continue;
                ASSERT_EQ(s.start_frame, next) << clip_;
                for (long f = s.start_frame; f <= s.end_frame; ++f) ASSERT_EQ(frame_keys_[f][p], s.key) << clip_;
                ASSERT_NE(s.key, previous) << clip_;
                previous = s.key;
                next = s.end_frame + 1;
            }
            ASSERT_EQ(next, static_cast<long>(frame_keys_.size())) << clip_;
        }
    }

private:
    void compare_part(long index, Part part, const ReferenceFrame& ref, PartKey got) {
        KeyCells cells = unpack_key(got);
        auto bones = part_bones(part);
        for (int i = 0; i < 2; ++i) {
            const BoneCells& size = config_.cells[static_cast<int>(part)][i];
            const ReferenceBone& a = ref.bones[static_cast<int>(bones[i])];
            double cap = config_.polar_cap_for(part);
            bool polar = cap > 0 && (a.phi < cap || a.phi > 180 - cap);
            int want_h = polar ? reference_count(size.horizontal_deg, 360)
                               : reference_cell(a.theta, size.horizontal_deg, 360);
            int want_v = reference_cell(a.phi, size.vertical_deg, 180);
            bool h_ok = cells[2 * i] == want_h, v_ok = cells[2 * i + 1] == want_v;
            if (h_ok && v_ok) continue;
            // A tie: the angle that disagrees sits on one of its boundaries
            // (a cell edge, the polar cap's edge, or θ = 0/360).
            bool tie = true;
            if (!h_ok) {
                bool at_edge = distance_to_boundary(a.theta, size.horizontal_deg) < kTieDeg ||
                               a.theta < kTieDeg || a.theta > 360 - kTieDeg;
                bool at_cap = cap > 0 && (std::fabs(a.phi - cap) < kTieDeg || std::fabs(a.phi - (180 - cap)) < kTieDeg);
                tie = tie && (at_edge || at_cap);
            }
            if (!v_ok) tie = tie && distance_to_boundary(a.phi, size.vertical_deg) < kTieDeg;
            if (tie) {
                ++tally_.ties;
            } else {
                ++tally_.mismatches;
                ADD_FAILURE() << clip_ << " frame " << index << " " << part_name(part) << " bone " << i
                              << ": import gave " << key_text(got) << ", reference θ=" << a.theta
                              << " φ=" << a.phi << " -> cells " << want_h << "," << want_v;
            }
        }
    }

    const IndexConfig& config_;
    std::string clip_;
    Tally& tally_;
    RigMapping mapping_;
    std::unique_ptr<ForwardKinematics> kinematics_;
    std::vector<glm::dvec3> world_;
    std::vector<std::array<PartKey, kPartCount>> frame_keys_;
    std::vector<Segment> segments_;
};

void check_corpus(const IndexConfig& config) {
    Tally tally;
    std::map<std::string, long> frames_per_folder;
    for (const auto& path : sample_clips()) {
        std::string clip = path.parent_path().filename().string() + "/" + path.filename().string();
        ClipOptions options;
        options.index = config;
        CheckingSink sink(config, clip, tally);
        FileSource source(path.string());
        long before = tally.frames;
        process_clip(source, clip, options, sink);
        sink.check_segments();
        frames_per_folder[path.parent_path().filename().string()] += tally.frames - before;
        if (tally.mismatches > 20) FAIL() << "stopping after 20 mismatches";
    }
    for (const auto& [folder, frames] : frames_per_folder) EXPECT_GT(frames, 0) << folder;
    EXPECT_EQ(frames_per_folder.size(), 7u);
    EXPECT_EQ(tally.mismatches, 0);
    // Hips along the up axis would leave frames unchecked; real clips have none.
    EXPECT_EQ(tally.checked, tally.frames);
    // Ties are possible but must be rare (each is a bone-frame, of 10 per frame).
    EXPECT_LT(tally.ties, tally.checked / 1000 + 5);
    std::printf("config %s: %ld frames, %ld checked, %ld boundary ties\n", config.to_json().c_str(), tally.frames,
                tally.checked, tally.ties);
}

TEST(PartKeysOnCorpus, DefaultNinetyDegreeCells) {
    POSESKETCH_REQUIRE_CORPUS();
    check_corpus(IndexConfig{});
}

TEST(PartKeysOnCorpus, ThirtyDegreeCells) {
    POSESKETCH_REQUIRE_CORPUS();
    check_corpus(apply_index_config_json(IndexConfig{}, R"({"all": {"horizontal_deg": 30, "vertical_deg": 30}})"));
}

TEST(PartKeysOnCorpus, NonDividingCellsPerBoneWithAPolarCap) {
    POSESKETCH_REQUIRE_CORPUS();
    check_corpus(apply_index_config_json(
        IndexConfig{},
        R"({"all": {"horizontal_deg": [70, 45], "vertical_deg": [45, 70]}, "torso": {"vertical_deg": 20}, "polar_cap_deg": 15})"));
}

TEST(PartKeysOnCorpus, PartsWithCapsOfTheirOwn) {
    POSESKETCH_REQUIRE_CORPUS();
    // Each part's cap, not the shared one, decides its polar cells: the
    // reference takes the same per-part cap, so a key cut with the wrong cap
    // disagrees with it on the many near-vertical torsos and legs.
    check_corpus(apply_index_config_json(
        IndexConfig{}, R"({"polar_cap_deg": 15, "torso": {"polar_cap_deg": 5}, "right_leg": {"polar_cap_deg": 25}})"));
}

}  // namespace
}  // namespace posesketch
