#include "rig/roles.h"

namespace posesketch {

namespace {

// Indexed by the enum values; the order is the enum's, so a table lookup is
// enough and the names stay in one place.
constexpr std::array<const char*, kRoleCount> kRoleNames = {
    "pelvis",         "neck",        "head",
    "right_shoulder", "right_elbow", "right_wrist",
    "left_shoulder",  "left_elbow",  "left_wrist",
    "right_hip",      "right_knee",  "right_ankle",
    "left_hip",       "left_knee",   "left_ankle",
};

constexpr std::array<const char*, kBoneCount> kBoneNames = {
    "right_upper_arm", "right_forearm", "left_upper_arm", "left_forearm",
    "right_thigh",     "right_shin",    "left_thigh",     "left_shin",
    "torso",           "head",
};

struct BoneEnds {
    Role from;
    Role to;
};

// METHOD §1's table.
constexpr std::array<BoneEnds, kBoneCount> kBoneEnds = {{
    {Role::right_shoulder, Role::right_elbow},
    {Role::right_elbow, Role::right_wrist},
    {Role::left_shoulder, Role::left_elbow},
    {Role::left_elbow, Role::left_wrist},
    {Role::right_hip, Role::right_knee},
    {Role::right_knee, Role::right_ankle},
    {Role::left_hip, Role::left_knee},
    {Role::left_knee, Role::left_ankle},
    {Role::pelvis, Role::neck},
    {Role::neck, Role::head},
}};

constexpr std::array<const char*, kPartCount> kPartNames = {
    "right_arm", "left_arm", "right_leg", "left_leg", "torso",
};

// METHOD §3: parts are consecutive bone pairs, torso last.
constexpr std::array<std::array<Bone, 2>, kPartCount> kPartBones = {{
    {Bone::right_upper_arm, Bone::right_forearm},
    {Bone::left_upper_arm, Bone::left_forearm},
    {Bone::right_thigh, Bone::right_shin},
    {Bone::left_thigh, Bone::left_shin},
    {Bone::torso, Bone::head},
}};

bool valid_role(Role r) {
    const int i = static_cast<int>(r);
    return i >= 0 && i < kRoleCount;
}
bool valid_bone(Bone b) {
    const int i = static_cast<int>(b);
    return i >= 0 && i < kBoneCount;
}
bool valid_part(Part p) {
    const int i = static_cast<int>(p);
    return i >= 0 && i < kPartCount;
}

// The enum value whose name is name, by its place in the names table.
template <typename Enum, std::size_t N>
std::optional<Enum> named(const std::array<const char*, N>& names, std::string_view name) {
    for (std::size_t i = 0; i < N; ++i)
        if (name == names[i]) return static_cast<Enum>(i);
    return std::nullopt;
}

}  // namespace

const char* role_name(Role r) {
    return valid_role(r) ? kRoleNames[static_cast<int>(r)] : "unknown role";
}

std::optional<Role> role_from_name(std::string_view name) { return named<Role>(kRoleNames, name); }

const char* bone_name(Bone b) {
    return valid_bone(b) ? kBoneNames[static_cast<int>(b)] : "unknown bone";
}

// An out-of-range bone has no ends; pelvis is returned rather than reading
// past the table, and callers only ever pass enum values.
Role bone_from(Bone b) { return valid_bone(b) ? kBoneEnds[static_cast<int>(b)].from : Role::pelvis; }
Role bone_to(Bone b) { return valid_bone(b) ? kBoneEnds[static_cast<int>(b)].to : Role::pelvis; }

const char* part_name(Part p) {
    return valid_part(p) ? kPartNames[static_cast<int>(p)] : "unknown part";
}

std::optional<Part> part_from_name(std::string_view name) { return named<Part>(kPartNames, name); }

std::array<Bone, 2> part_bones(Part p) {
    return valid_part(p) ? kPartBones[static_cast<int>(p)]
                         : std::array<Bone, 2>{Bone::torso, Bone::head};
}

}  // namespace posesketch
