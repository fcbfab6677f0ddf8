#include "rig/rig_mapping.h"

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

// A skeleton from (name, parent name) rows in file order; "" parent = root,
// "*" name = an End Site. Offsets and channels do not matter to the mapping.
Skeleton rig(const std::vector<std::pair<std::string, std::string>>& rows) {
    Skeleton s;
    std::map<std::string, int> index;
    for (const auto& [name, parent] : rows) {
        Joint j;
        j.end_site = name == "*";
        if (!j.end_site) j.name = name;
        j.parent = parent.empty() ? -1 : index.at(parent);
        if (!j.end_site) index[name] = static_cast<int>(s.joints.size());
        s.joints.push_back(j);
    }
    return s;
}

// Role -> joint name of a mapping, "" where unmapped.
std::string at(const Skeleton& s, const RigMapping& m, Role r) {
    const int j = m[r];
    return j < 0 ? "" : s.joints[j].name;
}

void expect_mapping(const Skeleton& s, const RigMapping& m,
                    const std::map<Role, std::string>& expected) {
    for (int i = 0; i < kRoleCount; ++i) {
        const Role r = static_cast<Role>(i);
        const auto it = expected.find(r);
        EXPECT_EQ(at(s, m, r), it == expected.end() ? "" : it->second) << role_name(r);
    }
}

TEST(NameSide, EveryNamingStyle) {
    const std::pair<const char*, Side> cases[] = {
        {"LeftHand", Side::left},        {"RightHand", Side::right},
        {"lHand", Side::left},           {"rShldr", Side::right},
        {"Hand_L", Side::left},          {"UpperArm_R", Side::right},
        {"CC_Base_L_Hand", Side::left},  {"CC_Base_R_Upperarm", Side::right},
        {"lwrist", Side::left},          {"rfoot", Side::right},
        {"lhipjoint", Side::left},       {"rradius", Side::right},
        {"LeftWrist", Side::left},       {"RightAnkle", Side::right},
        {"mixamorig:LeftHand", Side::left}, {"mixamorig:RightFoot", Side::right},
        {"LHipJoint", Side::left},       {"RThumb", Side::right},
        {"hand.L", Side::left},          {"foot.r", Side::right},
        {"HandL", Side::left},           {"leftfoot", Side::left},
        {"RIGHT_WRIST", Side::right},    {"Bip01 L Hand", Side::left},
        {"Hips", Side::none},            {"lowerback", Side::none},
        {"lowerneck", Side::none},       {"Head", Side::none},
        {"rest", Side::none},            {"Left_Hand_R", Side::none},
        {"", Side::none},                {"Neck1", Side::none},
        {"L:Spine", Side::none},  // a namespace is not a side
    };
    for (const auto& [name, side] : cases) EXPECT_EQ(name_side(name), side) << name;
}

// The 43-joint DAZ naming of cmu-daz (abridged).
Skeleton daz() {
    return rig({{"hip", ""},         {"abdomen", "hip"},     {"chest", "abdomen"},
                {"neck", "chest"},   {"head", "neck"},        {"leftEye", "head"},
                {"*", "leftEye"},    {"rCollar", "chest"},    {"rShldr", "rCollar"},
                {"rForeArm", "rShldr"}, {"rHand", "rForeArm"}, {"rThumb1", "rHand"},
                {"rIndex1", "rHand"}, {"*", "rIndex1"},       {"lCollar", "chest"},
                {"lShldr", "lCollar"}, {"lForeArm", "lShldr"}, {"lHand", "lForeArm"},
                {"lPinky1", "lHand"}, {"rButtock", "hip"},    {"rThigh", "rButtock"},
                {"rShin", "rThigh"},  {"rFoot", "rShin"},      {"*", "rFoot"},
                {"lButtock", "hip"},  {"lThigh", "lButtock"},  {"lShin", "lThigh"},
                {"lFoot", "lShin"}});
}

TEST(MapRig, DazNames) {
    const Skeleton s = daz();
    const RigMapping m = map_rig(s);
    EXPECT_TRUE(m.complete());
    EXPECT_EQ(m.missing_text(), "");
    expect_mapping(s, m,
                   {{Role::pelvis, "hip"}, {Role::neck, "neck"}, {Role::head, "head"},
                    {Role::right_shoulder, "rShldr"}, {Role::right_elbow, "rForeArm"},
                    {Role::right_wrist, "rHand"}, {Role::left_shoulder, "lShldr"},
                    {Role::left_elbow, "lForeArm"}, {Role::left_wrist, "lHand"},
                    {Role::right_hip, "rThigh"}, {Role::right_knee, "rShin"},
                    {Role::right_ankle, "rFoot"}, {Role::left_hip, "lThigh"},
                    {Role::left_knee, "lShin"}, {Role::left_ankle, "lFoot"}});
}

