#include "query/sketch.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "features/body_frame.h"
#include "features/index_config.h"
#include "features/part_keys.h"

namespace posesketch {
namespace {

constexpr double kPi = 3.14159265358979323846;

const char* kFullFigure = R"({
  "head": [0, 170], "neck": [0, 150], "pelvis": [0, 100],
  "right_shoulder": [-20, 148], "right_elbow": [-40, 120], "right_wrist": [-50, 95],
  "left_shoulder": [20, 148], "left_elbow": [42, 125], "left_wrist": [60, 140],
  "right_hip": [-10, 98], "right_knee": [-15, 55], "right_ankle": [-18, 5],
  "left_hip": [10, 98], "left_knee": [25, 55], "left_ankle": [30, 5]
})";

// The message of the std::invalid_argument that parsing throws.
std::string parse_error(const std::string& json, SketchParseOptions options = {}) {
    try {
        parse_sketch_json(json, options);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(ParseSketch, ReadsEveryJointAndConstrainsEveryPart) {
    const Sketch s = parse_sketch_json(kFullFigure);
    for (int r = 0; r < kRoleCount; ++r) EXPECT_TRUE(s.joints[r].has_value()) << role_name(Role(r));
    for (int p = 0; p < kPartCount; ++p) EXPECT_TRUE(s.constrained(Part(p))) << part_name(Part(p));
    // right_elbow - right_shoulder = (-40, 120) - (-20, 148)
    const auto upper_arm = s.bone(Bone::right_upper_arm);
    ASSERT_TRUE(upper_arm);
    EXPECT_DOUBLE_EQ(upper_arm->x, -20.0);
    EXPECT_DOUBLE_EQ(upper_arm->y, -28.0);
    // The torso part is pelvis -> neck and neck -> head.
    EXPECT_DOUBLE_EQ(s.bone(Bone::torso)->y, 50.0);
    EXPECT_DOUBLE_EQ(s.bone(Bone::head)->y, 20.0);
}

TEST(SketchToJson, ReadsBackToExactlyTheSameSketch) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0.0, 50.0);
    for (int i = 0; i < 200; ++i) {
        Sketch s;
        for (int r = 0; r < kRoleCount; ++r)
            if (i % 3 || r != static_cast<int>(Role::head)) s.joints[r] = glm::dvec2(g(rng), i == 0 ? -0.0 : g(rng));
        const Sketch back = parse_sketch_json(sketch_to_json(s));
        for (int r = 0; r < kRoleCount; ++r) {
            ASSERT_EQ(back.joints[r].has_value(), s.joints[r].has_value());
            if (!s.joints[r]) continue;
            EXPECT_EQ(back.joints[r]->x, s.joints[r]->x);
            EXPECT_EQ(back.joints[r]->y, s.joints[r]->y);
        }
    }
}

TEST(SketchToJson, WritesTheJointsInRoleOrder) {
    Sketch s;
    s.joints[static_cast<int>(Role::head)] = glm::dvec2(0, 1.5);
    s.joints[static_cast<int>(Role::pelvis)] = glm::dvec2(0.25, -0.0);
    EXPECT_EQ(sketch_to_json(s), R"({"pelvis":[0.25,0],"head":[0,1.5]})");
    s.joints[0] = glm::dvec2(NAN, 0);
    EXPECT_THROW(sketch_to_json(s), std::invalid_argument);
}

TEST(ParseSketch, CanvasCoordinatesFlipY) {
    const Sketch s = parse_sketch_json(R"({"pelvis": [0, 100], "neck": [0, 50], "head": [0, 30]})",
                                       SketchParseOptions{true});
    // On a canvas y grows downward, so the neck drawn above the pelvis points up.
    EXPECT_DOUBLE_EQ(s.bone(Bone::torso)->x, 0.0);
    EXPECT_DOUBLE_EQ(s.bone(Bone::torso)->y, 50.0);
    EXPECT_DOUBLE_EQ(s.bone(Bone::head)->y, 20.0);
}

TEST(ParseSketch, PartWithMissingJointIsUnconstrained) {
    const Sketch s = parse_sketch_json(
        R"({"right_shoulder": [0, 0], "right_elbow": [-1, -1], "right_wrist": [-1, -2],
            "left_shoulder": [1, 0], "left_elbow": [2, -1]})");
    EXPECT_TRUE(s.constrained(Part::right_arm));
    EXPECT_FALSE(s.constrained(Part::left_arm));
    EXPECT_TRUE(s.bone(Bone::left_upper_arm).has_value());
    EXPECT_FALSE(s.bone(Bone::left_forearm).has_value());
    EXPECT_FALSE(s.constrained(Part::torso));
    EXPECT_FALSE(s.constrained(Part::right_leg));
}

TEST(Sketch, IncompletePartsAreTheOnesDrawnInPart) {
    const Sketch s = parse_sketch_json(R"({"pelvis": [0, 0], "neck": [0, 10], "head": [1, 14],
        "right_shoulder": [-2, 9], "right_elbow": [-6, 5], "left_hip": [2, 0]})");
    EXPECT_TRUE(s.incomplete(Part::right_arm));
    EXPECT_TRUE(s.incomplete(Part::left_leg));
    EXPECT_FALSE(s.incomplete(Part::torso)) << "drawn whole";
    EXPECT_FALSE(s.incomplete(Part::left_arm)) << "not drawn at all";
    EXPECT_FALSE(s.incomplete(Part::right_leg));
}

