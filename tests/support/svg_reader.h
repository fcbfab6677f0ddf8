// The pictures of figure_svg.h read back by a real XML parser (tinyxml2), so
// that tests check what a browser would get: a well-formed document and the
// numbers in its attributes, not the text the writer meant to produce.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace posesketch::testing {

struct SvgLine {
    std::string kind;  // "bone" or "link"
    std::string side;  // "left", "right", "centre"
    std::string bone, from, to;  // data-bone (bones only), data-from, data-to
    double x1, y1, x2, y2;
    std::string stroke;
    double opacity;    // stroke-opacity, 1 when not given
};

struct SvgCircle {
    std::string kind;  // class
    double cx, cy, r;
};

struct SvgGroup {
    std::string kind;  // "pose" or "sketch"
    std::map<std::string, std::string> attributes;
    std::vector<SvgLine> lines;  // in document order (drawing order)
    std::vector<SvgCircle> circles;
    std::vector<std::string> texts;
};

struct SvgPicture {
    bool parsed = false;
    std::string error;  // tinyxml2's, when not parsed
    double width = 0, height = 0;
    std::string view_box, title;
    std::vector<SvgGroup> groups;

    // The line of a group that goes from `from` to `to`, or nullptr.
    static const SvgLine* find(const SvgGroup& group, const std::string& from, const std::string& to);
};

SvgPicture read_svg(const std::string& text);

// Where each joint of a group's lines is drawn, by role name; `consistent`
// is false when two lines put one joint at different points (more than
// 0.01 px apart).
struct DrawnJoints {
    std::map<std::string, std::pair<double, double>> at;
    bool consistent = true;
};
DrawnJoints drawn_joints(const SvgGroup& group);

// The picture's scale and offset from figure units (y up) to pixels
// (y down) that best fit the drawn joints to `expected` (least squares over
// the joints both have), and the largest distance in pixels of a drawn joint
// from where that fit puts it.
struct PictureFit {
    double scale = 0, x = 0, y = 0;
    double worst = 0;
    int joints = 0;
};
PictureFit fit_picture(const std::map<std::string, std::pair<double, double>>& expected, const DrawnJoints& drawn);

}  // namespace posesketch::testing
