#include "playback.h"

#include "pictures/view_plane.h"

namespace posesketch {

std::vector<PlaybackPose> playback_poses(sqlite3* db, const StoredClip& clip, long first, long last, long step,
                                         long camera) {
    FigureReader reader(db, clip);
    const FigurePose at_camera = reader.figure(camera);
    const ViewPlane plane(at_camera.front, clip.up, View::front());
    const glm::dvec3 origin = at_camera.joints[static_cast<int>(Role::pelvis)];
    std::vector<PlaybackPose> poses;
    for (long frame = first; frame <= last; frame += step) {
        const FigurePose figure = reader.figure(frame);
        PlaybackPose pose;
        pose.frame = frame;
        for (int r = 0; r < kRoleCount; ++r) {
            const glm::dvec3 p = figure.joints[r] - origin;
            pose.joints[r] = plane.project(p);
            pose.depth[r] = plane.depth(p);
        }
        poses.push_back(pose);
    }
    return poses;
}

}  // namespace posesketch