TEST(Sketch, MirrorSwapsLeftAndRightAndNegatesX) {
    const Sketch s = parse_sketch_json(R"({"pelvis": [0, 0], "neck": [1, 10], "head": [2, 14],
        "right_shoulder": [-2, 9], "right_elbow": [-6, 5], "right_wrist": [-7, 1]})");
    const Sketch m = mirror_sketch(s);
    EXPECT_EQ(*m.joints[int(Role::neck)], glm::dvec2(-1, 10));
    EXPECT_EQ(*m.joints[int(Role::left_elbow)], glm::dvec2(6, 5));
    EXPECT_EQ(*m.joints[int(Role::left_wrist)], glm::dvec2(7, 1));
    EXPECT_FALSE(m.joints[int(Role::right_elbow)]);
    EXPECT_TRUE(m.constrained(Part::left_arm));
    EXPECT_FALSE(m.constrained(Part::right_arm));
    EXPECT_EQ(sketch_to_json(mirror_sketch(m)), sketch_to_json(s));
}

TEST(ParseSketch, IntegerAndFractionalCoordinates) {
    const Sketch s = parse_sketch_json(R"({"pelvis": [0.5, -2], "neck": [1.5e0, 3], "head": [1, 4.25]})");
    EXPECT_DOUBLE_EQ(s.bone(Bone::torso)->x, 1.0);
    EXPECT_DOUBLE_EQ(s.bone(Bone::torso)->y, 5.0);
}

TEST(ParseSketchErrors, NotJsonNamesThePosition) {
    const std::string m = parse_error(R"({"head": [0, 1],)");
    EXPECT_NE(m.find("not valid JSON"), std::string::npos) << m;
    EXPECT_NE(m.find("line 1, column"), std::string::npos) << m;
    EXPECT_EQ(m.find("json.exception"), std::string::npos) << m;
    EXPECT_NE(parse_error("").find("not valid JSON"), std::string::npos);
}

TEST(ParseSketchErrors, NotAnObject) {
    EXPECT_NE(parse_error("[[0, 1], [2, 3]]").find("must be a JSON object"), std::string::npos);
    EXPECT_NE(parse_error("42").find("must be a JSON object mapping joint names to [x, y], got a number"), std::string::npos);
    EXPECT_NE(parse_error("null").find("got null"), std::string::npos);
}

TEST(ParseSketchErrors, UnknownJointIsNamed) {
    const std::string m = parse_error(R"({"pelvis": [0, 0], "neck": [0, 1], "head": [0, 2], "hand": [1, 1]})");
    EXPECT_NE(m.find("unknown joint name 'hand'"), std::string::npos) << m;
    EXPECT_NE(m.find("right_shoulder"), std::string::npos) << "lists the valid names: " << m;
    EXPECT_NE(parse_error(R"({"Head": [0, 1]})").find("'Head'"), std::string::npos);
}

TEST(ParseSketchErrors, ValueThatIsNotAPair) {
    EXPECT_NE(parse_error(R"({"head": [0]})").find("joint 'head' must be [x, y], got an array of 1"),
              std::string::npos);
    EXPECT_NE(parse_error(R"({"neck": [0, 1, 2]})").find("joint 'neck' must be [x, y]"),
              std::string::npos);
    EXPECT_NE(parse_error(R"({"neck": {"x": 0, "y": 1}})").find("got an object"), std::string::npos);
    EXPECT_NE(parse_error(R"({"neck": "0,1"})").find("got a string"), std::string::npos);
    EXPECT_NE(parse_error(R"({"neck": null})").find("joint 'neck' must be [x, y], got null"),
              std::string::npos);
}

TEST(ParseSketchErrors, CoordinateThatIsNotAFiniteNumber) {
    std::string m = parse_error(R"({"pelvis": [0, 0], "neck": ["1", 2], "head": [0, 3]})");
    EXPECT_NE(m.find("joint 'neck': x must be a finite number, got a string"), std::string::npos) << m;
    m = parse_error(R"({"pelvis": [0, 0], "neck": [1, true], "head": [0, 3]})");
    EXPECT_NE(m.find("joint 'neck': y must be a finite number, got a boolean"), std::string::npos) << m;
    m = parse_error(R"({"pelvis": [0, 0], "neck": [1, null], "head": [0, 3]})");
    EXPECT_NE(m.find("y must be a finite number, got null"), std::string::npos) << m;
    // JSON has no infinity; the parser reports an overflowing literal itself.
    m = parse_error(R"({"pelvis": [0, 0], "neck": [1e999, 2], "head": [0, 3]})");
    EXPECT_NE(m.find("not a finite number"), std::string::npos) << m;
    EXPECT_NE(m.find("1e999"), std::string::npos) << m;
}

