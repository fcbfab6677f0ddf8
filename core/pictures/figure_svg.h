// Pictures of stick figures as SVG documents: a frame's pose (optionally with
// a drawing laid over it), a drawing on its own, and a strip of poses.
//
// One look for all of them, so that a query and its results read alike: the
// performer's right limbs in one colour, the left in another, the body's
// centre line in grey, the lines from the pelvis to the hips and from the
// neck to the shoulders in their side's colour, the head a ring, a drawing
// laid over a pose in a third colour, broad and translucent. A pose's lines
// are drawn far to near (by their depth in the view), so the nearer limb
// covers the farther, and a line behind the body fades with its distance.
// Pictures are scaled to fit, y up the page, on a light background.
//
// The lines carry what tests and pages need to read them: class "bone" with
// data-bone (bones.name), data-from and data-to (the role names of its
// joints), or class "link" for a hip or shoulder line; a side class
// ("left", "right" or "centre"); a pose's group has class "pose" and
// data-frame, a drawing's class "sketch". Coordinates have two decimals.
#pragma once

#include <string>
#include <vector>

#include "pictures/figure_pose.h"
#include "pictures/view_plane.h"
#include "query/sketch.h"

namespace posesketch {

// size: the picture's height and width in pixels. overlay: a drawing laid
// over the pose (its pelvis on the pose's pelvis, or its joints' centroid on
// the same joints' of the pose when it draws no pelvis; scaled so that its
// drawn bones are as long in all as the pose's same bones on this view).
// title: the SVG's <title> (escaped here).
std::string pose_svg(const FigurePose& pose, long frame, const View& view, int size, const Sketch* overlay,
                     const std::string& title);

// A drawing alone, the joints it has (a bone where both ends are drawn).
std::string sketch_svg(const Sketch& drawing, int size, const std::string& title);

struct StripPose {
    long frame;
    FigurePose pose;
};

// Poses side by side in cells of size × 0.75 by size pixels, each labelled
// with its frame number below, all at one scale; seen from a view about the
// up axis they stand at their height above the floor of the view (a jump
// rises), each centred on its pelvis across; from above each is centred on its pelvis.
std::string motion_svg(const std::vector<StripPose>& poses, const View& view, int size, const std::string& title);

}  // namespace posesketch
