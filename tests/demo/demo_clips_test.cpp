// The demo clips, as posesketch-demo-clips writes them: they parse, map onto
// every role, and their poses are what their names say. Poses are checked two
// ways: by joint positions from forward kinematics (hand-worked: "the elbow is
// level with the shoulder and to the performer's left, +X") and by METHOD §2's
// angles as the core computes them.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "base/byte_source.h"
#include "base/version.h"
#include "bvh/bvh_reader.h"
#include "features/body_frame.h"
#include "features/kinematics.h"
#include "ingest/clip_pipeline.h"
#include "rig/rig_mapping.h"
#include "rig/roles.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;
using testing::run_command;

const std::vector<std::string> kClipNames = {"standing", "t_pose",    "arms_raised", "walking",
                                             "squatting", "side_kick", "bow",         "wave"};

fs::path demo_program() { return testing::build_dir() / "posesketch-demo-clips"; }

std::string read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// One clip, solved: per frame the world positions and the core's angles.
struct SolvedClip {
    Skeleton skeleton;
    MotionHeader motion;
    RigMapping mapping;
    long rows = 0;
    std::vector<std::vector<glm::dvec3>> world;
    std::vector<BoneAngles> angles;

    glm::dvec3 at(long frame, Role role) const { return world[frame][mapping[role]]; }
    glm::dvec3 joint(long frame, const char* name) const { return world[frame][skeleton.find(name)]; }
    double theta(long frame, Bone b) const { return angles[frame].horizontal_deg[static_cast<int>(b)]; }
    double phi(long frame, Bone b) const { return angles[frame].vertical_deg[static_cast<int>(b)]; }
    long frames() const { return static_cast<long>(world.size()); }
    // The first frame where bone b is raised highest (smallest φ).
    long highest_frame(Bone b) const {
        long best = 0;
        for (long f = 0; f < frames(); ++f)
            if (phi(f, b) < phi(best, b)) best = f;
        return best;
    }
};

SolvedClip solve(const fs::path& path) {
    SolvedClip c;
    FileSource source(path.string());
    BvhReader reader(source, path.string());
    c.skeleton = reader.read_header();
    c.motion = reader.motion();
    c.mapping = map_rig(c.skeleton);
    if (!c.mapping.complete()) return c;
    ForwardKinematics fk(c.skeleton);
    std::vector<double> values(c.skeleton.channel_count);
    glm::vec3 previous_root{};
    while (reader.next_frame(values.data())) {
        std::vector<glm::dvec3> world;
        fk.solve(values.data(), world);
        const BoneFrame bones = extract_bone_frame(c.mapping, world, UpAxis::y,
                                                   c.rows > 0 ? &previous_root : nullptr);
        previous_root = bones.root_vector;
        c.angles.push_back(compute_angles(bones, UpAxis::y));
        c.world.push_back(std::move(world));
        ++c.rows;
    }
    return c;
}

constexpr double kDegreesPerRadian = 57.29577951308232;

// Distance between two angles on the circle, in degrees.
double circular_distance(double a, double b) {
    const double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

class DemoClipsTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        // ctest runs each test in its own process, possibly at once: a folder each.
        dir_ = new fs::path(testing::fresh_temp_dir("demo-clips"));
        std::string output;
        status_ = run_command(demo_program().string() + " " + dir_->string(), &output);
        output_ = new std::string(output);
        clips_ = new std::map<std::string, SolvedClip>;
        if (status_ != 0) return;
        for (const std::string& name : kClipNames)
            if (fs::exists(*dir_ / (name + ".bvh"))) (*clips_)[name] = solve(*dir_ / (name + ".bvh"));
    }
    static void TearDownTestSuite() {
        fs::remove_all(*dir_);
        delete dir_;
        delete output_;
        delete clips_;
    }
    void SetUp() override {
        ASSERT_TRUE(fs::exists(demo_program()))
            << demo_program() << " is missing: build the posesketch-demo-clips target first";
        ASSERT_EQ(status_, 0) << *output_;
    }
    const SolvedClip& clip(const std::string& name) {
        const auto it = clips_->find(name);
        EXPECT_NE(it, clips_->end()) << name << ".bvh was not written";
        static const SolvedClip empty;
        return it == clips_->end() ? empty : it->second;
    }

    static fs::path* dir_;
    static int status_;
    static std::string* output_;
    static std::map<std::string, SolvedClip>* clips_;
};