TEST(ParseSketchErrors, ZeroLengthBoneIsNamed) {
    const std::string m = parse_error(
        R"({"right_shoulder": [0, 0], "right_elbow": [-1, -1], "right_wrist": [-1, -1]})");
    EXPECT_NE(m.find("bone 'right_forearm' has zero length"), std::string::npos) << m;
    EXPECT_NE(m.find("right_elbow and right_wrist"), std::string::npos) << m;
    // A drawn bone of an unconstrained part is still a drawn bone.
    EXPECT_NE(parse_error(R"({"pelvis": [0, 0], "neck": [0, 1], "head": [0, 2],
                              "left_hip": [3, 3], "left_knee": [3, 3]})")
                  .find("bone 'left_thigh' has zero length"),
              std::string::npos);
}

TEST(ParseSketchErrors, BoneTooLongForADoubleIsNamed) {
    // Both joints are finite; their difference is not.
    const std::string m = parse_error(R"({"pelvis": [0, -1.5e308], "neck": [0, 1.5e308], "head": [0, 1.6e308]})");
    EXPECT_NE(m.find("sketch bone 'torso' is too long: pelvis and neck"), std::string::npos) << m;
}

TEST(ParseSketchErrors, JointGivenTwiceIsAnError) {
    // The parser would keep the last one silently.
    const std::string m = parse_error(R"({"pelvis": [0, 0], "neck": [0, 1], "head": [0, 2], "neck": [5, 1]})");
    EXPECT_NE(m.find("sketch: the key 'neck' is given twice"), std::string::npos) << m;
}

TEST(ParseSketchErrors, TextAfterANulIsNotIgnored) {
    const std::string text = std::string(R"({"pelvis": [0, 0], "neck": [0, 1], "head": [0, 2]})") + '\0' + "junk";
    const std::string m = parse_error(text);
    EXPECT_NE(m.find("sketch: a NUL byte at byte 50"), std::string::npos) << m;
}

TEST(ParseSketchErrors, DeepNestingAndHugeNamesGiveShortErrors) {
    const std::string deep(100000, '[');
    std::string m = parse_error(deep);
    EXPECT_NE(m.find("sketch: arrays and objects nest deeper than 64 levels"), std::string::npos) << m;
    m = parse_error(R"({"pelvis": [0, 0], "neck": [0, 1], "head": [0, 2], ")" + std::string(1 << 20, 'x') + R"(": [1, 1]})");
    EXPECT_NE(m.find("unknown joint name 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...' in sketch"), std::string::npos)
        << m.substr(0, 200);
    EXPECT_LT(m.size(), 400u);
}

TEST(ParseSketchErrors, NothingToMatch) {
    EXPECT_NE(parse_error("{}").find("nothing to match"), std::string::npos);
    const std::string m = parse_error(R"({"right_shoulder": [0, 0], "right_elbow": [-1, -1],
                                         "pelvis": [0, -3], "neck": [0, 0]})");
    EXPECT_NE(m.find("nothing to match"), std::string::npos) << m;
    EXPECT_NE(m.find("torso: pelvis, neck, head"), std::string::npos) << m;
}

// ---- candidate cells -------------------------------------------------------

using Cells = std::vector<std::array<int, 2>>;

TEST(CandidateCells, NinetyDegreeCellsGiveTheTwoCellsOfMethodSection4) {
    const BoneCells c{90.0, 90.0};
    for (double tol : {0.0, 10.0}) {
        // dy > 0 -> vertical cell 0; dx > 0 (figure's left) -> 0 (front) or 1 (back).
        EXPECT_EQ(candidate_cells({1.0, 1.0}, c, 0.0, tol), (Cells{{0, 0}, {1, 0}}));
        EXPECT_EQ(candidate_cells({3.0, 2.0}, c, 0.0, tol), (Cells{{0, 0}, {1, 0}}));
        // dx < 0 -> 3 (front-right) or 2 (back-right).
        EXPECT_EQ(candidate_cells({-1.0, 1.0}, c, 0.0, tol), (Cells{{2, 0}, {3, 0}}));
        // dy < 0 -> vertical cell 1.
        EXPECT_EQ(candidate_cells({1.0, -2.0}, c, 0.0, tol), (Cells{{0, 1}, {1, 1}}));
        EXPECT_EQ(candidate_cells({-0.5, -1.0}, c, 0.0, tol), (Cells{{2, 1}, {3, 1}}));
    }
}

