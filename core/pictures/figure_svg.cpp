#include "pictures/figure_svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include <glm/geometric.hpp>

namespace posesketch {

namespace {

enum class Side { right, left, centre };

const char* side_name(Side s) {
    switch (s) {
        case Side::right: return "right";
        case Side::left: return "left";
        case Side::centre: return "centre";
    }
    return "centre";
}

// One line of a figure: a bone of METHOD §1, or a link from the pelvis to a
// hip or from the neck to a shoulder, which no bone covers but without which
// the limbs would float.
struct Stroke {
    Role from, to;
    int bone;  // -1 for a link
    Side side;
};

constexpr std::array<Stroke, kBoneCount + 4> kStrokes = {{
    {Role::right_shoulder, Role::right_elbow, 0, Side::right},
    {Role::right_elbow, Role::right_wrist, 1, Side::right},
    {Role::left_shoulder, Role::left_elbow, 2, Side::left},
    {Role::left_elbow, Role::left_wrist, 3, Side::left},
    {Role::right_hip, Role::right_knee, 4, Side::right},
    {Role::right_knee, Role::right_ankle, 5, Side::right},
    {Role::left_hip, Role::left_knee, 6, Side::left},
    {Role::left_knee, Role::left_ankle, 7, Side::left},
    {Role::pelvis, Role::neck, 8, Side::centre},
    {Role::neck, Role::head, 9, Side::centre},
    {Role::pelvis, Role::right_hip, -1, Side::right},
    {Role::pelvis, Role::left_hip, -1, Side::left},
    {Role::neck, Role::right_shoulder, -1, Side::right},
    {Role::neck, Role::left_shoulder, -1, Side::left},
}};

// The look, chosen on rendered pictures: colours apart for readers who
// confuse red and green too (orange and blue), a grey body, a head ring with
// a light fill that hides little of what is behind it (the view from above),
// a drawing in broad translucent green (the group, not each line, so that
// joints do not darken where lines overlap), a highlighter over the pose.
constexpr const char* kBackground = "#f8f9fa";
constexpr const char* kRightColour = "#e8590c";
constexpr const char* kLeftColour = "#1971c2";
constexpr const char* kCentreColour = "#495057";
constexpr const char* kSketchColour = "#2f9e44";
constexpr const char* kLabelColour = "#343a40";
constexpr double kLineWidth = 0.022;   // of the picture's height
constexpr double kMargin = 0.07;       // of the picture's height, on every side
constexpr double kHeadOfTorso = 0.2;   // head circle radius, of the pelvis-to-neck length
constexpr const char* kHeadFill = "#dee2e6";
constexpr double kHeadFillOpacity = 0.6;
// A line behind the pelvis fades by kFadePerExtent of opacity for each
// figure's extent it lies behind, down to kFarthestOpacity: the nearer of
// two crossing limbs reads as near even in the front view.
constexpr double kFadePerExtent = 2.5;
constexpr double kFarthestOpacity = 0.35;
constexpr double kOverlayOpacity = 0.55;
constexpr double kOverlayWidth = 1.7;  // of a pose's line

const char* side_colour(Side s) {
    switch (s) {
        case Side::right: return kRightColour;
        case Side::left: return kLeftColour;
        case Side::centre: return kCentreColour;
    }
    return kCentreColour;
}

glm::dvec2 joint(const Sketch& s, Role r) { return *s.joints[static_cast<int>(r)]; }
bool has(const Sketch& s, Role r) { return s.joints[static_cast<int>(r)].has_value(); }

// A figure on the picture plane, in its own units, y up.
struct PlacedFigure {
    Sketch joints;
    std::optional<std::array<double, kRoleCount>> depth;  // poses only: painter's order, from the pelvis
    double extent = 0.0;  // poses: the largest distance between two joints, for fading far lines
    std::optional<glm::dvec2> head_centre;
    double head_radius = 0.0;
    double head_depth = 0.0;
};

struct Box {
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
    double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
    void add(glm::dvec2 p, double r = 0.0) {
        x0 = std::min(x0, p.x - r), y0 = std::min(y0, p.y - r);
        x1 = std::max(x1, p.x + r), y1 = std::max(y1, p.y + r);
    }
    void add(const PlacedFigure& f) {
        for (const auto& j : f.joints.joints)
            if (j) add(*j);
        if (f.head_centre) add(*f.head_centre, f.head_radius);
    }
    bool empty() const { return !(x0 <= x1); }
};

// Picture pixels from figure units: x right, y down the page.
struct Transform {
    double scale = 1.0, x = 0.0, y = 0.0;
    glm::dvec2 operator()(glm::dvec2 p) const { return {x + p.x * scale, y - p.y * scale}; }
};

// The box scaled to fit [left, left + width] × [top, top + height] less the
// margin, centred.
Transform fit(const Box& box, double left, double top, double width, double height, double margin) {
    Transform t;
    if (box.empty()) return t;
    const double bw = box.x1 - box.x0, bh = box.y1 - box.y0;
    const double aw = width - 2 * margin, ah = height - 2 * margin;
    if (bw > 0 || bh > 0) t.scale = std::min(bw > 0 ? aw / bw : INFINITY, bh > 0 ? ah / bh : INFINITY);
    t.x = left + width / 2 - (box.x0 + bw / 2) * t.scale;
    t.y = top + height / 2 + (box.y0 + bh / 2) * t.scale;
    return t;
}

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", v);
    // "-0.00" reads as a mistake.
    return std::string(text) == "-0.00" ? "0.00" : text;
}

std::string escape_xml(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default:
                // XML 1.0 has no place for other control characters.
                if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') out += ' ';
                else out += c;
        }
    }
    return out;
}