fs::path* DemoClipsTest::dir_ = nullptr;
int DemoClipsTest::status_ = -1;
std::string* DemoClipsTest::output_ = nullptr;
std::map<std::string, SolvedClip>* DemoClipsTest::clips_ = nullptr;

TEST_F(DemoClipsTest, WritesEveryClipAt30FpsForAFewSeconds) {
    std::vector<std::string> written;
    for (const auto& entry : fs::directory_iterator(*dir_)) written.push_back(entry.path().filename().string());
    std::sort(written.begin(), written.end());
    std::vector<std::string> expected;
    for (const std::string& n : kClipNames) expected.push_back(n + ".bvh");
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(written, expected);  // nothing else left behind, no .partial files

    for (const std::string& name : kClipNames) {
        const SolvedClip& c = clip(name);
        EXPECT_NEAR(c.motion.frame_time, 1.0 / 30.0, 1e-9) << name;
        EXPECT_EQ(c.rows, c.motion.frame_count) << name;
        const double seconds = c.motion.frame_count * c.motion.frame_time;
        EXPECT_GE(seconds, 2.5) << name;
        EXPECT_LE(seconds, 6.0) << name;
    }
}

TEST_F(DemoClipsTest, RigMapsEveryRoleOntoTheExpectedJoints) {
    // LeftShoulder is the clavicle in this rig, as in MotionBuilder exports:
    // the shoulder role must land on LeftArm, the elbow's parent.
    const std::map<Role, std::string> expected = {
        {Role::pelvis, "Hips"},          {Role::neck, "Neck"},
        {Role::head, "Head"},            {Role::left_shoulder, "LeftArm"},
        {Role::left_elbow, "LeftForeArm"}, {Role::left_wrist, "LeftHand"},
        {Role::right_shoulder, "RightArm"}, {Role::right_elbow, "RightForeArm"},
        {Role::right_wrist, "RightHand"}, {Role::left_hip, "LeftUpLeg"},
        {Role::left_knee, "LeftLeg"},    {Role::left_ankle, "LeftFoot"},
        {Role::right_hip, "RightUpLeg"}, {Role::right_knee, "RightLeg"},
        {Role::right_ankle, "RightFoot"}};
    for (const std::string& name : kClipNames) {
        const SolvedClip& c = clip(name);
        ASSERT_TRUE(c.mapping.complete()) << name;
        for (const auto& [role, joint] : expected)
            EXPECT_EQ(c.skeleton.joints[c.mapping[role]].name, joint) << name << " " << role_name(role);
    }
}

TEST_F(DemoClipsTest, OutputIsByteIdenticalOnEveryRun) {
    const fs::path again = testing::fresh_temp_dir("demo-again");
    std::string output;
    ASSERT_EQ(run_command(demo_program().string() + " " + again.string(), &output), 0) << output;
    // Running over existing files replaces them with the same bytes.
    ASSERT_EQ(run_command(demo_program().string() + " " + again.string(), &output), 0) << output;
    for (const std::string& name : kClipNames)
        EXPECT_EQ(read_bytes(*dir_ / (name + ".bvh")), read_bytes(again / (name + ".bvh"))) << name;
    fs::remove_all(again);
}

TEST_F(DemoClipsTest, MotionIsSmoothAndStaysAboveTheGround) {
    for (const std::string& name : kClipNames) {
        const SolvedClip& c = clip(name);
        double worst_turn = 0.0, lowest = 1e9;
        for (long f = 0; f < c.frames(); ++f) {
            for (const glm::dvec3& p : c.world[f]) lowest = std::min(lowest, p.y);
            if (f == 0) continue;
            for (int b = 0; b < kBoneCount; ++b) {
                const Role from = bone_from(static_cast<Bone>(b)), to = bone_to(static_cast<Bone>(b));
                const glm::dvec3 u = glm::normalize(c.at(f - 1, to) - c.at(f - 1, from));
                const glm::dvec3 v = glm::normalize(c.at(f, to) - c.at(f, from));
                worst_turn = std::max(worst_turn, std::acos(std::clamp(glm::dot(u, v), -1.0, 1.0)) * kDegreesPerRadian);
            }
        }
        // 20 degrees in 1/30 s is 600 degrees per second: a fast kick, not a jump cut.
        EXPECT_LT(worst_turn, 20.0) << name;
        EXPECT_GT(lowest, -0.5) << name << ": a joint goes below the floor (y = 0)";
    }
}