TEST(CandidateCells, VerticalLineIncludesBothSides) {
    const BoneCells c{90.0, 90.0};
    EXPECT_EQ(candidate_cells({0.0, 1.0}, c, 0.0, 10.0), (Cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
    EXPECT_EQ(candidate_cells({0.0, -1.0}, c, 0.0, 10.0), (Cells{{0, 1}, {1, 1}, {2, 1}, {3, 1}}));
    // Slightly off vertical, within the tolerance: still both sides.
    EXPECT_EQ(candidate_cells({0.1, -1.0}, c, 0.0, 10.0), (Cells{{0, 1}, {1, 1}, {2, 1}, {3, 1}}));
    // Beyond it (about 26.6 degrees off vertical): one side only.
    EXPECT_EQ(candidate_cells({0.5, -1.0}, c, 0.0, 10.0), (Cells{{0, 1}, {1, 1}}));
}

TEST(CandidateCells, NearlyHorizontalLineIncludesBothVerticalCells) {
    const BoneCells c{90.0, 90.0};
    EXPECT_EQ(candidate_cells({1.0, 0.05}, c, 0.0, 10.0), (Cells{{0, 0}, {0, 1}, {1, 0}, {1, 1}}));
    EXPECT_EQ(candidate_cells({1.0, 0.05}, c, 0.0, 0.0), (Cells{{0, 0}, {1, 0}}));
}

TEST(CandidateCells, PolarCapAddsThePolarCell) {
    const BoneCells c{90.0, 90.0};
    // Straight down, cap 15: the polar cell (4) is the only one the cap gives,
    // and the rest of the half circle still crosses the four θ cells.
    const Cells down = candidate_cells({0.0, -1.0}, c, 15.0, 5.0);
    EXPECT_EQ(down, (Cells{{0, 1}, {1, 1}, {2, 1}, {3, 1}, {4, 1}}));
    // A bone 60 degrees from vertical never comes near a pole within 15 degrees.
    const double rad = 60.0 * kPi / 180.0;
    const Cells tilted = candidate_cells({std::sin(rad), -std::cos(rad)}, c, 15.0, 5.0);
    EXPECT_EQ(tilted, (Cells{{0, 1}, {1, 1}}));
}

TEST(CandidateCells, RejectsDegenerateInput) {
    EXPECT_THROW(candidate_cells({0.0, 0.0}, BoneCells{}, 0.0, 10.0), std::invalid_argument);
    EXPECT_THROW(candidate_cells({NAN, 1.0}, BoneCells{}, 0.0, 10.0), std::invalid_argument);
    EXPECT_THROW(candidate_cells({1.0, 1.0}, BoneCells{}, 0.0, -1.0), std::invalid_argument);
}

// The cell of a 3D direction given in body coordinates (left, up, front),
// through the same angle code the index uses.
std::array<int, 2> cell_of(double left, double up, double front, const BoneCells& c, double cap) {
    BoneFrame frame{};
    frame.root_vector = glm::vec3(0.0f, 0.0f, 1.0f);  // facing +Z with +Y up: left is +X
    frame.bones[0] = glm::vec3(float(left), float(up), float(front));
    const BoneAngles angles = compute_angles(frame, UpAxis::y);
    const double theta = angles.horizontal_deg[0], phi = angles.vertical_deg[0];
    return {horizontal_cell(theta, phi, c.horizontal_deg, cap), vertical_cell(phi, c.vertical_deg)};
}

// Angle in degrees from a to b in the frontal plane, in [0, 180].
double plane_angle(double ax, double ay, double bx, double by) {
    return std::abs(std::atan2(ax * by - ay * bx, ax * bx + ay * by)) * 180.0 / kPi;
}

struct CellCase {
    BoneCells cells;
    double cap;
    double tolerance;
    double drawn_deg;  // direction of the drawn bone, from the figure's left toward up
};

std::string describe(const CellCase& k) {
    return "cells " + std::to_string(k.cells.horizontal_deg) + "x" + std::to_string(k.cells.vertical_deg) +
           " cap " + std::to_string(k.cap) + " tol " + std::to_string(k.tolerance) + " drawn " +
           std::to_string(k.drawn_deg);
}

std::vector<CellCase> cell_cases() {
    std::vector<CellCase> cases;
    std::mt19937 rng(20240611);
    const BoneCells sizes[] = {{90, 90}, {45, 30}, {60, 45}, {50, 70}, {30, 20}, {120, 60},
                               {100, 90}, {36, 18}, {360, 180}, {25, 35}};
    const double caps[] = {0.0, 0.0, 10.0, 25.0};
    const double tolerances[] = {0.0, 2.0, 10.0, 25.0, 45.0};
    std::uniform_real_distribution<double> angle(-180.0, 180.0);
    for (const auto& size : sizes)
        for (double cap : caps)
            for (double tol : tolerances) {
                // Directions on the axes and diagonals hit cell edges exactly.
                for (double d : {90.0, -90.0, 0.0, 180.0, 45.0, -135.0}) cases.push_back({size, cap, tol, d});
                for (int i = 0; i < 3; ++i) cases.push_back({size, cap, tol, angle(rng)});
            }
    return cases;
}

// Every 3D direction whose frontal projection lies within the tolerance of
// the drawn direction must fall in a candidate cell: sampled uniformly on the
// sphere, and densely over the half circles of the drawn direction itself and
// of its two rotations by ±tolerance.
TEST(CandidateCells, CoverEveryDirectionWithinTheTolerance) {
    std::mt19937 rng(7);
    std::normal_distribution<double> gauss;
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (const CellCase& k : cell_cases()) {
        const double dr = k.drawn_deg * kPi / 180.0;
        const Cells got = candidate_cells({std::cos(dr), std::sin(dr)}, k.cells, k.cap, k.tolerance);
        const std::set<std::array<int, 2>> candidates(got.begin(), got.end());
        ASSERT_EQ(candidates.size(), got.size()) << "duplicates for " << describe(k);
        ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));

        auto check = [&](double left, double up, double front) {
            // Bone vectors are stored as float; judge the direction the index sees.
            left = float(left), up = float(up), front = float(front);
            if (left == 0.0 && up == 0.0) return;  // straight at the viewer: no drawn direction
            if (plane_angle(std::cos(dr), std::sin(dr), left, up) > k.tolerance) return;
            const auto cell = cell_of(left, up, front, k.cells, k.cap);
            ASSERT_TRUE(candidates.count(cell))
                << describe(k) << ": direction (" << left << ", " << up << ", " << front
                << ") in cell " << cell[0] << "," << cell[1] << " is missing";
        };
        for (int i = 0; i < 4000; ++i) {
            const double x = gauss(rng), y = gauss(rng), z = gauss(rng);
            check(x, y, z);
        }
        for (double rot : {-k.tolerance, 0.0, k.tolerance}) {
            const double psi = dr + rot * kPi / 180.0;
            for (int i = 1; i < 720; ++i) {
                const double t = (-90.0 + i * 0.25) * kPi / 180.0;
                check(std::cos(t) * std::cos(psi), std::cos(t) * std::sin(psi), std::sin(t));
            }
            for (int i = 0; i < 500; ++i) {
                const double t = unit(rng) * kPi / 2;
                check(std::cos(t) * std::cos(psi), std::cos(t) * std::sin(psi), std::sin(t));
            }
        }
    }
}

