// The rig mapping on real files: one file of every rig checked joint by joint,
// generated Mixamo and MakeHuman rigs, and every clip of the corpus mapped
// completely.
#include "rig/rig_mapping.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "base/byte_source.h"
#include "bvh/bvh_reader.h"
#include "bvh/bvh_writer.h"
#include "features/body_frame.h"
#include "features/kinematics.h"
#include "ingest/clip_pipeline.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;

// Expected joint names for all fifteen roles, in role order; the side-free
// roles first, then right/left "shoulder elbow wrist" and "hip knee ankle".
struct Expected {
    const char* file;
    const char* pelvis;
    const char* neck;
    const char* head;
    const char* arm[2][3];  // [right, left][shoulder, elbow, wrist]
    const char* leg[2][3];  // [right, left][hip, knee, ankle]
};

const Expected kRigs[] = {
    {"bandai-namco-1/dataset-1_bow_active_001.bvh", "Hips", "Neck", "Head",
     {{"UpperArm_R", "LowerArm_R", "Hand_R"}, {"UpperArm_L", "LowerArm_L", "Hand_L"}},
     {{"UpperLeg_R", "LowerLeg_R", "Foot_R"}, {"UpperLeg_L", "LowerLeg_L", "Foot_L"}}},
    {"bandai-namco-2/dataset-2_walk_normal_001.bvh", "Hips", "Neck", "Head",
     {{"UpperArm_R", "LowerArm_R", "Hand_R"}, {"UpperArm_L", "LowerArm_L", "Hand_L"}},
     {{"UpperLeg_R", "LowerLeg_R", "Foot_R"}, {"UpperLeg_L", "LowerLeg_L", "Foot_L"}}},
    {"cmu-daz/02_01.bvh", "hip", "neck", "head",
     {{"rShldr", "rForeArm", "rHand"}, {"lShldr", "lForeArm", "lHand"}},
     {{"rThigh", "rShin", "rFoot"}, {"lThigh", "lShin", "lFoot"}}},
    {"cmu-daz/16_01.bvh", "hip", "lowerneck", "head",
     {{"rhumerus", "rradius", "rwrist"}, {"lhumerus", "lradius", "lwrist"}},
     {{"rfemur", "rtibia", "rfoot"}, {"lfemur", "ltibia", "lfoot"}}},
    // Two root layouts: RL_BoneRoot above CC_Base_Hip, and CC_Base_Hip as ROOT.
    {"cmu-iclone-cc/002_01.bvh", "CC_Base_Pelvis", "CC_Base_NeckTwist01", "CC_Base_Head",
     {{"CC_Base_R_Upperarm", "CC_Base_R_Forearm", "CC_Base_R_Hand"},
      {"CC_Base_L_Upperarm", "CC_Base_L_Forearm", "CC_Base_L_Hand"}},
     {{"CC_Base_R_Thigh", "CC_Base_R_Calf", "CC_Base_R_Foot"},
      {"CC_Base_L_Thigh", "CC_Base_L_Calf", "CC_Base_L_Foot"}}},
    {"cmu-iclone-cc/005_03.bvh", "CC_Base_Pelvis", "CC_Base_NeckTwist01", "CC_Base_Head",
     {{"CC_Base_R_Upperarm", "CC_Base_R_Forearm", "CC_Base_R_Hand"},
      {"CC_Base_L_Upperarm", "CC_Base_L_Forearm", "CC_Base_L_Hand"}},
     {{"CC_Base_R_Thigh", "CC_Base_R_Calf", "CC_Base_R_Foot"},
      {"CC_Base_L_Thigh", "CC_Base_L_Calf", "CC_Base_L_Foot"}}},
    // RightShoulder is the clavicle here...
    {"cmu-mb/02_01.bvh", "Hips", "Neck", "Head",
     {{"RightArm", "RightForeArm", "RightHand"}, {"LeftArm", "LeftForeArm", "LeftHand"}},
     {{"RightUpLeg", "RightLeg", "RightFoot"}, {"LeftUpLeg", "LeftLeg", "LeftFoot"}}},
    // ...and the upper arm here.
    {"cmu-3dsmax/131_01.bvh", "Hips", "lowerneck", "Head",
     {{"RightShoulder", "RightElbow", "RightWrist"}, {"LeftShoulder", "LeftElbow", "LeftWrist"}},
     {{"RightHip", "RightKnee", "RightAnkle"}, {"LeftHip", "LeftKnee", "LeftAnkle"}}},
    {"xia-style/angry_13_000.bvh", "Hips", "Neck", "Head",
     {{"RightArm", "RightForeArm", "RightHand"}, {"LeftArm", "LeftForeArm", "LeftHand"}},
     {{"RightUpLeg", "RightLeg", "RightFoot"}, {"LeftUpLeg", "LeftLeg", "LeftFoot"}}},
};

