// Maps a skeleton's joints onto the fifteen roles by the structural rule of
// METHOD §1: wrists and ankles by name, elbows/shoulders and knees/hips above
// them, the pelvis as the hips' lowest common ancestor, head and neck as the
// shallowest joints so named. Users may override any role by joint name.
//
// Name matching is case-insensitive and ignores a namespace ("mixamorig:"
// or anything else up to the last ':' or '|'):
//   wrist: contains "hand" or "wrist"; ankle: contains "foot" or "ankle";
//   neither may contain finger, thumb, index, middle, ring, pinky, toe or end.
//   Of several candidates on one side the shallowest wins (the first in file
//   order among equals), so raw CMU's lwrist beats its child lhand.
//   elbow: the first joint of the bone above the wrist, shoulder: the first
//   joint of the bone above the elbow (knee and hip alike). On a plain rig
//   that is the parent and the grandparent; on a rig that splits a bone into
//   a chain of joints (MakeHuman's upperarm01 -> upperarm02 -> lowerarm01 ->
//   lowerarm02 -> wrist, or a ...Twist/...Roll/...Split joint in line), the
//   consecutive joints of one bone count as one: same name once the side and
//   the helper word are taken out, and a number or a helper word in one of
//   the two names.
//   head: the shallowest joint containing "head"; neck: the shallowest
//   containing "neck", else the head's parent. With no joint named head, when
//   the chain of neck joints below the shallowest one ends in a leaf
//   (LowerNeck -> Neck and nothing above, as ASF-converted files have), the
//   head is that last neck joint and the neck its parent.
// Depths come from one pass over the parent array (parents come first), so
// the mapping is linear in the number of joints.
// The side comes from the name (see name_side). Derived roles follow the final
// value of the role they hang from: overriding left_wrist also moves
// left_elbow and left_shoulder unless those are overridden too, and the
// pelvis follows overridden hips.
#pragma once

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "bvh/skeleton.h"
#include "rig/roles.h"

namespace posesketch {

using RoleOverrides = std::map<Role, std::string>;

struct RigMapping {
    std::array<int, kRoleCount> joint;  // joint index per role, -1 where unmapped
    RigMapping() { joint.fill(-1); }
    int operator[](Role r) const { return joint[static_cast<int>(r)]; }
    bool complete() const;
    std::vector<Role> missing() const;
    // "left_knee, left_ankle" (role order); empty when complete.
    std::string missing_text() const;
};

// Throws std::invalid_argument when an override names a joint the skeleton
// does not have: "role override right_wrist: no joint named 'X'". Override
// names are matched exactly (with any namespace); End Sites cannot be named.
RigMapping map_rig(const Skeleton& skeleton, const RoleOverrides& overrides = {});

// Parses {"left_wrist": "lHand", ...}. Throws std::invalid_argument naming the
// problem (not JSON, not an object, unknown role, a role given twice, value not
// a non-empty string). Empty or all-white-space text means no overrides.
RoleOverrides parse_role_overrides(const std::string& json_text);
// Canonical form: compact, keys in role order (pelvis, neck, head, right_...),
// so equal overrides always give the same text. "{}" when empty.
std::string role_overrides_to_json(const RoleOverrides& overrides);

enum class Side { none, left, right };
// The side a joint name states. The name (after any namespace) is split into
// words at '_', '.', '-', ' ', digits and camelCase humps; a word "l"/"left"
// or "r"/"right" gives the side (LeftHand, lHand, Hand_L, CC_Base_L_Hand,
// hand.R), else a word that starts with one of them glued to a body word
// (lwrist, rfoot, leftfoot). Both sides named, or neither: Side::none.
Side name_side(std::string_view joint_name);

}  // namespace posesketch