void open_svg(std::string& svg, double width, double height, const std::string& title) {
    svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + number(width) + "\" height=\"" + number(height) +
           "\" viewBox=\"0 0 " + number(width) + " " + number(height) + "\">\n";
    svg += "<title>" + escape_xml(title) + "</title>\n";
    svg += "<rect class=\"background\" x=\"0\" y=\"0\" width=\"" + number(width) + "\" height=\"" + number(height) +
           "\" rx=\"" + number(height * 0.03) + "\" fill=\"" + kBackground + "\"/>\n";
}

enum class Look { pose, drawing, overlay };

std::string opacity_attribute(const char* name, double opacity) {
    return opacity < 1.0 ? std::string(" ") + name + "=\"" + number(opacity) + "\"" : std::string();
}

void draw_figure(std::string& svg, const PlacedFigure& figure, const Transform& to_px, double line_width, Look look) {
    struct Item {
        double depth;
        int stroke;  // index into kStrokes, or -1 for the head
    };
    std::vector<Item> items;
    for (int s = 0; s < static_cast<int>(kStrokes.size()); ++s) {
        const Stroke& stroke = kStrokes[s];
        if (!has(figure.joints, stroke.from) || !has(figure.joints, stroke.to)) continue;
        const double depth = figure.depth ? ((*figure.depth)[static_cast<int>(stroke.from)] +
                                             (*figure.depth)[static_cast<int>(stroke.to)]) / 2
                                          : 0.0;
        items.push_back({depth, s});
    }
    if (figure.head_centre) items.push_back({figure.depth ? figure.head_depth : 0.0, -1});
    // Far to near; a drawing has no depth and keeps the strokes' order, head last.
    std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth < b.depth; });
    const auto fade = [&](double depth) {
        if (!figure.depth || !(figure.extent > 0.0) || depth >= 0.0) return 1.0;
        return std::max(kFarthestOpacity, 1.0 + kFadePerExtent * depth / figure.extent);
    };

    const bool overlay = look == Look::overlay;
    const std::string width = number(overlay ? line_width * kOverlayWidth : line_width);
    for (const Item& item : items) {
        if (item.stroke < 0) {
            const glm::dvec2 c = to_px(*figure.head_centre);
            svg += "<circle class=\"head\" cx=\"" + number(c.x) + "\" cy=\"" + number(c.y) + "\" r=\"" +
                   number(figure.head_radius * to_px.scale) + "\"";
            if (overlay)
                svg += " fill=\"none\" stroke=\"" + std::string(kSketchColour) + "\" stroke-width=\"" + width + "\"/>\n";
            else
                svg += " fill=\"" + std::string(kHeadFill) + "\" fill-opacity=\"" + number(kHeadFillOpacity) +
                       "\" stroke=\"" + kCentreColour + "\" stroke-width=\"" + width + "\"" +
                       opacity_attribute("stroke-opacity", fade(item.depth)) + "/>\n";
            continue;
        }
        const Stroke& stroke = kStrokes[item.stroke];
        const glm::dvec2 a = to_px(joint(figure.joints, stroke.from));
        const glm::dvec2 b = to_px(joint(figure.joints, stroke.to));
        svg += "<line class=\"";
        svg += stroke.bone >= 0 ? "bone " : "link ";
        svg += side_name(stroke.side);
        svg += "\"";
        if (stroke.bone >= 0) svg += std::string(" data-bone=\"") + bone_name(static_cast<Bone>(stroke.bone)) + "\"";
        svg += std::string(" data-from=\"") + role_name(stroke.from) + "\" data-to=\"" + role_name(stroke.to) + "\"";
        svg += " x1=\"" + number(a.x) + "\" y1=\"" + number(a.y) + "\" x2=\"" + number(b.x) + "\" y2=\"" +
               number(b.y) + "\"";
        svg += std::string(" stroke=\"") + (overlay ? kSketchColour : side_colour(stroke.side)) + "\" stroke-width=\"" +
               width + "\" stroke-linecap=\"round\"" +
               opacity_attribute("stroke-opacity", overlay ? 1.0 : fade(item.depth)) + "/>\n";
    }
}