std::map<Role, std::string> expected_roles(const Expected& e) {
    std::map<Role, std::string> m{{Role::pelvis, e.pelvis}, {Role::neck, e.neck}, {Role::head, e.head}};
    const Role arms[2][3] = {{Role::right_shoulder, Role::right_elbow, Role::right_wrist},
                             {Role::left_shoulder, Role::left_elbow, Role::left_wrist}};
    const Role legs[2][3] = {{Role::right_hip, Role::right_knee, Role::right_ankle},
                             {Role::left_hip, Role::left_knee, Role::left_ankle}};
    for (int side = 0; side < 2; ++side)
        for (int k = 0; k < 3; ++k) {
            m[arms[side][k]] = e.arm[side][k];
            m[legs[side][k]] = e.leg[side][k];
        }
    return m;
}

void expect_names(const Skeleton& s, const RigMapping& m, const std::map<Role, std::string>& expected,
                  const std::string& what) {
    for (const auto& [role, name] : expected) {
        const int j = m[role];
        EXPECT_EQ(j < 0 ? std::string("(unmapped)") : s.joints[j].name, name)
            << what << ": " << role_name(role);
    }
}

// Fraction of frames in which the mapped left shoulder lies on the
// performer's left of the right one, judged by the front the hips give. A
// swapped side in the arm mapping (or in the hips) drives it towards 0.
double left_arm_on_left(BvhReader& reader, const RigMapping& m) {
    const Skeleton& s = reader.skeleton();
    ForwardKinematics fk(s);
    std::vector<double> values(s.channel_count);
    std::vector<glm::dvec3> world;
    long frames = 0, agree = 0;
    while (reader.next_frame(values.data())) {
        fk.solve(values.data(), world);
        const BoneFrame f = extract_bone_frame(m, world, UpAxis::y, nullptr);
        const glm::dvec3 left = glm::cross(glm::dvec3(0, 1, 0), glm::dvec3(f.root_vector));
        const glm::dvec3 across = world[m[Role::left_shoulder]] - world[m[Role::right_shoulder]];
        agree += glm::dot(across, left) > 0;
        ++frames;
    }
    return frames ? static_cast<double>(agree) / frames : 0.0;
}

TEST(RigMappingCorpus, OneFileOfEveryRigByJointName) {
    POSESKETCH_REQUIRE_CORPUS();
    std::vector<std::string> rigs_seen;
    for (const Expected& e : kRigs) {
        const fs::path path = testing::corpus_dir() / e.file;
        FileSource source(path.string());
        BvhReader reader(source, path.string());
        const Skeleton& s = reader.read_header();
        const RigMapping m = map_rig(s);
        EXPECT_TRUE(m.complete()) << e.file << ": missing " << m.missing_text();
        expect_names(s, m, expected_roles(e), e.file);
        if (m.complete()) {
            const double share = left_arm_on_left(reader, m);
            EXPECT_GT(share, 0.9) << e.file;
        }
        rigs_seen.push_back(fs::path(e.file).parent_path().string());
    }
    // Every rig folder of the corpus has a row above.
    for (const auto& entry : fs::directory_iterator(testing::corpus_dir()))
        if (entry.is_directory()) {
            EXPECT_NE(std::find(rigs_seen.begin(), rigs_seen.end(), entry.path().filename().string()),
                      rigs_seen.end())
                << entry.path();
        }
}