// What an import checks of a take (the up axis, limbs straight all along)
// finds nothing to say of the demo's own clips.
TEST_F(DemoClipsTest, ImportWarnsOfNothing) {
    for (const std::string& name : kClipNames) {
        FileSource source((*dir_ / (name + ".bvh")).string());
        struct Discard final : ClipSink {
            ClipSummary summary;
            UpAxis up = UpAxis::z;
            void begin_clip(const Skeleton&, const RigMapping&, const MotionHeader&, UpAxis u) override { up = u; }
            void frame(long, const double*, const BoneFrame*, const std::array<PartKey, kPartCount>*) override {}
            void segment(const Segment&) override {}
            void end_clip(const ClipSummary& s) override { summary = s; }
        } sink;
        process_clip(source, name + ".bvh", {}, sink);
        EXPECT_EQ(sink.up, UpAxis::y) << name;
        for (const ClipWarning& w : sink.summary.warnings) ADD_FAILURE() << warning_text(name + ".bvh", w);
    }
}

TEST_F(DemoClipsTest, TPoseHoldsBothArmsOutToTheSides) {
    const SolvedClip& c = clip("t_pose");
    ASSERT_GT(c.frames(), 0);
    for (long f = 0; f < c.frames(); ++f) {
        // Hand-worked: facing +Z with Y up, the performer's left is +X.
        const glm::dvec3 ls = c.at(f, Role::left_shoulder), le = c.at(f, Role::left_elbow);
        const glm::dvec3 rs = c.at(f, Role::right_shoulder), re = c.at(f, Role::right_elbow);
        // Level within a centimetre: 1° below the horizontal.
        EXPECT_NEAR(le.y, ls.y, 1.0) << f;
        EXPECT_NEAR(re.y, rs.y, 1.0) << f;
        EXPECT_GT(le.x - ls.x, 25.0) << f;
        EXPECT_LT(re.x - rs.x, -25.0) << f;
        EXPECT_NEAR(c.at(f, Role::left_wrist).y, ls.y, 1.5) << f;
        for (Bone b : {Bone::left_upper_arm, Bone::left_forearm, Bone::right_upper_arm, Bone::right_forearm})
            EXPECT_NEAR(c.phi(f, b), 91.0, 0.2) << f;
        // The elbows 3° off straight, the forearms forward of the upper arms.
        EXPECT_NEAR(c.theta(f, Bone::left_upper_arm), 94.0, 0.5) << f;
        EXPECT_NEAR(c.theta(f, Bone::left_forearm), 91.0, 0.5) << f;
        EXPECT_NEAR(c.theta(f, Bone::right_upper_arm), 271.0, 0.5) << f;
        EXPECT_NEAR(c.theta(f, Bone::right_forearm), 274.0, 0.5) << f;
        // The knees 2° off straight: the thighs 3° forward, the shins 1°.
        for (Bone b : {Bone::left_thigh, Bone::right_thigh}) EXPECT_NEAR(c.phi(f, b), 177.0, 0.1) << f;
        for (Bone b : {Bone::left_shin, Bone::right_shin}) EXPECT_NEAR(c.phi(f, b), 179.0, 0.1) << f;
    }
}

TEST_F(DemoClipsTest, StandingKeepsArmsDownLegsStraightTorsoUpright) {
    const SolvedClip& c = clip("standing");
    for (long f = 0; f < c.frames(); ++f) {
        EXPECT_GT(c.phi(f, Bone::left_upper_arm), 160.0) << f;
        EXPECT_GT(c.phi(f, Bone::right_upper_arm), 160.0) << f;
        EXPECT_GT(c.phi(f, Bone::left_thigh), 160.0) << f;
        EXPECT_GT(c.phi(f, Bone::right_thigh), 160.0) << f;
        EXPECT_LT(c.phi(f, Bone::torso), 10.0) << f;
        // Leaning a little forward keeps θ at the front rather than noise.
        EXPECT_LT(circular_distance(c.theta(f, Bone::torso), 0.0), 45.0) << f;
    }
}