// Raw CMU ASF names: lwrist sits above lhand; the wrist is the shallower one.
TEST(MapRig, RawCmuTakesTheShallowestWrist) {
    const Skeleton s = rig({{"hip", ""},           {"lhipjoint", "hip"},   {"lfemur", "lhipjoint"},
                            {"ltibia", "lfemur"},  {"lfoot", "ltibia"},    {"ltoes", "lfoot"},
                            {"rhipjoint", "hip"},  {"rfemur", "rhipjoint"}, {"rtibia", "rfemur"},
                            {"rfoot", "rtibia"},   {"rtoes", "rfoot"},     {"lowerback", "hip"},
                            {"upperback", "lowerback"}, {"thorax", "upperback"},
                            {"lowerneck", "thorax"}, {"upperneck", "lowerneck"},
                            {"head", "upperneck"}, {"lclavicle", "thorax"}, {"lhumerus", "lclavicle"},
                            {"lradius", "lhumerus"}, {"lwrist", "lradius"}, {"lhand", "lwrist"},
                            {"lfingers", "lhand"}, {"lthumb", "lwrist"},   {"rclavicle", "thorax"},
                            {"rhumerus", "rclavicle"}, {"rradius", "rhumerus"},
                            {"rwrist", "rradius"}, {"rhand", "rwrist"},    {"rthumb", "rwrist"}});
    const RigMapping m = map_rig(s);
    expect_mapping(s, m,
                   {{Role::pelvis, "hip"}, {Role::neck, "lowerneck"}, {Role::head, "head"},
                    {Role::right_shoulder, "rhumerus"}, {Role::right_elbow, "rradius"},
                    {Role::right_wrist, "rwrist"}, {Role::left_shoulder, "lhumerus"},
                    {Role::left_elbow, "lradius"}, {Role::left_wrist, "lwrist"},
                    {Role::right_hip, "rfemur"}, {Role::right_knee, "rtibia"},
                    {Role::right_ankle, "rfoot"}, {Role::left_hip, "lfemur"},
                    {Role::left_knee, "ltibia"}, {Role::left_ankle, "lfoot"}});
}

// MotionBuilder CMU (LeftShoulder = clavicle) versus 3ds Max CMU
// (LeftShoulder = upper arm): the structural rule tells them apart.
TEST(MapRig, ShoulderMeansDifferentBonesInTwoCmuReleases) {
    const Skeleton mb = rig({{"Hips", ""},              {"LHipJoint", "Hips"},
                             {"LeftUpLeg", "LHipJoint"}, {"LeftLeg", "LeftUpLeg"},
                             {"LeftFoot", "LeftLeg"},   {"LeftToeBase", "LeftFoot"},
                             {"RHipJoint", "Hips"},     {"RightUpLeg", "RHipJoint"},
                             {"RightLeg", "RightUpLeg"}, {"RightFoot", "RightLeg"},
                             {"LowerBack", "Hips"},     {"Spine", "LowerBack"},
                             {"Spine1", "Spine"},       {"Neck", "Spine1"},
                             {"Neck1", "Neck"},         {"Head", "Neck1"},
                             {"LeftShoulder", "Spine1"}, {"LeftArm", "LeftShoulder"},
                             {"LeftForeArm", "LeftArm"}, {"LeftHand", "LeftForeArm"},
                             {"LeftFingerBase", "LeftHand"}, {"LeftHandIndex1", "LeftFingerBase"},
                             {"LThumb", "LeftHand"},    {"RightShoulder", "Spine1"},
                             {"RightArm", "RightShoulder"}, {"RightForeArm", "RightArm"},
                             {"RightHand", "RightForeArm"}, {"RThumb", "RightHand"}});
    const RigMapping a = map_rig(mb);
    EXPECT_EQ(at(mb, a, Role::right_shoulder), "RightArm");
    EXPECT_EQ(at(mb, a, Role::right_elbow), "RightForeArm");
    EXPECT_EQ(at(mb, a, Role::right_wrist), "RightHand");
    EXPECT_EQ(at(mb, a, Role::left_shoulder), "LeftArm");
    EXPECT_EQ(at(mb, a, Role::left_hip), "LeftUpLeg");
    EXPECT_EQ(at(mb, a, Role::right_knee), "RightLeg");
    EXPECT_EQ(at(mb, a, Role::neck), "Neck");
    EXPECT_EQ(at(mb, a, Role::pelvis), "Hips");

    const Skeleton max = rig({{"Hips", ""},              {"LHipJoint", "Hips"},
                              {"LeftHip", "LHipJoint"},  {"LeftKnee", "LeftHip"},
                              {"LeftAnkle", "LeftKnee"}, {"LeftToe", "LeftAnkle"},
                              {"RHipJoint", "Hips"},     {"RightHip", "RHipJoint"},
                              {"RightKnee", "RightHip"}, {"RightAnkle", "RightKnee"},
                              {"RightToe", "RightAnkle"}, {"lowerback", "Hips"},
                              {"Chest", "lowerback"},    {"Chest2", "Chest"},
                              {"lowerneck", "Chest2"},   {"Neck", "lowerneck"},
                              {"Head", "Neck"},          {"LeftCollar", "Chest2"},
                              {"LeftShoulder", "LeftCollar"}, {"LeftElbow", "LeftShoulder"},
                              {"LeftWrist", "LeftElbow"}, {"lhand", "LeftWrist"},
                              {"LFingers", "lhand"},     {"LThumb", "LeftWrist"},
                              {"RightCollar", "Chest2"}, {"RightShoulder", "RightCollar"},
                              {"RightElbow", "RightShoulder"}, {"RightWrist", "RightElbow"},
                              {"rhand", "RightWrist"},   {"RThumb", "RightWrist"}});
    const RigMapping b = map_rig(max);
    EXPECT_TRUE(b.complete()) << b.missing_text();
    EXPECT_EQ(at(max, b, Role::right_shoulder), "RightShoulder");
    EXPECT_EQ(at(max, b, Role::right_elbow), "RightElbow");
    EXPECT_EQ(at(max, b, Role::right_wrist), "RightWrist");
    EXPECT_EQ(at(max, b, Role::left_wrist), "LeftWrist");
    EXPECT_EQ(at(max, b, Role::left_hip), "LeftHip");
    EXPECT_EQ(at(max, b, Role::left_knee), "LeftKnee");
    EXPECT_EQ(at(max, b, Role::left_ankle), "LeftAnkle");
    EXPECT_EQ(at(max, b, Role::neck), "lowerneck");
    EXPECT_EQ(at(max, b, Role::head), "Head");
}