TEST(RigMappingCorpus, EveryClipMapsCompletely) {
    POSESKETCH_REQUIRE_CORPUS();
    int clips = 0;
    for (const auto& folder : fs::directory_iterator(testing::corpus_dir())) {
        if (!folder.is_directory()) continue;
        for (const auto& entry : fs::directory_iterator(folder.path())) {
            if (entry.path().extension() != ".bvh") continue;
            FileSource source(entry.path().string());
            BvhReader reader(source, entry.path().string());
            const RigMapping m = map_rig(reader.read_header());
            EXPECT_TRUE(m.complete()) << entry.path() << ": missing " << m.missing_text();
            // Strong torso twists (a run in cmu-daz/09_10 turns the shoulders past
            // 90° from the hips in 14% of its frames) are real; swapped sides
            // would give nearly 0.
            if (m.complete()) {
                EXPECT_GT(left_arm_on_left(reader, m), 0.75) << entry.path();
            }
            ++clips;
        }
    }
    EXPECT_EQ(clips, 375);  // MANIFEST
}

// Mixamo exports name every joint "mixamorig:..." (none are staged); the rig
// is written out as BVH here so that it also goes through the reader.
std::string mixamo_bvh() {
    struct J {
        const char* name;
        int depth;
        const char* offset;
    };
    const J joints[] = {
        {"Hips", 0, "0 100 0"},          {"Spine", 1, "0 10 0"},
        {"Spine1", 2, "0 12 0"},         {"Spine2", 3, "0 12 0"},
        {"Neck", 4, "0 15 0"},           {"Head", 5, "0 10 0"},
        {"HeadTop_End", 6, "0 18 0"},    {"LeftShoulder", 4, "6 12 0"},
        {"LeftArm", 5, "12 0 0"},        {"LeftForeArm", 6, "26 0 0"},
        {"LeftHand", 7, "24 0 0"},       {"LeftHandThumb1", 8, "3 0 3"},
        {"LeftHandIndex1", 8, "9 0 1"},  {"RightShoulder", 4, "-6 12 0"},
        {"RightArm", 5, "-12 0 0"},      {"RightForeArm", 6, "-26 0 0"},
        {"RightHand", 7, "-24 0 0"},     {"RightHandMiddle1", 8, "-9 0 0"},
        {"LeftUpLeg", 1, "9 -6 0"},      {"LeftLeg", 2, "0 -42 0"},
        {"LeftFoot", 3, "0 -40 0"},      {"LeftToeBase", 4, "0 -6 12"},
        {"LeftToe_End", 5, "0 0 6"},     {"RightUpLeg", 1, "-9 -6 0"},
        {"RightLeg", 2, "0 -42 0"},      {"RightFoot", 3, "0 -40 0"},
        {"RightToeBase", 4, "0 -6 12"},  {"RightToe_End", 5, "0 0 6"},
    };
    std::string text = "HIERARCHY\n";
    int open = 0;
    int channels = 0;
    for (const J& j : joints) {
        while (open > j.depth) {
            --open;
            text += std::string(open, '\t') + "}\n";
        }
        const std::string pad(j.depth, '\t');
        text += pad + (j.depth == 0 ? "ROOT" : "JOINT") + " mixamorig:" + j.name + "\n" + pad + "{\n";
        text += pad + "\tOFFSET " + j.offset + "\n";
        if (j.depth == 0) {
            text += pad + "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
            channels += 6;
        } else {
            text += pad + "\tCHANNELS 3 Zrotation Xrotation Yrotation\n";
            channels += 3;
        }
        open = j.depth + 1;
    }
    while (open > 0) {
        --open;
        text += std::string(open, '\t') + "}\n";
    }
    text += "MOTION\nFrames: 1\nFrame Time: 0.0333333\n";
    for (int i = 0; i < channels; ++i) text += i == 1 ? "100 " : "0 ";
    text += "\n";
    return text;
}