// The head circle of a pose: beyond the head joint, which most rigs put at
// the base of the skull, by its radius, in the direction of the head bone.
void place_pose_head(const FigurePose& pose, const ViewPlane& plane, PlacedFigure& figure) {
    const auto at = [&](Role r) { return pose.joints[static_cast<int>(r)]; };
    const glm::dvec3 pelvis = at(Role::pelvis);
    const double radius = kHeadOfTorso * glm::length(at(Role::neck) - pelvis);
    if (!(radius > 0.0) || !std::isfinite(radius)) return;
    const glm::dvec3 head_bone = at(Role::head) - at(Role::neck);
    const double length = glm::length(head_bone);
    const glm::dvec3 centre = at(Role::head) + (length > 0.0 ? head_bone / length : up_vector(pose.up)) * radius;
    figure.head_centre = plane.project(centre - pelvis);
    figure.head_radius = radius;
    figure.head_depth = plane.depth(centre - pelvis);
}

// The same for a drawing, in its plane.
void place_drawing_head(PlacedFigure& figure) {
    const Sketch& s = figure.joints;
    if (!has(s, Role::head)) return;
    double radius = 0.0;
    if (has(s, Role::neck) && has(s, Role::pelvis)) radius = kHeadOfTorso * glm::length(joint(s, Role::neck) - joint(s, Role::pelvis));
    if (!(radius > 0.0) && has(s, Role::neck)) radius = 0.5 * glm::length(joint(s, Role::head) - joint(s, Role::neck));
    if (!(radius > 0.0)) {
        Box box;
        box.add(figure);
        radius = 0.06 * std::max(box.x1 - box.x0, box.y1 - box.y0);
    }
    if (!(radius > 0.0) || !std::isfinite(radius)) return;
    glm::dvec2 direction(0.0, 1.0);
    if (has(s, Role::neck)) {
        const glm::dvec2 d = joint(s, Role::head) - joint(s, Role::neck);
        if (glm::length(d) > 0.0) direction = d / glm::length(d);
    }
    figure.head_centre = joint(s, Role::head) + direction * radius;
    figure.head_radius = radius;
}

PlacedFigure place_pose(const FigurePose& pose, const View& view) {
    const ProjectedFigure projected = project_figure(pose, view);
    PlacedFigure figure;
    figure.joints = projected.joints;
    figure.depth = projected.depth;
    for (const glm::dvec3& a : pose.joints)
        for (const glm::dvec3& b : pose.joints) figure.extent = std::max(figure.extent, glm::length(a - b));
    place_pose_head(pose, ViewPlane(pose.front, pose.up, view), figure);
    return figure;
}

PlacedFigure place_drawing(const Sketch& drawing) {
    PlacedFigure figure;
    figure.joints = drawing;
    place_drawing_head(figure);
    return figure;
}

// The drawing moved and scaled onto the pose (see pose_svg in the header).
PlacedFigure place_overlay(const Sketch& drawing, const PlacedFigure& pose) {
    double drawn = 0.0, posed = 0.0;
    for (int b = 0; b < kBoneCount; ++b) {
        const auto d = drawing.bone(static_cast<Bone>(b));
        const auto p = pose.joints.bone(static_cast<Bone>(b));
        if (!d || !p) continue;
        drawn += glm::length(*d);
        posed += glm::length(*p);
    }
    const double scale = drawn > 0.0 && posed > 0.0 ? posed / drawn : 1.0;
    glm::dvec2 from(0.0), to(0.0);
    if (has(drawing, Role::pelvis)) {
        from = joint(drawing, Role::pelvis);
        to = joint(pose.joints, Role::pelvis);
    } else {
        int n = 0;
        for (int r = 0; r < kRoleCount; ++r) {
            if (!drawing.joints[r] || !pose.joints.joints[r]) continue;
            from += *drawing.joints[r];
            to += *pose.joints.joints[r];
            ++n;
        }
        if (n > 0) from /= double(n), to /= double(n);
    }
    Sketch moved;
    for (int r = 0; r < kRoleCount; ++r)
        if (drawing.joints[r]) moved.joints[r] = to + (*drawing.joints[r] - from) * scale;
    return place_drawing(moved);
}

}  // namespace