TEST(MapRig, PelvisIsTheHipsCommonAncestorNotTheRoot) {
    // Bandai: a dummy joint_Root above Hips.
    const Skeleton s = rig({{"joint_Root", ""},   {"Hips", "joint_Root"}, {"Spine", "Hips"},
                            {"Chest", "Spine"},   {"Neck", "Chest"},      {"Head", "Neck"},
                            {"Shoulder_L", "Chest"}, {"UpperArm_L", "Shoulder_L"},
                            {"LowerArm_L", "UpperArm_L"}, {"Hand_L", "LowerArm_L"},
                            {"Shoulder_R", "Chest"}, {"UpperArm_R", "Shoulder_R"},
                            {"LowerArm_R", "UpperArm_R"}, {"Hand_R", "LowerArm_R"},
                            {"UpperLeg_L", "Hips"}, {"LowerLeg_L", "UpperLeg_L"},
                            {"Foot_L", "LowerLeg_L"}, {"Toes_L", "Foot_L"},
                            {"UpperLeg_R", "Hips"}, {"LowerLeg_R", "UpperLeg_R"},
                            {"Foot_R", "LowerLeg_R"}, {"Toes_R", "Foot_R"}});
    const RigMapping m = map_rig(s);
    EXPECT_EQ(at(s, m, Role::pelvis), "Hips");
    EXPECT_EQ(at(s, m, Role::left_shoulder), "UpperArm_L");
    EXPECT_EQ(at(s, m, Role::right_hip), "UpperLeg_R");

    // Hips hanging at different depths under a spine: the LCA is deeper still.
    const Skeleton t = rig({{"Root", ""},          {"Waist", "Root"},       {"Pelvis", "Waist"},
                            {"HipL", "Pelvis"},    {"ThighL", "HipL"},      {"KneeL", "ThighL"},
                            {"FootL", "KneeL"},    {"Extra", "Pelvis"},     {"ThighR", "Extra"},
                            {"KneeR", "ThighR"},   {"FootR", "KneeR"}});
    const RigMapping n = map_rig(t);
    EXPECT_EQ(at(t, n, Role::left_hip), "ThighL");
    EXPECT_EQ(at(t, n, Role::right_hip), "ThighR");
    EXPECT_EQ(at(t, n, Role::pelvis), "Pelvis");
}