TEST(RigMappingCorpus, GeneratedMixamoRig) {
    const std::string text = mixamo_bvh();
    MemorySource source(text);
    BvhReader reader(source, "mixamo.bvh");
    const Skeleton& s = reader.read_header();
    ASSERT_EQ(s.find("mixamorig:LeftHand") >= 0, true);
    const RigMapping m = map_rig(s);
    EXPECT_TRUE(m.complete()) << m.missing_text();
    expect_names(s, m,
                 {{Role::pelvis, "mixamorig:Hips"},
                  {Role::neck, "mixamorig:Neck"},
                  {Role::head, "mixamorig:Head"},
                  {Role::right_shoulder, "mixamorig:RightArm"},
                  {Role::right_elbow, "mixamorig:RightForeArm"},
                  {Role::right_wrist, "mixamorig:RightHand"},
                  {Role::left_shoulder, "mixamorig:LeftArm"},
                  {Role::left_elbow, "mixamorig:LeftForeArm"},
                  {Role::left_wrist, "mixamorig:LeftHand"},
                  {Role::right_hip, "mixamorig:RightUpLeg"},
                  {Role::right_knee, "mixamorig:RightLeg"},
                  {Role::right_ankle, "mixamorig:RightFoot"},
                  {Role::left_hip, "mixamorig:LeftUpLeg"},
                  {Role::left_knee, "mixamorig:LeftLeg"},
                  {Role::left_ankle, "mixamorig:LeftFoot"}},
                 "mixamo");
    // The rest pose: T-pose, facing +Z, left arm along +X.
    ForwardKinematics fk(s);
    std::vector<double> values(s.channel_count);
    ASSERT_TRUE(reader.next_frame(values.data()));
    std::vector<glm::dvec3> world;
    fk.solve(values.data(), world);
    const BoneFrame f = extract_bone_frame(m, world, UpAxis::y, nullptr);
    EXPECT_EQ(f.root_vector, glm::vec3(0, 0, 1));
    const BoneAngles a = compute_angles(f, UpAxis::y);
    EXPECT_NEAR(a.horizontal_deg[static_cast<int>(Bone::left_upper_arm)], 90.0, 1e-9);
    EXPECT_NEAR(a.horizontal_deg[static_cast<int>(Bone::right_forearm)], 270.0, 1e-9);
    EXPECT_NEAR(a.vertical_deg[static_cast<int>(Bone::left_shin)], 180.0, 1e-9);
    EXPECT_NEAR(a.vertical_deg[static_cast<int>(Bone::torso)], 0.0, 1e-9);
}

// A Y-up rig written as BVH, ROOT with 6 channels, the other joints with
// "Zrotation Xrotation Yrotation" whose values zxy(joint, frame) gives.
struct RigJoint {
    std::string name;
    int parent;
    glm::dvec3 offset;
};

std::string rig_bvh(const std::vector<RigJoint>& joints, int frames,
                    const std::function<glm::dvec3(int joint, int frame)>& zxy) {
    std::vector<std::vector<int>> children(joints.size());
    for (std::size_t j = 1; j < joints.size(); ++j) children[joints[j].parent].push_back(static_cast<int>(j));
    std::vector<int> order;  // file order: depth first, as the text nests them
    std::string text = "HIERARCHY\n";
    const std::function<void(int, int)> write = [&](int j, int depth) {
        const std::string pad(depth, '\t');
        const RigJoint& joint = joints[j];
        text += pad + (j == 0 ? "ROOT " : "JOINT ") + joint.name + "\n" + pad + "{\n" + pad + "\tOFFSET " +
                format_number(joint.offset.x) + " " + format_number(joint.offset.y) + " " +
                format_number(joint.offset.z) + "\n" + pad + "\tCHANNELS " +
                (j == 0 ? "6 Xposition Yposition Zposition " : "3 ") + "Zrotation Xrotation Yrotation\n";
        order.push_back(j);
        for (int c : children[j]) write(c, depth + 1);
        text += pad + "}\n";
    };
    write(0, 0);
    text += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0333333\n";
    for (int f = 0; f < frames; ++f) {
        // The root walks along +Z; its position channels add to its OFFSET.
        std::string row = "0 0 " + format_number(0.5 * f);
        for (int j : order) {
            const glm::dvec3 r = zxy(j, f);
            row += " " + format_number(r.x) + " " + format_number(r.y) + " " + format_number(r.z);
        }
        text += row + "\n";
    }
    return text;
}

