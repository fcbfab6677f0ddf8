// The options object of the picture functions (pose_svg, sketch_svg,
// motion_svg): {"view": "side", "size": 320, "sketch": {...}, "y_down": true,
// "poses": 8}. Each function takes only the options that mean something to
// it; any other is an error, as a misspelt one is.
#pragma once

#include <optional>
#include <string>

#include "pictures/view_plane.h"
#include "query/sketch.h"

namespace posesketch {

enum class PictureKind { pose, sketch, motion };

// "pose_svg", "sketch_svg", "motion_svg".
const char* picture_function_name(PictureKind kind);

constexpr int kDefaultPictureSize = 240;
constexpr int kSmallestPictureSize = 32;
constexpr int kLargestPictureSize = 4096;
constexpr int kDefaultStripPoses = 5;
constexpr int kMostStripPoses = 100;

struct PictureOptions {
    View view;                      // "view": "front", "side", "top" or degrees (pose, motion)
    int size = kDefaultPictureSize;  // "size": the picture's height in pixels (a strip: each pose's)
    bool y_down = false;            // "y_down" or "canvas": drawings' y grows downward (pose, sketch)
    std::optional<Sketch> sketch;   // "sketch": a drawing to lay over the pose (pose)
    int poses = kDefaultStripPoses;  // "poses": how many poses a strip shows (motion)
};

// Parses the options of one kind of picture; empty text or null gives the
// defaults. "sketch" is a joints_json, as an object or a string holding one,
// read as sketch_search reads it (y_down applies). Throws
// std::invalid_argument naming the option and what it must be.
PictureOptions parse_picture_options(const std::string& json_text, PictureKind kind);

}  // namespace posesketch