std::string pose_svg(const FigurePose& pose, long frame, const View& view, int size, const Sketch* overlay,
                     const std::string& title) {
    const PlacedFigure figure = place_pose(pose, view);
    std::optional<PlacedFigure> drawing;
    if (overlay) drawing = place_overlay(*overlay, figure);
    Box box;
    box.add(figure);
    if (drawing) box.add(*drawing);
    const double h = size;
    const Transform to_px = fit(box, 0, 0, h, h, kMargin * h);
    std::string svg;
    open_svg(svg, h, h, title);
    svg += "<g class=\"pose\" data-frame=\"" + std::to_string(frame) + "\" data-view=\"" + escape_xml(view_name(view)) +
           "\">\n";
    draw_figure(svg, figure, to_px, kLineWidth * h, Look::pose);
    svg += "</g>\n";
    if (drawing) {
        // Translucent as a whole, so that its lines do not darken where they overlap.
        svg += "<g class=\"sketch\" opacity=\"" + number(kOverlayOpacity) + "\">\n";
        draw_figure(svg, *drawing, to_px, kLineWidth * h, Look::overlay);
        svg += "</g>\n";
    }
    svg += "</svg>\n";
    return svg;
}

std::string sketch_svg(const Sketch& drawing, int size, const std::string& title) {
    const PlacedFigure figure = place_drawing(drawing);
    Box box;
    box.add(figure);
    const double h = size;
    const Transform to_px = fit(box, 0, 0, h, h, kMargin * h);
    std::string svg;
    open_svg(svg, h, h, title);
    svg += "<g class=\"sketch\">\n";
    draw_figure(svg, figure, to_px, kLineWidth * h, Look::drawing);
    svg += "</g>\n</svg>\n";
    return svg;
}

std::string motion_svg(const std::vector<StripPose>& poses, const View& view, int size, const std::string& title) {
    const double h = size, cell = 0.75 * h, label = std::max(12.0, 0.08 * h);
    const double width = cell * std::max<std::size_t>(poses.size(), 1);
    // Every pose in the units of the figures, across from its own pelvis and,
    // seen about the up axis, up from the view's floor: one box for all sets
    // the one scale.
    std::vector<PlacedFigure> figures;
    Box box;
    for (const StripPose& p : poses) {
        PlacedFigure figure = place_pose(p.pose, view);
        const glm::dvec2 lift(0.0, view.from_above ? 0.0 : project_figure(p.pose, view).pelvis.y);
        for (auto& j : figure.joints.joints)
            if (j) *j += lift;
        if (figure.head_centre) *figure.head_centre += lift;
        // Centred across: the box is symmetric about the pelvis.
        for (const auto& j : figure.joints.joints)
            if (j) box.add({-std::abs(j->x), j->y}), box.add({std::abs(j->x), j->y});
        if (figure.head_centre) {
            const glm::dvec2 c = *figure.head_centre;
            box.add({-std::abs(c.x), c.y}, figure.head_radius), box.add({std::abs(c.x), c.y}, figure.head_radius);
        }
        figures.push_back(std::move(figure));
    }
    std::string svg;
    open_svg(svg, width, h + label, title);
    const double margin = kMargin * h;
    Transform common = fit(box, 0, 0, cell, h, margin);
    for (std::size_t i = 0; i < figures.size(); ++i) {
        Transform to_px = common;
        to_px.x = cell * i + cell / 2;  // the pelvis in the middle of the cell
        svg += "<g class=\"pose\" data-frame=\"" + std::to_string(poses[i].frame) + "\" data-view=\"" +
               escape_xml(view_name(view)) + "\">\n";
        draw_figure(svg, figures[i], to_px, kLineWidth * h, Look::pose);
        svg += "<text class=\"label\" x=\"" + number(cell * i + cell / 2) + "\" y=\"" + number(h + label * 0.35) +
               "\" text-anchor=\"middle\" font-family=\"sans-serif\" font-size=\"" + number(label * 0.8) +
               "\" fill=\"" + kLabelColour + "\">" + std::to_string(poses[i].frame) + "</text>\n";
        svg += "</g>\n";
    }
    svg += "</svg>\n";
    return svg;
}

}  // namespace posesketch