// A number in [lo, hi], crowded toward its ends: where a cell that only
// touches the set of directions is met.
double toward_edges_of(std::mt19937& rng, double lo, double hi) {
    const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    switch (rng() % 3) {
        case 0: return lo + (hi - lo) * u;
        case 1: return lo + (hi - lo) * std::pow(u, 6.0);
        default: return hi - (hi - lo) * std::pow(u, 6.0);
    }
}

// No candidate cell is superfluous: each one holds a direction within the
// tolerance widened by one degree (the computation treats cells as closed, so
// a cell that only touches the wedge on an edge, or at a pole, is included).
// Directions are sampled inside each candidate cell, crowded toward its edges.
TEST(CandidateCells, HoldNoCellFarFromTheTolerance) {
    std::mt19937 rng(11);
    const auto toward_edges = [&](double lo, double hi) { return toward_edges_of(rng, lo, hi); };
    for (const CellCase& k : cell_cases()) {
        const double dr = k.drawn_deg * kPi / 180.0;
        const Cells got = candidate_cells({std::cos(dr), std::sin(dr)}, k.cells, k.cap, k.tolerance);
        const int h_count = horizontal_cell_count(k.cells.horizontal_deg);
        const double widened = k.tolerance + 1.0;
        for (const auto& cell : got) {
            const bool polar = cell[0] == h_count;
            const double theta_lo = polar ? 0.0 : cell[0] * k.cells.horizontal_deg;
            const double theta_hi = polar ? 360.0 : std::min(360.0, theta_lo + k.cells.horizontal_deg);
            const double phi_lo = cell[1] * k.cells.vertical_deg;
            const double phi_hi = std::min(180.0, phi_lo + k.cells.vertical_deg);
            bool found = false;
            for (int i = 0; i < 20000 && !found; ++i) {
                const double theta = toward_edges(theta_lo, theta_hi) * kPi / 180.0;
                const double phi = toward_edges(phi_lo, phi_hi) * kPi / 180.0;
                const double left = std::sin(phi) * std::sin(theta), up = std::cos(phi),
                             front = std::sin(phi) * std::cos(theta);
                if (cell_of(left, up, front, k.cells, k.cap) != cell) continue;
                found = plane_angle(std::cos(dr), std::sin(dr), left, up) <= widened;
            }
            EXPECT_TRUE(found) << describe(k) << ": candidate cell " << cell[0] << "," << cell[1]
                               << " holds no direction within " << widened << " degrees";
        }
    }
}

