// The SVG pictures read back by an XML parser: their lines are the view's
// projection of the figure's joints (up to the fit to the picture), left
// limbs on the viewer's right in the front view, the nearer limb drawn over
// the farther, a drawing laid on at the pelvis and at the pose's size, and
// a strip at one scale with its frame numbers.
#include "pictures/figure_svg.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "svg_reader.h"

namespace posesketch {
namespace {

using testing::read_svg;
using testing::SvgGroup;
using testing::SvgPicture;

// A performer standing at the origin of a Y-up world, facing +Z (left +X),
// the left arm raised sideways, the right arm reaching forward, the right
// knee lifted forward: every view tells them apart.
FigurePose standing(double x = 0.0) {
    FigurePose pose;
    const auto set = [&](Role r, double px, double py, double pz) { pose.joints[static_cast<int>(r)] = {x + px, py, pz}; };
    set(Role::pelvis, 0, 100, 0);
    set(Role::neck, 0, 150, 2);
    set(Role::head, 0, 160, 3);
    set(Role::left_shoulder, 18, 145, 0);
    set(Role::left_elbow, 45, 160, 0);
    set(Role::left_wrist, 70, 175, 0);
    set(Role::right_shoulder, -18, 145, 0);
    set(Role::right_elbow, -20, 145, 28);
    set(Role::right_wrist, -22, 145, 55);
    set(Role::left_hip, 10, 98, 0);
    set(Role::left_knee, 11, 55, 2);
    set(Role::left_ankle, 12, 8, 0);
    set(Role::right_hip, -10, 98, 0);
    set(Role::right_knee, -12, 80, 35);
    set(Role::right_ankle, -13, 40, 30);
    pose.front = {0, 0, 1};
    pose.up = UpAxis::y;
    return pose;
}

// The figure's joints on a view, as the test computes them: METHOD §7's
// formula with left = +X and forward = +Z.
std::map<std::string, std::pair<double, double>> expected_joints(const FigurePose& pose, const View& view) {
    std::map<std::string, std::pair<double, double>> out;
    const double c = std::cos(view.degrees * M_PI / 180), s = std::sin(view.degrees * M_PI / 180);
    for (int r = 0; r < kRoleCount; ++r) {
        const glm::dvec3 p = pose.joints[r];
        const double x = view.from_above ? p.x : c * p.x - s * p.z;
        const double y = view.from_above ? -p.z : p.y;
        out[role_name(static_cast<Role>(r))] = {x, y};
    }
    return out;
}

const SvgGroup& only_group(const SvgPicture& picture, const std::string& kind) {
    for (const SvgGroup& g : picture.groups)
        if (g.kind == kind) return g;
    static const SvgGroup none;
    ADD_FAILURE() << "no group of class " << kind;
    return none;
}

double drawn_x(const testing::DrawnJoints& joints, const std::string& role) { return joints.at.at(role).first; }

TEST(PoseSvg, IsAnSvgDocumentOfTheAskedSizeWithItsTitle) {
    const std::string svg = pose_svg(standing(), 12, View::front(), 300, nullptr, "clip 3 ('a <b> & \"c\"'), frame 12");
    const SvgPicture picture = read_svg(svg);
    ASSERT_TRUE(picture.parsed) << picture.error << "\n" << svg;
    EXPECT_EQ(picture.width, 300);
    EXPECT_EQ(picture.height, 300);
    EXPECT_EQ(picture.view_box, "0 0 300.00 300.00");
    EXPECT_EQ(picture.title, "clip 3 ('a <b> & \"c\"'), frame 12");
    const SvgGroup& pose = only_group(picture, "pose");
    EXPECT_EQ(pose.attributes.at("data-frame"), "12");
    EXPECT_EQ(pose.attributes.at("data-view"), "front");
    EXPECT_EQ(pose.lines.size(), 14u);  // ten bones and four links
    EXPECT_EQ(pose.circles.size(), 1u);
}

TEST(PoseSvg, LinesAreTheViewsProjectionOfTheJointsOnEveryView) {
    const FigurePose pose = standing(7.0);
    for (const View& view : {View::front(), View::side(), View::top(), View{false, 30}, View{false, 200}}) {
        SCOPED_TRACE(view_name(view));
        const SvgPicture picture = read_svg(pose_svg(pose, 0, view, 240, nullptr, "t"));
        ASSERT_TRUE(picture.parsed) << picture.error;
        const testing::DrawnJoints joints = testing::drawn_joints(only_group(picture, "pose"));
        EXPECT_TRUE(joints.consistent);
        EXPECT_EQ(joints.at.size(), 15u);
        const testing::PictureFit fit = testing::fit_picture(expected_joints(pose, view), joints);
        EXPECT_EQ(fit.joints, 15);
        EXPECT_GT(fit.scale, 0.0);          // not mirrored, y up the page
        EXPECT_LT(fit.worst, 0.01);         // two decimals
        for (const auto& [role, p] : joints.at) {  // inside the picture
            EXPECT_GE(p.first, 0.0) << role;
            EXPECT_LE(p.first, 240.0) << role;
            EXPECT_GE(p.second, 0.0) << role;
            EXPECT_LE(p.second, 240.0) << role;
        }
    }
}

TEST(PoseSvg, FrontViewHasTheLeftLimbsOnTheViewersRightInTheirOwnColour) {
    const SvgPicture picture = read_svg(pose_svg(standing(), 0, View::front(), 240, nullptr, "t"));
    const SvgGroup& pose = only_group(picture, "pose");
    const testing::DrawnJoints joints = testing::drawn_joints(pose);
    for (const char* side : {"shoulder", "elbow", "wrist", "hip", "knee", "ankle"})
        EXPECT_GT(drawn_x(joints, std::string("left_") + side), drawn_x(joints, std::string("right_") + side)) << side;
    std::set<std::string> left, right, centre;
    for (const auto& line : pose.lines)
        (line.side == "left" ? left : line.side == "right" ? right : centre).insert(line.stroke);
    ASSERT_EQ(left.size(), 1u);
    ASSERT_EQ(right.size(), 1u);
    ASSERT_EQ(centre.size(), 1u);
    EXPECT_NE(*left.begin(), *right.begin());
    EXPECT_NE(*left.begin(), *centre.begin());
    EXPECT_NE(*right.begin(), *centre.begin());
    const auto* forearm = SvgPicture::find(pose, "left_elbow", "left_wrist");
    ASSERT_NE(forearm, nullptr);
    EXPECT_EQ(forearm->kind, "bone");
    EXPECT_EQ(forearm->bone, "left_forearm");
    EXPECT_EQ(forearm->side, "left");
    const auto* link = SvgPicture::find(pose, "neck", "right_shoulder");
    ASSERT_NE(link, nullptr);
    EXPECT_EQ(link->kind, "link");
}

TEST(PoseSvg, HeadIsACircleAboveTheHeadJoint) {
    const SvgPicture picture = read_svg(pose_svg(standing(), 0, View::front(), 240, nullptr, "t"));
    const SvgGroup& pose = only_group(picture, "pose");
    ASSERT_EQ(pose.circles.size(), 1u);
    const auto& head = pose.circles[0];
    const auto joints = testing::drawn_joints(pose);
    EXPECT_EQ(head.kind, "head");
    EXPECT_LT(head.cy, joints.at.at("head").second);  // above it on the page
    EXPECT_GT(head.r, 3.0);
}

// Seen from the performer's left, the left limbs are the near ones: drawn
// after (over) the right ones; from the right the other way round.
TEST(PoseSvg, NearerLimbsAreDrawnOverFartherOnes) {
    for (const double degrees : {90.0, 270.0}) {
        const SvgPicture picture = read_svg(pose_svg(standing(), 0, View{false, degrees}, 240, nullptr, "t"));
        const SvgGroup& pose = only_group(picture, "pose");
        int last_far = -1, first_near = 1000;
        const std::string near = degrees == 90.0 ? "left" : "right";
        for (int i = 0; i < static_cast<int>(pose.lines.size()); ++i) {
            const auto& line = pose.lines[i];
            if (line.kind != "bone" || line.side == "centre") continue;
            if (line.side == near) first_near = std::min(first_near, i);
            else last_far = std::max(last_far, i);
        }
        EXPECT_LT(last_far, first_near) << degrees;
    }
}

// Behind the pelvis a line fades with its distance; in front it does not.
TEST(PoseSvg, LinesBehindTheBodyFade) {
    const SvgPicture front = read_svg(pose_svg(standing(), 0, View::front(), 240, nullptr, "t"));
    const SvgPicture back = read_svg(pose_svg(standing(), 0, View{false, 180}, 240, nullptr, "t"));
    const auto* reach_front = SvgPicture::find(only_group(front, "pose"), "right_elbow", "right_wrist");
    const auto* reach_back = SvgPicture::find(only_group(back, "pose"), "right_elbow", "right_wrist");
    EXPECT_EQ(reach_front->opacity, 1.0);  // the right arm reaches toward the viewer
    EXPECT_LT(reach_back->opacity, 0.8);   // seen from behind it reaches away
    EXPECT_GE(reach_back->opacity, 0.35);
    EXPECT_EQ(SvgPicture::find(only_group(back, "pose"), "left_elbow", "left_wrist")->opacity, 1.0);  // level with the pelvis
}

Sketch drawing_of(const std::map<Role, glm::dvec2>& joints) {
    Sketch s;
    for (const auto& [role, p] : joints) s.joints[static_cast<int>(role)] = p;
    return s;
}

double drawn_length(const SvgGroup& group) {
    double total = 0;
    for (const auto& line : group.lines)
        if (line.kind == "bone") total += std::hypot(line.x2 - line.x1, line.y2 - line.y1);
    return total;
}

TEST(PoseSvg, ADrawingIsLaidOnAtThePelvisAndAtThePosesSize) {
    // The standing figure's torso, legs and left arm, drawn small and elsewhere.
    const Sketch drawing = drawing_of({{Role::pelvis, {5, 5}}, {Role::neck, {5, 6}}, {Role::head, {5, 6.3}},
                                       {Role::left_shoulder, {5.3, 5.9}}, {Role::left_elbow, {5.8, 6.2}},
                                       {Role::left_wrist, {6.3, 6.5}}, {Role::left_hip, {5.2, 5}},
                                       {Role::left_knee, {5.2, 4.1}}, {Role::left_ankle, {5.2, 3.2}}});
    const FigurePose figure = standing();
    const SvgPicture picture = read_svg(pose_svg(figure, 0, View::front(), 240, &drawing, "t"));
    ASSERT_TRUE(picture.parsed) << picture.error;
    const SvgGroup& pose = only_group(picture, "pose");
    const SvgGroup& sketch = only_group(picture, "sketch");
    EXPECT_EQ(sketch.lines.size(), 6u + 2u);  // torso, head, left arm, left leg; pelvis-hip and neck-shoulder
    const auto pose_joints = testing::drawn_joints(pose), sketch_joints = testing::drawn_joints(sketch);
    EXPECT_NEAR(sketch_joints.at.at("pelvis").first, pose_joints.at.at("pelvis").first, 0.01);
    EXPECT_NEAR(sketch_joints.at.at("pelvis").second, pose_joints.at.at("pelvis").second, 0.01);
    // As long in all as the same bones of the pose.
    double posed = 0;
    for (const char* bone : {"torso", "head", "left_upper_arm", "left_forearm", "left_thigh", "left_shin"})
        for (const auto& line : pose.lines)
            if (line.bone == bone) posed += std::hypot(line.x2 - line.x1, line.y2 - line.y1);
    EXPECT_NEAR(drawn_length(sketch), posed, 0.05);
    // The drawing's own shape, only moved and scaled.
    std::map<std::string, std::pair<double, double>> drawn;
    for (int r = 0; r < kRoleCount; ++r)
        if (drawing.joints[r]) drawn[role_name(static_cast<Role>(r))] = {drawing.joints[r]->x, drawing.joints[r]->y};
    EXPECT_LT(testing::fit_picture(drawn, sketch_joints).worst, 0.01);
    std::set<std::string> pose_colours;
    for (const auto& line : pose.lines) pose_colours.insert(line.stroke);
    EXPECT_LT(std::stod(sketch.attributes.at("opacity")), 1.0);  // the pose shows through
    for (const auto& line : sketch.lines) EXPECT_EQ(pose_colours.count(line.stroke), 0u) << line.stroke;  // a third colour
}

TEST(PoseSvg, ADrawingWithoutAPelvisIsLaidOnAtItsJointsMiddle) {
    const Sketch arms = drawing_of({{Role::left_shoulder, {0, 0}}, {Role::left_elbow, {1, 0.5}}, {Role::left_wrist, {2, 1}}});
    const SvgPicture picture = read_svg(pose_svg(standing(), 0, View::front(), 240, &arms, "t"));
    const auto pose = testing::drawn_joints(only_group(picture, "pose"));
    const auto sketch = testing::drawn_joints(only_group(picture, "sketch"));
    for (int axis = 0; axis < 2; ++axis) {
        double a = 0, b = 0;
        for (const char* role : {"left_shoulder", "left_elbow", "left_wrist"}) {
            a += axis ? pose.at.at(role).second : pose.at.at(role).first;
            b += axis ? sketch.at.at(role).second : sketch.at.at(role).first;
        }
        EXPECT_NEAR(a, b, 0.03) << axis;
    }
}

TEST(SketchSvg, DrawsTheDrawnBonesOnlyInTheSameLook) {
    const Sketch drawing = drawing_of({{Role::pelvis, {0, 1}}, {Role::neck, {0, 1.6}}, {Role::head, {0, 1.9}},
                                       {Role::right_shoulder, {-0.2, 1.55}}, {Role::right_elbow, {-0.25, 1.85}},
                                       {Role::right_wrist, {-0.3, 2.15}}, {Role::left_shoulder, {0.2, 1.55}}});
    const SvgPicture picture = read_svg(sketch_svg(drawing, 200, "drawing"));
    ASSERT_TRUE(picture.parsed) << picture.error;
    EXPECT_EQ(picture.width, 200);
    const SvgGroup& sketch = only_group(picture, "sketch");
    // torso, head, right upper arm and forearm; neck to both shoulders
    EXPECT_EQ(sketch.lines.size(), 6u);
    EXPECT_EQ(SvgPicture::find(sketch, "left_shoulder", "left_elbow"), nullptr);
    EXPECT_EQ(sketch.circles.size(), 1u);
    std::map<std::string, std::pair<double, double>> drawn;
    for (int r = 0; r < kRoleCount; ++r)
        if (drawing.joints[r]) drawn[role_name(static_cast<Role>(r))] = {drawing.joints[r]->x, drawing.joints[r]->y};
    const testing::PictureFit fit = testing::fit_picture(drawn, testing::drawn_joints(sketch));
    EXPECT_GT(fit.scale, 0.0);
    EXPECT_LT(fit.worst, 0.01);
    // The colours of a pose: right limbs in the pose's right colour.
    const SvgPicture pose = read_svg(pose_svg(standing(), 0, View::front(), 200, nullptr, "t"));
    EXPECT_EQ(SvgPicture::find(sketch, "right_elbow", "right_wrist")->stroke,
              SvgPicture::find(only_group(pose, "pose"), "right_elbow", "right_wrist")->stroke);
    EXPECT_EQ(SvgPicture::find(sketch, "right_elbow", "right_wrist")->opacity, 1.0);
}

TEST(MotionSvg, PosesSideBySideAtOneScaleEachLabelledWithItsFrame) {
    std::vector<StripPose> poses;
    for (int i = 0; i < 4; ++i) {
        FigurePose p = standing(40.0 * i);                  // walking off to the left
        for (auto& j : p.joints) j.y += i == 2 ? 30.0 : 0.0;  // frame 20 is in the air
        poses.push_back({10L * i, p});
    }
    const SvgPicture picture = read_svg(motion_svg(poses, View::front(), 200, "strip"));
    ASSERT_TRUE(picture.parsed) << picture.error;
    EXPECT_EQ(picture.width, 4 * 150);
    EXPECT_GT(picture.height, 200);  // room for the labels
    ASSERT_EQ(picture.groups.size(), 4u);
    double scale = 0, floor_y = 0;
    for (int i = 0; i < 4; ++i) {
        const SvgGroup& g = picture.groups[i];
        EXPECT_EQ(g.attributes.at("data-frame"), std::to_string(10 * i));
        ASSERT_EQ(g.texts.size(), 1u);
        EXPECT_EQ(g.texts[0], std::to_string(10 * i));
        const auto joints = testing::drawn_joints(g);
        const testing::PictureFit fit = testing::fit_picture(expected_joints(poses[i].pose, View::front()), joints);
        EXPECT_LT(fit.worst, 0.01);
        if (i == 0) scale = fit.scale, floor_y = fit.y;
        EXPECT_NEAR(fit.scale, scale, 1e-6);  // one scale
        // Each pelvis in the middle of its cell; every pose at its height
        // above one floor, so the jump stands higher.
        EXPECT_NEAR(joints.at.at("pelvis").first, 150 * i + 75, 0.01);
        EXPECT_NEAR(fit.y, floor_y, 0.01);
        const double pelvis_y = joints.at.at("pelvis").second;
        EXPECT_NEAR(pelvis_y, floor_y - scale * (i == 2 ? 130 : 100), 0.01);
    }
}

}  // namespace
}  // namespace posesketch
