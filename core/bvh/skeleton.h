// A BVH skeleton as a flat parent-index array (joints in file order, every
// parent before its children), the runtime layout ozz-animation uses. End Sites
// are kept as joints without channels so that a clip can be written back out.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace posesketch {

enum class Channel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

// "Xposition" ... "Zrotation", the spelling BVH files use.
const char* channel_name(Channel c);
// The channel a name spells, in any letter case (files write "XROTATION"
// too); nullopt for anything else.
std::optional<Channel> channel_from_name(std::string_view name);
bool is_rotation(Channel c);
// 0, 1, 2 for X, Y, Z.
int channel_axis(Channel c);

struct Joint {
    std::string name;          // empty for an End Site
    int parent = -1;           // index into Skeleton::joints, -1 for the root
    glm::dvec3 offset{0.0};
    std::vector<Channel> channels;
    int first_channel = 0;     // index of this joint's first value in a frame row
    bool end_site = false;
};

struct Skeleton {
    std::vector<Joint> joints;
    int channel_count = 0;

    // Index of the joint with this exact name, or -1. End Sites are never found.
    int find(std::string_view name) const;
    // Space-separated channel names of one joint, as a CHANNELS line lists them.
    std::string channel_list(int joint) const;
    // A stable digest of names, parents, offsets and channels, used to share one
    // skeletons row between clips of the same rig.
    std::string signature() const;
};

}  // namespace posesketch
