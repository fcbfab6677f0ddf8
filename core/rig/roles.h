// The fifteen joint roles of METHOD §1 and the ten bones between them. The role
// names are also the joint names a sketch uses.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace posesketch {

enum class Role : int {
    pelvis, neck, head,
    right_shoulder, right_elbow, right_wrist,
    left_shoulder, left_elbow, left_wrist,
    right_hip, right_knee, right_ankle,
    left_hip, left_knee, left_ankle,
};
constexpr int kRoleCount = 15;

const char* role_name(Role r);
std::optional<Role> role_from_name(std::string_view name);

// Bones in METHOD §1 order; the index is the bone number stored everywhere.
enum class Bone : int {
    right_upper_arm, right_forearm, left_upper_arm, left_forearm,
    right_thigh, right_shin, left_thigh, left_shin,
    torso, head,
};
constexpr int kBoneCount = 10;

const char* bone_name(Bone b);
Role bone_from(Bone b);
Role bone_to(Bone b);

// The five parts of METHOD §3, two bones each.
enum class Part : int { right_arm, left_arm, right_leg, left_leg, torso };
constexpr int kPartCount = 5;

// A set of parts: bit p set = Part p (the sets a search joins and the
// matched parts of a result).
using PartMask = unsigned;
constexpr PartMask kAllParts = (1u << kPartCount) - 1;
constexpr PartMask part_bit(Part p) { return 1u << static_cast<int>(p); }
constexpr int part_count(PartMask mask) {
    int n = 0;
    for (; mask; mask &= mask - 1) ++n;
    return n;
}

const char* part_name(Part p);
std::optional<Part> part_from_name(std::string_view name);
// The part's two bones (first, second), as in the key H(θ1, φ1, θ2, φ2).
std::array<Bone, 2> part_bones(Part p);

}  // namespace posesketch
