// A stretch of a clip as stick figures on one picture plane, for playing it
// back: every frame seen by the same camera, the one in front of the body at
// a chosen frame (its frontal plane, METHOD §4, where drawings live), so a
// step or a turn reads as one; pose_sketch instead puts every frame on its
// own frontal plane, which is what a search compares.
#pragma once

#include <array>
#include <vector>

#include <glm/vec2.hpp>

#include "rig/roles.h"
#include "sqlite_api.h"
#include "stored_clip.h"

namespace posesketch {

struct PlaybackPose {
    long frame;
    std::array<glm::dvec2, kRoleCount> joints;  // by Role: x to the viewer's right, y up
    std::array<double, kRoleCount> depth;       // toward the camera
};

// Frames first, first + step, ... up to last (all inside the clip, step >= 1)
// of an indexed clip, seen from the front of frame `camera`, relative to
// that frame's pelvis, in the clip's units.
std::vector<PlaybackPose> playback_poses(sqlite3* db, const StoredClip& clip, long first, long last, long step,
                                         long camera);

}  // namespace posesketch