TEST_F(DemoClipsTest, ArmsRaisedGoOverTheHeadAndComeDown) {
    const SolvedClip& c = clip("arms_raised");
    ASSERT_GT(c.frames(), 0);
    const long top = c.highest_frame(Bone::left_upper_arm);
    EXPECT_LT(c.phi(top, Bone::left_upper_arm), 30.0);
    EXPECT_LT(c.phi(top, Bone::right_upper_arm), 30.0);
    EXPECT_LT(c.phi(top, Bone::left_forearm), 30.0);
    // Over the head: both wrists above the head joint.
    EXPECT_GT(c.at(top, Role::left_wrist).y, c.at(top, Role::head).y + 20.0);
    EXPECT_GT(c.at(top, Role::right_wrist).y, c.at(top, Role::head).y + 20.0);
    // Through the sides, each arm on its own side.
    EXPECT_GT(c.at(top, Role::left_wrist).x, c.at(top, Role::right_wrist).x);
    // Down at the start and the end.
    for (long f : {0L, c.frames() - 1}) {
        EXPECT_GT(c.phi(f, Bone::left_upper_arm), 150.0) << f;
        EXPECT_GT(c.phi(f, Bone::right_upper_arm), 150.0) << f;
    }
}

TEST_F(DemoClipsTest, WalkingMovesForwardWithAlternatingFeet) {
    const SolvedClip& c = clip("walking");
    ASSERT_GT(c.frames(), 0);
    const long last = c.frames() - 1;
    EXPECT_GT(c.at(last, Role::pelvis).z - c.at(0, Role::pelvis).z, 300.0);
    EXPECT_NEAR(c.at(last, Role::pelvis).x, c.at(0, Role::pelvis).x, 1.0);
    int left_ahead = 0, right_ahead = 0, left_arm_front = 0, left_arm_back = 0;
    for (long f = 0; f < c.frames(); ++f) {
        const double gap = c.at(f, Role::left_ankle).z - c.at(f, Role::right_ankle).z;
        if (gap > 30.0) ++left_ahead;
        if (gap < -30.0) ++right_ahead;
        // Facing +Z throughout: the body's front stays within a few degrees.
        EXPECT_LT(circular_distance(c.theta(f, Bone::torso), 0.0), 45.0) << f;
        const double arm = c.theta(f, Bone::left_upper_arm);
        if (circular_distance(arm, 0.0) < 60.0) ++left_arm_front;
        if (circular_distance(arm, 180.0) < 60.0) ++left_arm_back;
    }
    EXPECT_GT(left_ahead, 20);
    EXPECT_GT(right_ahead, 20);
    EXPECT_GT(left_arm_front, 20);
    EXPECT_GT(left_arm_back, 20);
}

TEST_F(DemoClipsTest, SquattingLowersTheHipsWithThighsNearHorizontal) {
    const SolvedClip& c = clip("squatting");
    ASSERT_GT(c.frames(), 0);
    long bottom = 0;
    for (long f = 0; f < c.frames(); ++f)
        if (c.at(f, Role::pelvis).y < c.at(bottom, Role::pelvis).y) bottom = f;
    EXPECT_LT(c.at(bottom, Role::pelvis).y, c.at(0, Role::pelvis).y - 30.0);
    for (Bone b : {Bone::left_thigh, Bone::right_thigh}) {
        EXPECT_LT(c.phi(bottom, b), 125.0);
        EXPECT_LT(circular_distance(c.theta(bottom, b), 0.0), 30.0);  // knees forward
    }
    // Feet stay planted.
    EXPECT_NEAR(c.at(bottom, Role::left_ankle).y, c.at(0, Role::left_ankle).y, 0.5);
    EXPECT_NEAR(c.at(bottom, Role::left_ankle).z, c.at(0, Role::left_ankle).z, 0.5);
}

TEST_F(DemoClipsTest, SideKickRaisesTheRightThighToThePerformersRight) {
    const SolvedClip& c = clip("side_kick");
    ASSERT_GT(c.frames(), 0);
    const long peak = c.highest_frame(Bone::right_thigh);
    EXPECT_NEAR(c.theta(peak, Bone::right_thigh), 270.0, 10.0);
    EXPECT_NEAR(c.phi(peak, Bone::right_thigh), 90.0, 10.0);
    EXPECT_NEAR(c.theta(peak, Bone::right_shin), 270.0, 10.0);
    EXPECT_NEAR(c.phi(peak, Bone::right_shin), 90.0, 15.0);
    // Hand-worked: the performer's right is -X; the foot is far out there,
    // about as high as the hip, while the left leg stands.
    const glm::dvec3 hip = c.at(peak, Role::right_hip), ankle = c.at(peak, Role::right_ankle);
    EXPECT_LT(ankle.x - hip.x, -70.0);
    EXPECT_NEAR(ankle.y, hip.y, 15.0);
    EXPECT_GT(c.phi(peak, Bone::left_thigh), 160.0);
    EXPECT_GT(c.phi(peak, Bone::left_shin), 160.0);
    // The left leg never kicks.
    for (long f = 0; f < c.frames(); ++f) EXPECT_GT(c.phi(f, Bone::left_thigh), 160.0) << f;
}