// Seen from the performer's left side (view 90), the viewer's right is the
// performer's back: a bone drawn up and to the right points up and backward,
// into back-left or back-right.
TEST(CandidateCells, SideViewReadsTheViewersRightAsBackward) {
    const BoneCells c{90, 90};
    EXPECT_EQ(candidate_cells({1.0, 1.0}, c, 0.0, 0.0, SketchView{90.0, 0.0}), (Cells{{1, 0}, {2, 0}}));
    EXPECT_EQ(candidate_cells({1.0, 1.0}, c, 0.0, 0.0), (Cells{{0, 0}, {1, 0}}));
    // From behind, left and right swap: up and to the right is the performer's right.
    EXPECT_EQ(candidate_cells({1.0, 1.0}, c, 0.0, 0.0, SketchView{180.0, 0.0}), (Cells{{2, 0}, {3, 0}}));
    EXPECT_EQ(candidate_cells({1.0, 1.0}, c, 0.0, 0.0, SketchView{-90.0, 0.0}),
              candidate_cells({1.0, 1.0}, c, 0.0, 0.0, SketchView{270.0, 0.0}));
    // A view tolerance that reaches past a cell edge takes the cells beyond it.
    EXPECT_EQ(candidate_cells({1.0, 1.0}, c, 0.0, 0.0, SketchView{0.0, 10.0}), (Cells{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
    EXPECT_THROW(candidate_cells({1.0, 1.0}, c, 0.0, 0.0, SketchView{0.0, -1.0}), std::invalid_argument);
}

// Every 3D direction whose projection on some view within the range lies
// within the tolerance of the drawn direction falls in a candidate cell; and
// every candidate cell holds a direction within a degree more of both.
TEST(CandidateCells, SeenFromARangeOfViewsCoverEveryDirectionAndNoFarCell) {
    std::mt19937 rng(17);
    std::normal_distribution<double> gauss;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto cases = cell_cases();
    long checked = 0;
    for (std::size_t n = 0; n < cases.size(); n += 7) {
        const CellCase& k = cases[n];
        const double view = -180.0 + 360.0 * unit(rng);
        const double spread = std::array<double, 3>{0.0, 15.0, 30.0}[n % 3];
        const double dr = k.drawn_deg * kPi / 180.0;
        const Cells got = candidate_cells({std::cos(dr), std::sin(dr)}, k.cells, k.cap, k.tolerance,
                                          SketchView{view, spread});
        const std::set<std::array<int, 2>> candidates(got.begin(), got.end());
        // The smallest angle to the drawn direction over views of [lo, hi], by steps of 0.25°.
        const auto nearest = [&](double left, double up, double front, double lo, double hi) {
            double best = 180.0;
            for (double v = lo; v <= hi + 1e-9; v += 0.25) {
                const double psi = v * kPi / 180.0;
                const double x = std::cos(psi) * left - std::sin(psi) * front;
                if (x == 0.0 && up == 0.0) continue;
                best = std::min(best, plane_angle(std::cos(dr), std::sin(dr), x, up));
            }
            return best;
        };
        for (int i = 0; i < 1500; ++i) {
            const double left = float(gauss(rng)), up = float(gauss(rng)), front = float(gauss(rng));
            if (nearest(left, up, front, view - spread, view + spread) > k.tolerance) continue;
            const auto cell = cell_of(left, up, front, k.cells, k.cap);
            ASSERT_TRUE(candidates.count(cell)) << describe(k) << " view " << view << "±" << spread << ": ("
                                                << left << ", " << up << ", " << front << ") in cell " << cell[0]
                                                << "," << cell[1] << " is missing";
            ++checked;
        }
        const int h_count = horizontal_cell_count(k.cells.horizontal_deg);
        for (const auto& cell : got) {
            const bool polar = cell[0] == h_count;
            const double theta_lo = polar ? 0.0 : cell[0] * k.cells.horizontal_deg;
            const double theta_hi = polar ? 360.0 : std::min(360.0, theta_lo + k.cells.horizontal_deg);
            const double phi_lo = cell[1] * k.cells.vertical_deg;
            const double phi_hi = std::min(180.0, phi_lo + k.cells.vertical_deg);
            const auto toward_edges = [&](double lo, double hi) { return toward_edges_of(rng, lo, hi); };
            bool found = false;
            for (int i = 0; i < 20000 && !found; ++i) {
                const double theta = toward_edges(theta_lo, theta_hi) * kPi / 180.0;
                const double phi = toward_edges(phi_lo, phi_hi) * kPi / 180.0;
                const double left = std::sin(phi) * std::sin(theta), up = std::cos(phi),
                             front = std::sin(phi) * std::cos(theta);
                if (cell_of(left, up, front, k.cells, k.cap) != cell) continue;
                found = nearest(left, up, front, view - spread - 1.0, view + spread + 1.0) <= k.tolerance + 1.0;
            }
            EXPECT_TRUE(found) << describe(k) << " view " << view << "±" << spread << ": candidate cell "
                               << cell[0] << "," << cell[1] << " holds no direction near the drawing";
        }
    }
    EXPECT_GT(checked, 5000);
}

TEST(CandidateKeys, AreTheProductOfBothBonesCells) {
    const Sketch s = parse_sketch_json(kFullFigure);
    IndexConfig config;
    for (int p = 0; p < kPartCount; ++p) {
        const Part part = Part(p);
        const auto bones = part_bones(part);
        const Cells first = candidate_cells(*s.bone(bones[0]), config.cells[p][0], 0.0, 10.0);
        const Cells second = candidate_cells(*s.bone(bones[1]), config.cells[p][1], 0.0, 10.0);
        std::set<PartKey> expected;
        for (const auto& a : first)
            for (const auto& b : second) expected.insert(pack_key({a[0], a[1], b[0], b[1]}));
        const auto keys = candidate_keys(s, part, config, 10.0);
        EXPECT_EQ(std::vector<PartKey>(expected.begin(), expected.end()), keys) << part_name(part);
    }
}

TEST(CandidateKeys, EachPartUsesItsOwnPolarCap) {
    const Sketch s = parse_sketch_json(kFullFigure);
    const IndexConfig config = apply_index_config_json(
        IndexConfig{}, R"({"polar_cap_deg": 10, "torso": {"polar_cap_deg": 25}, "left_leg": {"polar_cap_deg": 0},
                           "right_arm": {"horizontal_deg": 45, "vertical_deg": 30}})");
    // The caps written out by hand, not read back through the config.
    const double caps[kPartCount] = {10.0, 10.0, 10.0, 0.0, 25.0};
    for (double tol : {0.0, 10.0, 30.0}) {
        for (int p = 0; p < kPartCount; ++p) {
            const Part part = Part(p);
            const auto bones = part_bones(part);
            const Cells first = candidate_cells(*s.bone(bones[0]), config.cells[p][0], caps[p], tol);
            const Cells second = candidate_cells(*s.bone(bones[1]), config.cells[p][1], caps[p], tol);
            std::set<PartKey> expected;
            for (const auto& a : first)
                for (const auto& b : second) expected.insert(pack_key({a[0], a[1], b[0], b[1]}));
            EXPECT_EQ(std::vector<PartKey>(expected.begin(), expected.end()), candidate_keys(s, part, config, tol))
                << part_name(part) << " tol " << tol;
        }
    }
}

TEST(CandidateKeys, HandWorkedTorsoCapWithUncappedArms) {
    // Torso and head drawn straight up, right arm straight down; only the
    // torso has a cap (15°).
    const Sketch s = parse_sketch_json(R"({"pelvis": [0, 0], "neck": [0, 5], "head": [0, 7],
        "right_shoulder": [-1, 5], "right_elbow": [-1, 2], "right_wrist": [-1, -1]})");
    const IndexConfig config = apply_index_config_json(IndexConfig{}, R"({"torso": {"polar_cap_deg": 15}})");
    // Each torso bone: the four θ cells up and the polar cell 4, so 5 x 5.
    std::vector<PartKey> torso;
    for (int h1 = 0; h1 <= 4; ++h1)
        for (int h2 = 0; h2 <= 4; ++h2) torso.push_back(pack_key({h1, 0, h2, 0}));
    std::sort(torso.begin(), torso.end());
    EXPECT_EQ(candidate_keys(s, Part::torso, config, 5.0), torso);
    // Each arm bone: the four θ cells down, and no polar cell: 4 x 4.
    std::vector<PartKey> arm;
    for (int h1 = 0; h1 < 4; ++h1)
        for (int h2 = 0; h2 < 4; ++h2) arm.push_back(pack_key({h1, 1, h2, 1}));
    std::sort(arm.begin(), arm.end());
    EXPECT_EQ(candidate_keys(s, Part::right_arm, config, 5.0), arm);
    // The same arm under an arm cap gains the polar cell.
    const IndexConfig arm_cap = apply_index_config_json(IndexConfig{}, R"({"right_arm": {"polar_cap_deg": 15}})");
    EXPECT_EQ(candidate_keys(s, Part::right_arm, arm_cap, 5.0).size(), 25u);
    EXPECT_EQ(candidate_keys(s, Part::torso, arm_cap, 5.0).size(), 16u);
}

// A direction (left, up, front) whose frontal projection lies within tol of
// the drawn angle: on the half circles of the drawn direction and of its
// turns by ±tol, or anywhere inside the wedge.
glm::dvec3 direction_within(double drawn_deg, double tol, std::mt19937& rng) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int kind = rng() % 4;
    const double turn = kind == 0 ? -tol : kind == 1 ? tol : kind == 2 ? 0.0 : (2.0 * unit(rng) - 1.0) * tol;
    const double psi = (drawn_deg + turn) * kPi / 180.0;
    // Half the time crowded toward the middle of the half circle, the drawn
    // direction itself: for a bone drawn straight up or down, that is the
    // pole and its cap's edge.
    double t = (unit(rng) - 0.5) * kPi;
    if (rng() % 2) t *= std::pow(unit(rng), 3.0);
    return {std::cos(t) * std::cos(psi), std::cos(t) * std::sin(psi), std::sin(t)};
}