TEST(MapRig, MixamoNamespace) {
    const Skeleton s = rig({{"mixamorig:Hips", ""},
                            {"mixamorig:Spine", "mixamorig:Hips"},
                            {"mixamorig:Spine1", "mixamorig:Spine"},
                            {"mixamorig:Neck", "mixamorig:Spine1"},
                            {"mixamorig:Head", "mixamorig:Neck"},
                            {"mixamorig:HeadTop_End", "mixamorig:Head"},
                            {"mixamorig:LeftShoulder", "mixamorig:Spine1"},
                            {"mixamorig:LeftArm", "mixamorig:LeftShoulder"},
                            {"mixamorig:LeftForeArm", "mixamorig:LeftArm"},
                            {"mixamorig:LeftHand", "mixamorig:LeftForeArm"},
                            {"mixamorig:LeftHandThumb1", "mixamorig:LeftHand"},
                            {"mixamorig:RightShoulder", "mixamorig:Spine1"},
                            {"mixamorig:RightArm", "mixamorig:RightShoulder"},
                            {"mixamorig:RightForeArm", "mixamorig:RightArm"},
                            {"mixamorig:RightHand", "mixamorig:RightForeArm"},
                            {"mixamorig:LeftUpLeg", "mixamorig:Hips"},
                            {"mixamorig:LeftLeg", "mixamorig:LeftUpLeg"},
                            {"mixamorig:LeftFoot", "mixamorig:LeftLeg"},
                            {"mixamorig:LeftToeBase", "mixamorig:LeftFoot"},
                            {"mixamorig:LeftToe_End", "mixamorig:LeftToeBase"},
                            {"mixamorig:RightUpLeg", "mixamorig:Hips"},
                            {"mixamorig:RightLeg", "mixamorig:RightUpLeg"},
                            {"mixamorig:RightFoot", "mixamorig:RightLeg"}});
    const RigMapping m = map_rig(s);
    EXPECT_TRUE(m.complete()) << m.missing_text();
    EXPECT_EQ(at(s, m, Role::left_wrist), "mixamorig:LeftHand");
    EXPECT_EQ(at(s, m, Role::left_shoulder), "mixamorig:LeftArm");
    EXPECT_EQ(at(s, m, Role::right_ankle), "mixamorig:RightFoot");
    EXPECT_EQ(at(s, m, Role::head), "mixamorig:Head");
    EXPECT_EQ(at(s, m, Role::pelvis), "mixamorig:Hips");
}

TEST(MapRig, DigitsAndEndJointsAreNeverWristsOrAnkles) {
    // Finger and toe joints placed shallower than the real hand and foot, so
    // that only the exclusion keeps them out.
    const Skeleton s = rig({{"Hips", ""},               {"LeftHandThumb", "Hips"},
                            {"LeftHandIndex", "Hips"},  {"LeftHandMiddle", "Hips"},
                            {"LeftHandRing", "Hips"},   {"LeftHandPinky", "Hips"},
                            {"LeftHandFinger", "Hips"}, {"LeftHand_End", "Hips"},
                            {"LeftFootToe", "Hips"},    {"LeftFoot_end", "Hips"},
                            {"Chest", "Hips"},          {"LeftArm", "Chest"},
                            {"LeftForeArm", "LeftArm"}, {"LeftHand", "LeftForeArm"},
                            {"LeftUpLeg", "Hips"},      {"LeftLeg", "LeftUpLeg"},
                            {"LeftFoot", "LeftLeg"},    {"*", "LeftFoot"}});
    const RigMapping m = map_rig(s);
    EXPECT_EQ(at(s, m, Role::left_wrist), "LeftHand");
    EXPECT_EQ(at(s, m, Role::left_elbow), "LeftForeArm");
    EXPECT_EQ(at(s, m, Role::left_ankle), "LeftFoot");
}

TEST(MapRig, AnkleAndWristKeywords) {
    const Skeleton s = rig({{"root", ""},          {"spine", "root"},      {"r_upper", "spine"},
                            {"r_lower", "r_upper"}, {"R_Wrist", "r_lower"}, {"l_upper", "spine"},
                            {"l_lower", "l_upper"}, {"L_HAND", "l_lower"},  {"r_thigh", "root"},
                            {"r_shin", "r_thigh"}, {"R_Ankle", "r_shin"},  {"l_thigh", "root"},
                            {"l_shin", "l_thigh"}, {"l_foot", "l_shin"},   {"neck_base", "spine"},
                            {"HEAD", "neck_base"}});
    const RigMapping m = map_rig(s);
    EXPECT_TRUE(m.complete()) << m.missing_text();
    EXPECT_EQ(at(s, m, Role::right_wrist), "R_Wrist");
    EXPECT_EQ(at(s, m, Role::left_wrist), "L_HAND");
    EXPECT_EQ(at(s, m, Role::right_ankle), "R_Ankle");
    EXPECT_EQ(at(s, m, Role::left_shoulder), "l_upper");
    EXPECT_EQ(at(s, m, Role::pelvis), "root");
    EXPECT_EQ(at(s, m, Role::neck), "neck_base");
    EXPECT_EQ(at(s, m, Role::head), "HEAD");
}

