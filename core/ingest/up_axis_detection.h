// Which way is up in a clip, told from the skeleton itself: the line from the
// pelvis to the head in the rest pose (every channel 0), or in the first
// frame when the rest pose gives no answer (Bandai Namco's rigs lie along +X
// until their root rotation stands them up). BVH is Y-up by convention, but
// files from Z-up tools (Blender, 3ds Max) keep Z; indexing one with the
// wrong axis lays the torso flat, with nothing to show it.
//
// An import detects the axis unless one is forced (posesketch-load --up y|z,
// bvh_import's "up"), and says so when a forced axis disagrees with what the
// skeleton shows, or when an indexed clip's skeleton shows neither.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "base/clip_warning.h"
#include "bvh/skeleton.h"
#include "features/body_frame.h"
#include "rig/rig_mapping.h"

namespace posesketch {

// The axis the pelvis-to-head line of a pose (world positions by joint)
// points along: Y or Z, when its component along that axis is positive and
// more than cos 45° of its length. nullopt when neither is (a line along X,
// pointing down, at 45°, of no length or not finite) and when the pelvis or
// the head (else the neck) is not mapped.
std::optional<UpAxis> up_axis_of_pose(const RigMapping& mapping, const std::vector<glm::dvec3>& world);

// The same for the skeleton's rest pose: each joint at its parent plus its
// OFFSET, every rotation zero.
std::optional<UpAxis> up_axis_of_rest_pose(const Skeleton& skeleton, const RigMapping& mapping);

// What the skeleton shows, and in which pose ("rest pose", "first frame").
struct SkeletonUp {
    std::optional<UpAxis> axis;
    const char* pose = "rest pose";
};

// The axis an import uses: the forced one when given, else the skeleton's,
// else Y. Appends an up_axis warning when a forced axis disagrees with the
// skeleton's, or when an indexed clip has neither.
UpAxis choose_up_axis(std::optional<UpAxis> forced, const SkeletonUp& skeleton, bool indexed,
                      std::vector<ClipWarning>& warnings);

// An up setting as users write it: "auto" (nullopt: detect), "y" or "z" (any
// case). False for anything else.
bool parse_up_setting(std::string_view text, std::optional<UpAxis>& setting);

}  // namespace posesketch