// The brute-force check of CandidateCells.CoverEveryDirectionWithinTheTolerance,
// for whole parts under per-part caps: every pose whose two bones project
// within the tolerance of the drawn ones gets, through the index's own
// part_key (the part's cap), a key among the part's candidate keys.
TEST(CandidateKeys, CoverEveryPoseWithinTheToleranceUnderPerPartCaps) {
    const std::vector<IndexConfig> configs = {
        apply_index_config_json(IndexConfig{}, R"({"torso": {"polar_cap_deg": 15}})"),
        apply_index_config_json(IndexConfig{}, R"({"polar_cap_deg": 10, "torso": {"polar_cap_deg": 25},
                                                   "left_leg": {"polar_cap_deg": 0}})"),
        apply_index_config_json(IndexConfig{}, R"({"all": {"horizontal_deg": 45, "vertical_deg": 30},
            "right_arm": {"polar_cap_deg": 20}, "right_leg": {"polar_cap_deg": 8},
            "torso": {"horizontal_deg": [60, 36], "vertical_deg": [20, 45], "polar_cap_deg": 12}})"),
    };
    std::mt19937 rng(20240612);
    std::uniform_real_distribution<double> angle(-180.0, 180.0);
    for (std::size_t c = 0; c < configs.size(); ++c) {
        const IndexConfig& config = configs[c];
        // Not 0: float rounding puts every sample of a zero-width wedge just outside it
        // (EachPartUsesItsOwnPolarCap checks zero tolerance by hand).
        for (double tol : {1.0, 5.0, 20.0}) {
            long used = 0;
            for (int figure = 0; figure < 6; ++figure) {
                for (int p = 0; p < kPartCount; ++p) {
                    const Part part = Part(p);
                    const auto bones = part_bones(part);
                    // Straight up and down first (into the caps), then anywhere.
                    double drawn[2];
                    for (double& d : drawn) d = figure < 2 ? (figure == 0 ? 90.0 : -90.0) : angle(rng);
                    Sketch sketch;
                    const glm::dvec2 origin(0.0, 0.0);
                    const glm::dvec2 first(std::cos(drawn[0] * kPi / 180), std::sin(drawn[0] * kPi / 180));
                    const glm::dvec2 second(std::cos(drawn[1] * kPi / 180), std::sin(drawn[1] * kPi / 180));
                    sketch.joints[int(bone_from(bones[0]))] = origin;
                    sketch.joints[int(bone_to(bones[0]))] = first;
                    sketch.joints[int(bone_to(bones[1]))] = first + second;
                    const auto keys = candidate_keys(sketch, part, config, tol);
                    const std::set<PartKey> candidates(keys.begin(), keys.end());
                    ASSERT_FALSE(candidates.empty());

                    BoneFrame frame{};
                    frame.root_vector = glm::vec3(0.0f, 0.0f, 1.0f);
                    frame.bones.fill(glm::vec3(1.0f, 0.0f, 0.0f));
                    for (int i = 0; i < 3000; ++i) {
                        glm::dvec3 d[2] = {direction_within(drawn[0], tol, rng), direction_within(drawn[1], tol, rng)};
                        bool usable = true;
                        for (int b = 0; b < 2; ++b) {
                            const glm::vec3 v(float(d[b].x), float(d[b].y), float(d[b].z));
                            // Straight at the viewer has no drawn direction; float
                            // rounding may also move a direction on the wedge's edge.
                            if ((v.x == 0.0f && v.y == 0.0f) || plane_angle(std::cos(drawn[b] * kPi / 180),
                                                                          std::sin(drawn[b] * kPi / 180), v.x, v.y) > tol)
                                usable = false;
                            frame.bones[int(bones[b])] = v;
                        }
                        if (!usable) continue;
                        ++used;
                        const PartKey key = part_key(part, compute_angles(frame, UpAxis::y), config);
                        ASSERT_TRUE(candidates.count(key))
                            << "config " << c << " tol " << tol << " " << part_name(part) << " drawn " << drawn[0]
                            << ", " << drawn[1] << ": key " << key_text(key) << " of directions (" << d[0].x << ", "
                            << d[0].y << ", " << d[0].z << ") and (" << d[1].x << ", " << d[1].y << ", " << d[1].z
                            << ") is missing";
                    }
                }
            }
            EXPECT_GT(used, 1000) << "config " << c << " tol " << tol << ": too few samples inside the wedge";
        }
    }
}

