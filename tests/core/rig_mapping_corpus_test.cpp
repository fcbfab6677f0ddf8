// The rig mapping on real files: one file of every rig checked joint by joint,
// a generated Mixamo rig, and every clip of the corpus mapped completely.
#include "rig_mapping.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "body_frame.h"
#include "bvh_reader.h"
#include "byte_source.h"
#include "kinematics.h"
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
