// Maps a skeleton's joints onto the fifteen roles by the structural rule of
// METHOD §1: wrists and ankles by name, elbows/shoulders and knees/hips as their
// parents, the pelvis as the hips' lowest common ancestor, head and neck as the
// shallowest joints so named. Users may override any role by joint name.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "roles.h"
#include "skeleton.h"

namespace posesketch {

using RoleOverrides = std::map<Role, std::string>;

struct RigMapping {
    std::array<int, kRoleCount> joint;  // joint index per role, -1 where unmapped
    RigMapping() { joint.fill(-1); }
    int operator[](Role r) const { return joint[static_cast<int>(r)]; }
    bool complete() const;
    std::vector<Role> missing() const;
};

// Throws std::invalid_argument when an override names a joint the skeleton
// does not have.
RigMapping map_rig(const Skeleton& skeleton, const RoleOverrides& overrides = {});

// Parses {"left_wrist": "lHand", ...}. Throws std::invalid_argument naming the
// problem (not JSON, unknown role, value not a string).
RoleOverrides parse_role_overrides(const std::string& json_text);
std::string role_overrides_to_json(const RoleOverrides& overrides);

}  // namespace posesketch