TEST(MapRig, EqualDepthTakesTheFirstInFileOrder) {
    const Skeleton s = rig({{"Hips", ""},      {"Arm", "Hips"},      {"ForeArm", "Arm"},
                            {"LeftWrist", "ForeArm"}, {"LeftHand", "ForeArm"}});
    EXPECT_EQ(at(s, map_rig(s), Role::left_wrist), "LeftWrist");
}

TEST(MapRig, NeckFallsBackToTheHeadsParent) {
    const Skeleton s = rig({{"Hips", ""}, {"Spine", "Hips"}, {"UpperChest", "Spine"},
                            {"Head", "UpperChest"}, {"*", "Head"}});
    const RigMapping m = map_rig(s);
    EXPECT_EQ(at(s, m, Role::neck), "UpperChest");
    EXPECT_EQ(at(s, m, Role::head), "Head");
}

// METHOD §1's first refinement: MakeHuman's default rig splits the upper arm,
// forearm, thigh and shin into two joints each. Taking parents literally
// would make lowerarm01 the shoulder and lowerarm02 the elbow.
Skeleton makehuman() {
    std::vector<std::pair<std::string, std::string>> rows = {
        {"root", ""},          {"spine05", "root"},     {"spine04", "spine05"}, {"spine03", "spine04"},
        {"spine02", "spine03"}, {"spine01", "spine02"}, {"neck01", "spine01"},  {"neck02", "neck01"},
        {"neck03", "neck02"},  {"head", "neck03"},      {"*", "head"}};
    for (const char* side : {"L", "R"}) {
        const std::string s = std::string(".") + side;
        const std::vector<std::pair<std::string, std::string>> limb = {
            {"clavicle" + s, "spine01"},          {"shoulder01" + s, "clavicle" + s},
            {"upperarm01" + s, "shoulder01" + s}, {"upperarm02" + s, "upperarm01" + s},
            {"lowerarm01" + s, "upperarm02" + s}, {"lowerarm02" + s, "lowerarm01" + s},
            {"wrist" + s, "lowerarm02" + s},      {"metacarpal1" + s, "wrist" + s},
            {"finger1-1" + s, "metacarpal1" + s}, {"pelvis" + s, "root"},
            {"upperleg01" + s, "pelvis" + s},     {"upperleg02" + s, "upperleg01" + s},
            {"lowerleg01" + s, "upperleg02" + s}, {"lowerleg02" + s, "lowerleg01" + s},
            {"foot" + s, "lowerleg02" + s},       {"toe1-1" + s, "foot" + s}};
        rows.insert(rows.end(), limb.begin(), limb.end());
    }
    return rig(rows);
}

TEST(MapRig, SplitBonesOfMakeHumanCountAsOne) {
    const Skeleton s = makehuman();
    const RigMapping m = map_rig(s);
    EXPECT_TRUE(m.complete()) << m.missing_text();
    expect_mapping(s, m,
                   {{Role::pelvis, "root"},            {Role::neck, "neck01"},
                    {Role::head, "head"},              {Role::right_shoulder, "upperarm01.R"},
                    {Role::right_elbow, "lowerarm01.R"}, {Role::right_wrist, "wrist.R"},
                    {Role::left_shoulder, "upperarm01.L"}, {Role::left_elbow, "lowerarm01.L"},
                    {Role::left_wrist, "wrist.L"},     {Role::right_hip, "upperleg01.R"},
                    {Role::right_knee, "lowerleg01.R"}, {Role::right_ankle, "foot.R"},
                    {Role::left_hip, "upperleg01.L"},  {Role::left_knee, "lowerleg01.L"},
                    {Role::left_ankle, "foot.L"}});
    // An overridden elbow takes the bone above it along: lowerarm02's own
    // bone starts at lowerarm01, whose parent begins the upper arm's.
    const RigMapping o = map_rig(s, {{Role::right_elbow, "lowerarm02.R"}});
    EXPECT_EQ(at(s, o, Role::right_elbow), "lowerarm02.R");
    EXPECT_EQ(at(s, o, Role::right_shoulder), "lowerarm01.R");
}