// MakeHuman's default rig, abridged: every limb bone split in two joints,
// the neck in three. Standing in a T-pose, facing +Z.
std::vector<RigJoint> makehuman_joints() {
    std::vector<RigJoint> j = {{"root", -1, {0, 100, 0}},  {"spine05", 0, {0, 5, 0}}, {"spine04", 1, {0, 8, 0}},
                               {"spine03", 2, {0, 8, 0}},   {"spine02", 3, {0, 8, 0}}, {"spine01", 4, {0, 8, 0}},
                               {"neck01", 5, {0, 6, 0}},    {"neck02", 6, {0, 3, 0}},  {"neck03", 7, {0, 3, 0}},
                               {"head", 8, {0, 4, 0}}};
    for (const double x : {1.0, -1.0}) {
        const std::string s = x > 0 ? ".L" : ".R";
        auto add = [&](const std::string& name, const std::string& parent, glm::dvec3 offset) {
            int p = 0;
            for (std::size_t i = 0; i < j.size(); ++i)
                if (j[i].name == parent) p = static_cast<int>(i);
            j.push_back({name + s, p, offset});
        };
        add("clavicle", "spine01", {3 * x, 4, 0});
        add("shoulder01", "clavicle" + s, {8 * x, 0, 0});
        add("upperarm01", "shoulder01" + s, {4 * x, 0, 0});
        add("upperarm02", "upperarm01" + s, {14 * x, 0, 0});
        add("lowerarm01", "upperarm02" + s, {14 * x, 0, 0});
        add("lowerarm02", "lowerarm01" + s, {12 * x, 0, 0});
        add("wrist", "lowerarm02" + s, {12 * x, 0, 0});
        add("finger2-1", "wrist" + s, {8 * x, 0, 0});
        add("pelvis", "root", {9 * x, -4, 0});
        add("upperleg01", "pelvis" + s, {0, -2, 0});
        add("upperleg02", "upperleg01" + s, {0, -21, 0});
        add("lowerleg01", "upperleg02" + s, {0, -21, 0});
        add("lowerleg02", "lowerleg01" + s, {0, -20, 0});
        add("foot", "lowerleg02" + s, {0, -20, 0});
        add("toe1-1", "foot" + s, {0, -6, 12});
    }
    return j;
}

// Elbows and knees bend and unbend; the second joint of each split bone only
// twists about the bone (X for the arms, Y for the legs), as such joints do.
std::string makehuman_bvh(int frames) {
    const std::vector<RigJoint> joints = makehuman_joints();
    return rig_bvh(joints, frames, [&](int j, int f) {
        const std::string& name = joints[j].name;
        const double side = name.size() > 2 && name.substr(name.size() - 2) == ".R" ? -1.0 : 1.0;
        const double wave = std::sin(0.1 * f);
        auto is = [&](const char* stem) { return name.rfind(stem, 0) == 0; };
        if (is("upperarm01")) return glm::dvec3(side * (-60 + 20 * std::sin(0.05 * f)), 0, 0);
        if (is("upperarm02") || is("lowerarm02")) return glm::dvec3(0, 40 * std::sin(0.2 * f), 0);
        if (is("lowerarm01")) return glm::dvec3(0, 0, -side * (20 + 50 * wave * wave));
        if (is("upperleg01")) return glm::dvec3(0, -20 * wave, 0);
        if (is("upperleg02") || is("lowerleg02")) return glm::dvec3(0, 0, 30 * std::sin(0.15 * f));
        if (is("lowerleg01")) return glm::dvec3(0, 10 + 60 * wave * wave, 0);
        return glm::dvec3(0.0);
    });
}

class WarningSink final : public ClipSink {
public:
    RigMapping mapping;
    std::vector<ClipWarning> warnings;
    long frames = 0;
    void begin_clip(const Skeleton&, const RigMapping& m, const MotionHeader&, UpAxis) override { mapping = m; }
    void frame(long, const double*, const BoneFrame* features, const std::array<PartKey, kPartCount>*) override {
        frames += features != nullptr;
    }
    void segment(const Segment&) override {}
    void end_clip(const ClipSummary& summary) override { warnings = summary.warnings; }
};