TEST_F(DemoClipsTest, BowBendsTheTorsoForward) {
    const SolvedClip& c = clip("bow");
    ASSERT_GT(c.frames(), 0);
    long deepest = 0;
    for (long f = 0; f < c.frames(); ++f)
        if (c.phi(f, Bone::torso) > c.phi(deepest, Bone::torso)) deepest = f;
    EXPECT_GT(c.phi(deepest, Bone::torso), 45.0);
    EXPECT_LT(circular_distance(c.theta(deepest, Bone::torso), 0.0), 10.0);
    // The head hangs: below the neck, pointing forward and down.
    EXPECT_GT(c.phi(deepest, Bone::head), 95.0);
    EXPECT_LT(c.at(deepest, Role::head).y, c.at(deepest, Role::neck).y);
    EXPECT_LT(c.phi(0, Bone::head), 20.0);
    // Forward is +Z: the neck is well ahead of the pelvis, and the head lower than standing.
    EXPECT_GT(c.at(deepest, Role::neck).z - c.at(deepest, Role::pelvis).z, 25.0);
    EXPECT_LT(c.at(deepest, Role::head).y, c.at(0, Role::head).y - 15.0);
    EXPECT_LT(c.phi(0, Bone::torso), 10.0);
    EXPECT_LT(c.phi(c.frames() - 1, Bone::torso), 10.0);
}

TEST_F(DemoClipsTest, WaveRaisesTheRightArmAndSwingsTheForearm) {
    const SolvedClip& c = clip("wave");
    ASSERT_GT(c.frames(), 0);
    long raised = 0;
    double wrist_min = 1e9, wrist_max = -1e9;
    int direction_changes = 0;
    double previous_dx = 0.0, previous_step = 0.0;
    for (long f = 0; f < c.frames(); ++f) {
        EXPECT_GT(c.phi(f, Bone::left_upper_arm), 150.0) << f;  // the left arm hangs
        const bool up = c.phi(f, Bone::right_forearm) < 45.0;
        if (!up) continue;
        ++raised;
        EXPECT_NEAR(c.theta(f, Bone::right_upper_arm), 270.0, 20.0) << f;
        EXPECT_GT(c.at(f, Role::right_wrist).y, c.at(f, Role::right_shoulder).y) << f;
        // Side to side: the wrist's x relative to the elbow goes back and forth.
        const double dx = c.at(f, Role::right_wrist).x - c.at(f, Role::right_elbow).x;
        wrist_min = std::min(wrist_min, dx);
        wrist_max = std::max(wrist_max, dx);
        const double step = dx - previous_dx;
        if (raised > 1 && std::abs(step) > 1e-3) {
            if (previous_step != 0.0 && (step > 0) != (previous_step > 0)) ++direction_changes;
            previous_step = step;
        }
        previous_dx = dx;
    }
    EXPECT_GT(raised, 45);  // over 1.5 s with the forearm up
    EXPECT_GT(wrist_max - wrist_min, 8.0);
    EXPECT_GE(direction_changes, 4);
}

TEST(DemoClipsProgram, RejectsBadArgumentsAndUnwritableFolders) {
    ASSERT_TRUE(fs::exists(demo_program())) << demo_program() << " is missing";
    std::string output;
    EXPECT_EQ(run_command(demo_program().string(), &output), 2);
    EXPECT_NE(output.find("usage: posesketch-demo-clips OUTDIR"), std::string::npos) << output;
    output.clear();
    EXPECT_EQ(run_command(demo_program().string() + " --version", &output), 0);
    EXPECT_EQ(output, std::string("posesketch-demo-clips ") + version() + "\n");

    const fs::path dir = testing::fresh_temp_dir("demo-bad");
    const fs::path file = dir / "a-file";
    std::ofstream(file) << "x";
    output.clear();
    EXPECT_EQ(run_command(demo_program().string() + " " + (file / "sub").string(), &output), 1);
    EXPECT_NE(output.find("posesketch-demo-clips: "), std::string::npos) << output;
    EXPECT_NE(output.find("a-file/sub"), std::string::npos) << output;
    fs::remove_all(dir);
}

}  // namespace
}  // namespace posesketch