// Twist, roll and split helpers in line, with or without a number, before
// or after the joint they belong to; helpers beside the chain change nothing.
TEST(MapRig, HelperJointsInLineCountAsOneBone) {
    const Skeleton s = rig({{"Hips", ""},
                            {"Spine", "Hips"},
                            {"Neck", "Spine"},
                            {"Head", "Neck"},
                            {"LeftShoulder", "Spine"},
                            {"LeftArm", "LeftShoulder"},
                            {"LeftArmRoll", "LeftArm"},
                            {"LeftForeArm", "LeftArmRoll"},
                            {"LeftForeArmTwist", "LeftForeArm"},
                            {"LeftForeArmTwist1", "LeftForeArmTwist"},
                            {"LeftHand", "LeftForeArmTwist1"},
                            {"RightShoulder", "Spine"},
                            {"RightArm", "RightShoulder"},
                            {"RightArmTwist", "RightArm"},  // beside the chain
                            {"RightForeArm", "RightArm"},
                            {"RightHand", "RightForeArm"},
                            {"CC_Base_L_Thigh", "Hips"},
                            {"CC_Base_L_ThighSplit", "CC_Base_L_Thigh"},
                            {"CC_Base_L_Calf", "CC_Base_L_ThighSplit"},
                            {"CC_Base_L_CalfTwist01", "CC_Base_L_Calf"},
                            {"CC_Base_L_Foot", "CC_Base_L_CalfTwist01"},
                            {"RightUpLeg", "Hips"},
                            {"RightLegRoll", "RightUpLeg"},  // a helper above its bone's first joint
                            {"RightLeg", "RightLegRoll"},
                            {"RightFoot", "RightLeg"}});
    const RigMapping m = map_rig(s);
    EXPECT_TRUE(m.complete()) << m.missing_text();
    EXPECT_EQ(at(s, m, Role::left_elbow), "LeftForeArm");
    EXPECT_EQ(at(s, m, Role::left_shoulder), "LeftArm");
    EXPECT_EQ(at(s, m, Role::right_elbow), "RightForeArm");
    EXPECT_EQ(at(s, m, Role::right_shoulder), "RightArm");
    EXPECT_EQ(at(s, m, Role::left_knee), "CC_Base_L_Calf");
    EXPECT_EQ(at(s, m, Role::left_hip), "CC_Base_L_Thigh");
    EXPECT_EQ(at(s, m, Role::right_knee), "RightLegRoll");
    EXPECT_EQ(at(s, m, Role::right_hip), "RightUpLeg");
}

// Numbers alone, or side alone, do not make two bones one.
TEST(MapRig, DifferentBonesStayApart) {
    const Skeleton s = rig({{"Bip01 Pelvis", ""},
                            {"Bip01 Spine", "Bip01 Pelvis"},
                            {"Bip01 Neck", "Bip01 Spine"},
                            {"Bip01 Head", "Bip01 Neck"},
                            {"Bip01 L UpperArm", "Bip01 Spine"},
                            {"Bip01 L Forearm", "Bip01 L UpperArm"},
                            {"Bip01 L Hand", "Bip01 L Forearm"},
                            {"arm", "Bip01 Spine"},  // the same name but for the side, unmarked
                            {"arm_r", "arm"},
                            {"hand_r", "arm_r"},
                            {"Bip01 R Thigh", "Bip01 Pelvis"},
                            {"Bip01 R Calf", "Bip01 R Thigh"},
                            {"Bip01 R Foot", "Bip01 R Calf"}});
    const RigMapping m = map_rig(s);
    EXPECT_EQ(at(s, m, Role::left_elbow), "Bip01 L Forearm");
    EXPECT_EQ(at(s, m, Role::left_shoulder), "Bip01 L UpperArm");
    EXPECT_EQ(at(s, m, Role::right_elbow), "arm_r");
    EXPECT_EQ(at(s, m, Role::right_shoulder), "arm");
    EXPECT_EQ(at(s, m, Role::right_knee), "Bip01 R Calf");
    EXPECT_EQ(at(s, m, Role::right_hip), "Bip01 R Thigh");
}