TEST(RigMappingCorpus, GeneratedMakeHumanRig) {
    const std::string text = makehuman_bvh(60);
    MemorySource source(text);
    BvhReader reader(source, "makehuman.bvh");
    const Skeleton& s = reader.read_header();
    const RigMapping m = map_rig(s);
    EXPECT_TRUE(m.complete()) << m.missing_text();
    expect_names(s, m,
                 {{Role::pelvis, "root"},
                  {Role::neck, "neck01"},
                  {Role::head, "head"},
                  {Role::right_shoulder, "upperarm01.R"},
                  {Role::right_elbow, "lowerarm01.R"},
                  {Role::right_wrist, "wrist.R"},
                  {Role::left_shoulder, "upperarm01.L"},
                  {Role::left_elbow, "lowerarm01.L"},
                  {Role::left_wrist, "wrist.L"},
                  {Role::right_hip, "upperleg01.R"},
                  {Role::right_knee, "lowerleg01.R"},
                  {Role::right_ankle, "foot.R"},
                  {Role::left_hip, "upperleg01.L"},
                  {Role::left_knee, "lowerleg01.L"},
                  {Role::left_ankle, "foot.L"}},
                 "makehuman");

    // Imported, it is indexed every frame, with nothing to say.
    MemorySource again(text);
    WarningSink sink;
    process_clip(again, "makehuman.bvh", {}, sink);
    EXPECT_EQ(sink.frames, 60);
    EXPECT_TRUE(sink.warnings.empty()) << warning_text("makehuman.bvh", sink.warnings.at(0));

    // The literal rule's mapping (elbow = the wrist's parent, shoulder = its
    // parent) makes the upper arm half of the forearm, in line with the other
    // half in every frame: the check says so, naming the joints.
    ClipOptions literal;
    literal.role_overrides = {{Role::right_elbow, "lowerarm02.R"}, {Role::left_knee, "lowerleg02.L"}};
    MemorySource once_more(text);
    WarningSink literal_sink;
    process_clip(once_more, "makehuman.bvh", literal, literal_sink);
    ASSERT_EQ(literal_sink.warnings.size(), 2u);
    EXPECT_EQ(literal_sink.warnings[0].kind, WarningKind::straight_limb);
    EXPECT_EQ(warning_text("makehuman.bvh", literal_sink.warnings[0]),
              "makehuman.bvh: warning: right arm: right_upper_arm and right_forearm in line (within 0.5°) in 60 of "
              "60 frames, but no real elbow stays straight through a take: check the rig mapping (right_shoulder "
              "'lowerarm01.R', right_elbow 'lowerarm02.R', right_wrist 'wrist.R') or give the roles");
    EXPECT_EQ(literal_sink.warnings[1].message.substr(0, 9), "left leg:");
}

TEST(RigMappingCorpus, OverridesOnARealFile) {
    POSESKETCH_REQUIRE_CORPUS();
    const fs::path path = testing::corpus_dir() / "cmu-3dsmax/131_01.bvh";
    FileSource source(path.string());
    BvhReader reader(source, path.string());
    const Skeleton& s = reader.read_header();
    const RigMapping m = map_rig(s, parse_role_overrides(R"({"left_wrist": "lhand", "neck": "Neck"})"));
    EXPECT_EQ(s.joints[m[Role::left_wrist]].name, "lhand");
    EXPECT_EQ(s.joints[m[Role::left_elbow]].name, "LeftWrist");
    EXPECT_EQ(s.joints[m[Role::left_shoulder]].name, "LeftElbow");
    EXPECT_EQ(s.joints[m[Role::neck]].name, "Neck");
    try {
        map_rig(s, parse_role_overrides(R"({"right_wrist": "RightHand"})"));
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "role override right_wrist: no joint named 'RightHand'");
    }
}

}  // namespace
}  // namespace posesketch