TEST(CandidateKeys, HandWorkedRightArm) {
    // Right arm hanging down and out to the figure's right (viewer's left):
    // both bones have dx < 0, dy < 0 -> cells (2,1) or (3,1) each: 4 keys.
    const Sketch s = parse_sketch_json(
        R"({"right_shoulder": [0, 0], "right_elbow": [-1, -2], "right_wrist": [-2, -4]})");
    const auto keys = candidate_keys(s, Part::right_arm, IndexConfig{}, 10.0);
    const std::vector<PartKey> expected = {pack_key({2, 1, 2, 1}), pack_key({2, 1, 3, 1}),
                                           pack_key({3, 1, 2, 1}), pack_key({3, 1, 3, 1})};
    EXPECT_EQ(keys, expected);
    EXPECT_TRUE(candidate_keys(s, Part::left_arm, IndexConfig{}, 10.0).empty());
}

TEST(CandidateKeys, TorsoUsesPelvisNeckAndNeckHead) {
    // Upright torso, head tilted to the figure's left by 45 degrees.
    const Sketch s = parse_sketch_json(R"({"pelvis": [0, 0], "neck": [0, 5], "head": [1, 6]})");
    IndexConfig config;
    const auto keys = candidate_keys(s, Part::torso, config, 10.0);
    // Torso: vertical, so all four θ cells, up; head: left and up, cells 0 or 1.
    std::vector<PartKey> expected;
    for (int h1 = 0; h1 < 4; ++h1)
        for (int h2 = 0; h2 < 2; ++h2) expected.push_back(pack_key({h1, 0, h2, 0}));
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(keys, expected);
}

}  // namespace
}  // namespace posesketch