// METHOD §1's second refinement: ASF-converted files end the neck in a leaf.
TEST(MapRig, LeafNeckIsTheHead) {
    const Skeleton s = rig({{"hip", ""},           {"lowerback", "hip"},   {"thorax", "lowerback"},
                            {"LowerNeck", "thorax"}, {"Neck", "LowerNeck"}, {"*", "Neck"},
                            {"lclavicle", "thorax"}, {"lhumerus", "lclavicle"}, {"lradius", "lhumerus"},
                            {"lwrist", "lradius"},   {"rclavicle", "thorax"}, {"rhumerus", "rclavicle"},
                            {"rradius", "rhumerus"}, {"rwrist", "rradius"},  {"lfemur", "hip"},
                            {"ltibia", "lfemur"},    {"lfoot", "ltibia"},    {"rfemur", "hip"},
                            {"rtibia", "rfemur"},    {"rfoot", "rtibia"}});
    const RigMapping m = map_rig(s);
    EXPECT_TRUE(m.complete()) << m.missing_text();
    EXPECT_EQ(at(s, m, Role::head), "Neck");
    EXPECT_EQ(at(s, m, Role::neck), "LowerNeck");

    // One neck joint, a leaf: the head, and the neck is what it hangs from.
    const Skeleton one = rig({{"Hips", ""}, {"Chest", "Hips"}, {"Neck", "Chest"}});
    const RigMapping n = map_rig(one);
    EXPECT_EQ(at(one, n, Role::head), "Neck");
    EXPECT_EQ(at(one, n, Role::neck), "Chest");

    // A neck chain that goes on into a joint of another name is no head.
    const Skeleton on = rig({{"Hips", ""}, {"Neck", "Hips"}, {"Neck1", "Neck"}, {"Skull", "Neck1"}});
    EXPECT_EQ(at(on, map_rig(on), Role::head), "");
    EXPECT_EQ(at(on, map_rig(on), Role::neck), "Neck");

    // With a joint named head, the rule is the plain one.
    const Skeleton headed = rig({{"Hips", ""}, {"Neck", "Hips"}, {"Neck1", "Neck"}, {"Head", "Hips"}});
    EXPECT_EQ(at(headed, map_rig(headed), Role::head), "Head");
    EXPECT_EQ(at(headed, map_rig(headed), Role::neck), "Neck");

    // An overridden head takes the neck along.
    const RigMapping o = map_rig(s, {{Role::head, "thorax"}});
    EXPECT_EQ(at(s, o, Role::head), "thorax");
    EXPECT_EQ(at(s, o, Role::neck), "lowerback");
}

// Depths come from one pass over the parents: a chain of 200,000 joints maps
// (the time is measured in bench/deep_chain.sh, not here).
TEST(MapRig, DeepChainMapsByDepth) {
    std::vector<std::pair<std::string, std::string>> rows = {{"Hips", ""}};
    std::string above = "Hips";
    for (int i = 0; i < 200000; ++i) {
        const std::string name = "link" + std::to_string(i);
        rows.emplace_back(name, above);
        above = name;
    }
    // A left hand at the bottom of the chain and a shallower one beside it.
    rows.push_back({"LeftForeArm", above});
    rows.push_back({"LeftHand", "LeftForeArm"});
    rows.push_back({"LeftArm2", "Hips"});
    rows.push_back({"LeftForeArm2", "LeftArm2"});
    rows.push_back({"LeftHand2", "LeftForeArm2"});
    const Skeleton s = rig(rows);
    const RigMapping m = map_rig(s);
    EXPECT_EQ(at(s, m, Role::left_wrist), "LeftHand2");
    EXPECT_EQ(at(s, m, Role::left_elbow), "LeftForeArm2");
    EXPECT_EQ(at(s, m, Role::left_shoulder), "LeftArm2");
}

TEST(MapRig, MissingLeftFootIsReported) {
    Skeleton s = daz();
    // Rename the left foot so that nothing on the left qualifies as an ankle.
    s.joints[s.find("lFoot")].name = "lPad";
    const RigMapping m = map_rig(s);
    EXPECT_FALSE(m.complete());
    const std::vector<Role> missing = m.missing();
    // No left hip means no pair of hips, so no pelvis either.
    EXPECT_EQ(missing, (std::vector<Role>{Role::pelvis, Role::left_hip, Role::left_knee,
                                          Role::left_ankle}));
    EXPECT_EQ(m.missing_text(), "pelvis, left_hip, left_knee, left_ankle");
    EXPECT_EQ(at(s, m, Role::right_ankle), "rFoot");
}

TEST(MapRig, EmptySkeletonMapsNothing) {
    const RigMapping m = map_rig(Skeleton{});
    EXPECT_EQ(m.missing().size(), static_cast<std::size_t>(kRoleCount));
}

TEST(MapRig, OverridesWinAndDerivedRolesFollow) {
    const Skeleton s = daz();
    // The wrist moved to a finger: elbow and shoulder follow it up the chain.
    RigMapping m = map_rig(s, {{Role::left_wrist, "lPinky1"}});
    EXPECT_EQ(at(s, m, Role::left_wrist), "lPinky1");
    EXPECT_EQ(at(s, m, Role::left_elbow), "lHand");
    EXPECT_EQ(at(s, m, Role::left_shoulder), "lForeArm");
    EXPECT_EQ(at(s, m, Role::right_wrist), "rHand");

    // An overridden middle role keeps its value; the one above follows it.
    m = map_rig(s, {{Role::right_knee, "rButtock"}, {Role::neck, "chest"}});
    EXPECT_EQ(at(s, m, Role::right_ankle), "rFoot");
    EXPECT_EQ(at(s, m, Role::right_knee), "rButtock");
    EXPECT_EQ(at(s, m, Role::right_hip), "hip");
    EXPECT_EQ(at(s, m, Role::neck), "chest");

    // Overridden hips move the pelvis (their common ancestor) too.
    m = map_rig(s, {{Role::left_hip, "lButtock"}, {Role::right_hip, "rButtock"}});
    EXPECT_EQ(at(s, m, Role::pelvis), "hip");
    m = map_rig(s, {{Role::pelvis, "abdomen"}});
    EXPECT_EQ(at(s, m, Role::pelvis), "abdomen");
    EXPECT_TRUE(m.complete());

    // An override can complete a rig the rule cannot.
    Skeleton t = s;
    t.joints[t.find("lFoot")].name = "lPad";
    m = map_rig(t, {{Role::left_ankle, "lPad"}});
    EXPECT_TRUE(m.complete()) << m.missing_text();
    EXPECT_EQ(at(t, m, Role::left_hip), "lThigh");
}

TEST(MapRig, OverrideNamingNoJointThrows) {
    const Skeleton s = daz();
    try {
        map_rig(s, {{Role::right_wrist, "X"}});
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "role override right_wrist: no joint named 'X'");
    }
    // Names match exactly: case and namespace count.
    EXPECT_THROW(map_rig(s, {{Role::head, "Head"}}), std::invalid_argument);
    EXPECT_THROW(map_rig(s, {{Role::head, ""}}), std::invalid_argument);
}

TEST(RoleOverridesJson, ParsesAndWritesCanonically) {
    const RoleOverrides o =
        parse_role_overrides(R"({"left_wrist": "lHand", "pelvis": "hip", "right_knee": "mixamorig:RightLeg"})");
    ASSERT_EQ(o.size(), 3u);
    EXPECT_EQ(o.at(Role::left_wrist), "lHand");
    EXPECT_EQ(o.at(Role::pelvis), "hip");
    EXPECT_EQ(o.at(Role::right_knee), "mixamorig:RightLeg");
    // Role order, not alphabetical, not input order; compact.
    EXPECT_EQ(role_overrides_to_json(o),
              R"({"pelvis":"hip","left_wrist":"lHand","right_knee":"mixamorig:RightLeg"})");
    EXPECT_EQ(parse_role_overrides(role_overrides_to_json(o)), o);
    EXPECT_EQ(role_overrides_to_json({}), "{}");
    EXPECT_TRUE(parse_role_overrides("").empty());
    EXPECT_TRUE(parse_role_overrides("  \n").empty());
    EXPECT_TRUE(parse_role_overrides("{}").empty());
    // Names with quotes and non-ASCII survive the round trip.
    const RoleOverrides odd{{Role::head, "he\"ad \xc3\xa9"}};
    EXPECT_EQ(parse_role_overrides(role_overrides_to_json(odd)), odd);
}

void expect_parse_error(const std::string& text, const std::string& fragment) {
    try {
        parse_role_overrides(text);
        ADD_FAILURE() << "no exception for " << text;
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
            << "for " << text << ": " << e.what();
    }
}

TEST(RoleOverridesJson, ErrorsNameTheProblem) {
    expect_parse_error("{\"left_wrist\": ", "not valid JSON");
    expect_parse_error("left_wrist=lHand", "not valid JSON");
    expect_parse_error("[\"lHand\"]", "expected a JSON object");
    expect_parse_error("\"lHand\"", "expected a JSON object");
    expect_parse_error(R"({"left_hand": "lHand"})", "unknown role 'left_hand'");
    expect_parse_error(R"({"left_hand": "lHand"})", "left_wrist");  // lists the roles
    expect_parse_error(R"({"left_wrist": 3})", "left_wrist: expected a joint name string, got number");
    expect_parse_error(R"({"left_wrist": null})", "got null");
    expect_parse_error(R"({"left_wrist": ""})", "left_wrist: the joint name is empty");
    expect_parse_error(R"({"head": "a", "head": "b"})", "the key 'head' is given twice");
}

TEST(RoleOverridesJson, InvalidUtf8NameIsAnErrorNotACrash) {
    EXPECT_THROW(role_overrides_to_json({{Role::head, "\xff"}}), std::invalid_argument);
}

}  // namespace
}  // namespace posesketch
