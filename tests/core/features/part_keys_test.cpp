// Quantized part keys (METHOD §3): cell arithmetic, packing, and the keys of
// hand-built poses whose cells were worked out by hand, for performers facing
// many directions in Y-up and Z-up worlds.
#include "features/part_keys.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "features/body_frame.h"
#include "features/index_config.h"
#include "rig/rig_mapping.h"

namespace posesketch {
namespace {

// ---- cell arithmetic --------------------------------------------------------

TEST(CellCounts, AreTheCeilingOfTheCircleOverTheCellSize) {
    EXPECT_EQ(horizontal_cell_count(90), 4);
    EXPECT_EQ(vertical_cell_count(90), 2);
    EXPECT_EQ(horizontal_cell_count(30), 12);
    EXPECT_EQ(vertical_cell_count(30), 6);
    EXPECT_EQ(horizontal_cell_count(45), 8);
    EXPECT_EQ(vertical_cell_count(45), 4);
    EXPECT_EQ(horizontal_cell_count(60), 6);
    EXPECT_EQ(vertical_cell_count(60), 3);
    // 70 does not divide: five 70° cells and a sixth of 10° (horizontal), two
    // and a third of 40° (vertical).
    EXPECT_EQ(horizontal_cell_count(70), 6);
    EXPECT_EQ(vertical_cell_count(70), 3);
    EXPECT_EQ(horizontal_cell_count(1), 360);
    EXPECT_EQ(vertical_cell_count(1), 180);
    EXPECT_EQ(horizontal_cell_count(360), 1);
    EXPECT_EQ(vertical_cell_count(180), 1);
    // 360/7 is not exact in binary, but still makes seven cells.
    EXPECT_EQ(horizontal_cell_count(360.0 / 7.0), 7);
    EXPECT_EQ(vertical_cell_count(180.0 / 7.0), 7);
}

// One horizontal_cell call and the cell it must give.
struct HorizontalCase {
    double theta_deg, phi_deg, cell_deg, polar_cap_deg;
    int cell;
};

void expect_horizontal_cells(const std::vector<HorizontalCase>& cases) {
    for (const auto& c : cases)
        EXPECT_EQ(horizontal_cell(c.theta_deg, c.phi_deg, c.cell_deg, c.polar_cap_deg), c.cell)
            << "theta " << c.theta_deg << ", phi " << c.phi_deg << ", cells of " << c.cell_deg << ", cap "
            << c.polar_cap_deg;
}

TEST(HorizontalCell, NinetyDegreeCellsAreFrontLeftBackLeftBackRightFrontRight) {
    expect_horizontal_cells({
        {0.0, 90.0, 90, 0, 0},
        {45.0, 90.0, 90, 0, 0},
        {89.999, 90.0, 90, 0, 0},
        {90.0, 90.0, 90, 0, 1},  // a boundary belongs to the cell above it
        {135.0, 90.0, 90, 0, 1},
        {225.0, 90.0, 90, 0, 2},
        {270.0, 90.0, 90, 0, 3},
        {359.999, 90.0, 90, 0, 3},
    });
}

TEST(HorizontalCell, FloatingEdges) {
    // θ that rounded up to 360 is a direction just short of it: the last cell.
    EXPECT_EQ(horizontal_cell(360.0, 90.0, 90, 0), 3);
    EXPECT_EQ(horizontal_cell(std::nextafter(360.0, 0.0), 90.0, 90, 0), 3);
    EXPECT_EQ(horizontal_cell(360.0, 90.0, 70, 0), 5);
    EXPECT_EQ(horizontal_cell(-0.0, 90.0, 90, 0), 0);
    // A hair below zero is a hair below 360.
    EXPECT_EQ(horizontal_cell(-1e-12, 90.0, 90, 0), 3);
    // NaN never comes out of compute_angles; if it did, it must not be
    // undefined behaviour, and it goes to cell 0.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(horizontal_cell(nan, 90.0, 90, 0), 0);
    EXPECT_EQ(vertical_cell(nan, 90), 0);
}

TEST(HorizontalCell, OtherSizes) {
    expect_horizontal_cells({
        {29.9, 90, 30, 0, 0},
        {30.0, 90, 30, 0, 1},
        {315.0, 90, 30, 0, 10},
        {359.0, 90, 30, 0, 11},
        {44.9, 90, 45, 0, 0},
        {272.86, 90, 45, 0, 6},
        {359.0, 90, 45, 0, 7},
        {119.0, 90, 60, 0, 1},
        {300.0, 90, 60, 0, 5},
        // 70°: cells [0,70) ... [280,350), and the narrow last one [350,360).
        {69.9, 90, 70, 0, 0},
        {280.0, 90, 70, 0, 4},
        {349.9, 90, 70, 0, 4},
        {350.0, 90, 70, 0, 5},
        {359.9, 90, 70, 0, 5},
        // One cell for the whole circle.
        {359.9, 90, 360, 0, 0},
    });
}

TEST(VerticalCell, UpDownAndTheLastCellHoldsStraightDown) {
    struct Case {
        double phi_deg, cell_deg;
        int cell;
    };
    const Case cases[] = {
        {0.0, 90, 0},    {89.999, 90, 0}, {90.0, 90, 1},  {180.0, 90, 1}, {180.0, 60, 2},
        {119.99, 60, 1}, {120.0, 60, 2},  {180.0, 45, 3}, {92.86, 30, 3}, {180.0, 30, 5},
        // 70°: [0,70), [70,140), [140,180].
        {139.9, 70, 1},  {140.0, 70, 2},  {180.0, 70, 2}, {180.0, 180, 0},
    };
    for (const auto& c : cases)
        EXPECT_EQ(vertical_cell(c.phi_deg, c.cell_deg), c.cell) << "phi " << c.phi_deg << ", cells of " << c.cell_deg;
}

TEST(PolarCap, NearVerticalBonesGetTheExtraHorizontalCell) {
    expect_horizontal_cells({
        // Off (0): the pole is split by θ like anything else.
        {200.0, 0.0, 90, 0, 2},
        {200.0, 180.0, 90, 0, 2},
        // On: within the cap of either pole, θ is ignored and the cell is the count.
        {200.0, 9.99, 90, 10, 4},
        {10.0, 9.99, 90, 10, 4},
        {200.0, 170.01, 90, 10, 4},
        {200.0, 180.0, 90, 10, 4},
        {200.0, 0.0, 70, 10, 6},
        {200.0, 0.0, 30, 10, 12},
        // The cap's edge itself is outside it.
        {200.0, 10.0, 90, 10, 2},
        {200.0, 170.0, 90, 10, 2},
        {200.0, 90.0, 90, 10, 2},
        // The polar cell fits the 9 bits even at 1° cells.
        {200.0, 1.0, 1, 10, 360},
    });
}

// ---- packing ----------------------------------------------------------------

TEST(KeyPacking, FourNineBitCellsThetaOneHighest) {
    PartKey key = pack_key({2, 1, 0, 1});
    EXPECT_EQ(key, 2 * 134217728LL + 1 * 262144LL + 0 * 512LL + 1);  // 2^27, 2^18, 2^9
    EXPECT_EQ(key, 268697601LL);
    EXPECT_EQ(key_text(key), "2,1,0,1");
    // What the SQL views do.
    EXPECT_EQ(key >> 27, 2);
    EXPECT_EQ((key >> 18) & 511, 1);
    EXPECT_EQ((key >> 9) & 511, 0);
    EXPECT_EQ(key & 511, 1);
    EXPECT_EQ(pack_key({0, 0, 0, 0}), 0);
    EXPECT_EQ(key_text(pack_key({511, 0, 360, 179})), "511,0,360,179");
}

TEST(KeyPacking, UnpackInvertsPack) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> cell(0, 511);
    for (int i = 0; i < 10000; ++i) {
        KeyCells cells{cell(rng), cell(rng), cell(rng), cell(rng)};
        PartKey key = pack_key(cells);
        ASSERT_EQ(unpack_key(key), cells);
        ASSERT_GE(key, 0);
        ASSERT_LT(key, 1LL << 36);
    }
}

TEST(KeyPacking, RejectsCellsThatDoNotFitNineBits) {
    EXPECT_THROW(pack_key({512, 0, 0, 0}), std::invalid_argument);
    EXPECT_THROW(pack_key({0, 0, 0, -1}), std::invalid_argument);
}

// ---- hand-built poses -------------------------------------------------------

// A direction in the performer's own terms.
struct Local {
    double forward, left, up;
};

// The ten bones of a pose, METHOD §1 order.
using Pose = std::array<Local, kBoneCount>;

// Poses: every bone is tilted a little off the axes so that no angle sits on a
// cell boundary (a T-pose arm is exactly θ = 270, φ = 90, both boundaries);
// the comments give the cells the tilt puts it in, with 90° cells.
// Horizontal: 0 front-left, 1 back-left, 2 back-right, 3 front-right.
// Vertical: 0 up, 1 down.

// Arms hang, upper arms a little behind the body, forearms a little in front;
// legs straight down; torso and head upright.
Pose standing() {
    return {{
        {-0.1, -0.15, -1},  // right upper arm: back-right, down -> 2,1
        {0.2, -0.05, -1},   // right forearm: front-right, down -> 3,1
        {-0.1, 0.15, -1},   // left upper arm: back-left, down -> 1,1
        {0.2, 0.05, -1},    // left forearm: front-left, down -> 0,1
        {0.05, -0.05, -1},  // right thigh: front-right, down -> 3,1
        {-0.05, -0.02, -1}, // right shin: back-right, down -> 2,1
        {0.05, 0.05, -1},   // left thigh: front-left, down -> 0,1
        {-0.05, 0.02, -1},  // left shin: back-left, down -> 1,1
        {0.05, 0.01, 1},    // torso: front-left, up -> 0,0
        {0.1, -0.01, 1},    // head: front-right, up -> 3,0
    }};
}
const std::array<KeyCells, kPartCount> kStandingKeys = {{
    {2, 1, 3, 1}, {1, 1, 0, 1}, {3, 1, 2, 1}, {0, 1, 1, 1}, {0, 0, 3, 0},
}};

// Arms out to the sides, a little forward and a little below horizontal.
Pose t_pose() {
    Pose p = standing();
    p[0] = p[1] = {0.05, -1, -0.05};  // right arm: θ ≈ 272.9 -> 3, φ ≈ 92.9 -> 1
    p[2] = p[3] = {0.05, 1, -0.05};   // left arm: θ ≈ 87.1 -> 0, φ ≈ 92.9 -> 1
    return p;
}
const std::array<KeyCells, kPartCount> kTPoseKeys = {{
    {3, 1, 3, 1}, {0, 1, 0, 1}, {3, 1, 2, 1}, {0, 1, 1, 1}, {0, 0, 3, 0},
}};

// Arms straight up, a little forward and outward.
Pose arms_up() {
    Pose p = standing();
    p[0] = p[1] = {0.05, -0.1, 1};  // right arm: front-right, up (φ ≈ 6.4) -> 3,0
    p[2] = p[3] = {0.05, 0.1, 1};   // left arm: front-left, up -> 0,0
    return p;
}
const std::array<KeyCells, kPartCount> kArmsUpKeys = {{
    {3, 0, 3, 0}, {0, 0, 0, 0}, {3, 1, 2, 1}, {0, 1, 1, 1}, {0, 0, 3, 0},
}};

// Arms straight ahead: upper arms a little outward and down, forearms a
// little inward (across the midline) and up.
Pose arms_forward() {
    Pose p = standing();
    p[0] = {1, -0.05, -0.05};  // right upper arm: θ ≈ 357 -> 3, φ ≈ 93 -> 1
    p[1] = {1, 0.05, 0.05};    // right forearm: θ ≈ 3 -> 0, φ ≈ 87 -> 0
    p[2] = {1, 0.05, -0.05};   // left upper arm: θ ≈ 3 -> 0, down -> 1
    p[3] = {1, -0.05, 0.05};   // left forearm: θ ≈ 357 -> 3, up -> 0
    return p;
}
const std::array<KeyCells, kPartCount> kArmsForwardKeys = {{
    {3, 1, 0, 0}, {0, 1, 3, 0}, {3, 1, 2, 1}, {0, 1, 1, 1}, {0, 0, 3, 0},
}};

// Arms swung back behind the body, somewhat down.
Pose arms_back() {
    Pose p = standing();
    p[0] = p[1] = {-1, -0.2, -0.3};  // right arm: back-right, down -> 2,1
    p[2] = p[3] = {-1, 0.2, -0.3};   // left arm: back-left, down -> 1,1
    return p;
}
const std::array<KeyCells, kPartCount> kArmsBackKeys = {{
    {2, 1, 2, 1}, {1, 1, 1, 1}, {3, 1, 2, 1}, {0, 1, 1, 1}, {0, 0, 3, 0},
}};

// Sitting: thighs forward and (just below) horizontal, shins down and a
// little forward.
Pose sitting() {
    Pose p = standing();
    p[4] = {1, -0.1, -0.05};   // right thigh: θ ≈ 354 -> 3, φ ≈ 93 -> 1
    p[5] = {0.1, -0.05, -1};   // right shin: front-right, down -> 3,1
    p[6] = {1, 0.1, -0.05};    // left thigh: θ ≈ 6 -> 0, φ ≈ 93 -> 1
    p[7] = {0.1, 0.05, -1};    // left shin: front-left, down -> 0,1
    return p;
}
const std::array<KeyCells, kPartCount> kSittingKeys = {{
    {2, 1, 3, 1}, {1, 1, 0, 1}, {3, 1, 3, 1}, {0, 1, 0, 1}, {0, 0, 3, 0},
}};

// A kick to the right side: the right leg raised out to the performer's
// right above horizontal, the torso leaning away to the left.
Pose side_kick() {
    Pose p = standing();
    p[4] = {0.1, -1, 0.5};   // right thigh: θ ≈ 275.7 -> 3, φ ≈ 63.5 -> 0
    p[5] = {0.1, -1, 0.3};   // right shin: θ ≈ 275.7 -> 3, φ ≈ 73.3 -> 0
    p[8] = {0.05, 0.4, 1};   // torso: front-left, up -> 0,0
    p[9] = {0.05, 0.3, 1};   // head: front-left, up -> 0,0
    return p;
}
const std::array<KeyCells, kPartCount> kSideKickKeys = {{
    {2, 1, 3, 1}, {1, 1, 0, 1}, {3, 0, 3, 0}, {0, 1, 1, 1}, {0, 0, 0, 0},
}};

struct NamedPose {
    const char* name;
    Pose pose;
    std::array<KeyCells, kPartCount> keys;
};

std::vector<NamedPose> all_poses() {
    return {
        {"standing", standing(), kStandingKeys},      {"t_pose", t_pose(), kTPoseKeys},
        {"arms_up", arms_up(), kArmsUpKeys},          {"arms_forward", arms_forward(), kArmsForwardKeys},
        {"arms_back", arms_back(), kArmsBackKeys},    {"sitting", sitting(), kSittingKeys},
        {"side_kick", side_kick(), kSideKickKeys},
    };
}

// Where a performer stands: which world axis is up, which ground direction they face.
struct Facing {
    const char* name;
    UpAxis up;
    glm::dvec3 front;
};

glm::dvec3 ground_direction(UpAxis up, double degrees) {
    double a = degrees * 3.14159265358979323846 / 180.0;
    // Y-up: 0° faces +Z and 90° faces +X. Z-up: 0° faces -Y (the convention's
    // rest facing) and 90° faces +X.
    return up == UpAxis::y ? glm::dvec3(std::sin(a), 0, std::cos(a)) : glm::dvec3(std::sin(a), -std::cos(a), 0);
}

std::vector<Facing> all_facings() {
    return {
        {"Y-up facing +Z", UpAxis::y, {0, 0, 1}},
        {"Y-up facing +X", UpAxis::y, {1, 0, 0}},
        {"Y-up facing -Z", UpAxis::y, {0, 0, -1}},
        {"Y-up facing -X", UpAxis::y, {-1, 0, 0}},
        {"Y-up turned 37 deg", UpAxis::y, ground_direction(UpAxis::y, 37)},
        {"Y-up turned 200.5 deg", UpAxis::y, ground_direction(UpAxis::y, 200.5)},
        {"Y-up turned -123 deg", UpAxis::y, ground_direction(UpAxis::y, -123)},
        {"Z-up facing -Y", UpAxis::z, {0, -1, 0}},
        {"Z-up facing +X", UpAxis::z, {1, 0, 0}},
        {"Z-up facing +Y", UpAxis::z, {0, 1, 0}},
        {"Z-up facing -X", UpAxis::z, {-1, 0, 0}},
        {"Z-up turned 37 deg", UpAxis::z, ground_direction(UpAxis::z, 37)},
        {"Z-up turned 291 deg", UpAxis::z, ground_direction(UpAxis::z, 291)},
    };
}

glm::dvec3 to_world(const Local& d, const Facing& f) {
    glm::dvec3 up = up_vector(f.up);
    glm::dvec3 left = glm::cross(up, f.front);  // facing +Z with +Y up, left is +X
    return d.forward * f.front + d.left * left + d.up * up;
}

BoneFrame bone_frame(const Pose& pose, const Facing& f) {
    BoneFrame frame;
    for (int b = 0; b < kBoneCount; ++b) frame.bones[b] = glm::vec3(to_world(pose[b], f));
    frame.root_vector = glm::vec3(f.front);
    return frame;
}

std::array<KeyCells, kPartCount> cells_of(const std::array<PartKey, kPartCount>& keys) {
    std::array<KeyCells, kPartCount> cells;
    for (int p = 0; p < kPartCount; ++p) cells[p] = unpack_key(keys[p]);
    return cells;
}

// The cells of every part of a pose seen from one facing.
std::array<KeyCells, kPartCount> pose_cells(const Pose& pose, const Facing& facing, const IndexConfig& config) {
    return cells_of(frame_keys(compute_angles(bone_frame(pose, facing), facing.up), config));
}

std::string text_of(const KeyCells& c) {
    return std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]) + "," + std::to_string(c[3]);
}

TEST(HandBuiltPoses, LeftAndRightAreThePerformersOwnWhicheverWayTheyFace) {
    // The sanity check behind every expected key: facing +Z with +Y up the
    // performer's left is +X; facing -Y with +Z up it is +X too.
    EXPECT_EQ(glm::cross(up_vector(UpAxis::y), glm::dvec3(0, 0, 1)), glm::dvec3(1, 0, 0));
    EXPECT_EQ(glm::cross(up_vector(UpAxis::z), glm::dvec3(0, -1, 0)), glm::dvec3(1, 0, 0));
}

TEST(HandBuiltPoses, KeysAreTheHandWorkedCellsAndDoNotChangeWhenThePerformerTurns) {
    IndexConfig config;
    for (const auto& facing : all_facings()) {
        for (const auto& pose : all_poses()) {
            auto keys = pose_cells(pose.pose, facing, config);
            for (int p = 0; p < kPartCount; ++p)
                EXPECT_EQ(text_of(keys[p]), text_of(pose.keys[p]))
                    << pose.name << ", " << facing.name << ", part " << part_name(static_cast<Part>(p));
        }
    }
}

TEST(HandBuiltPoses, KeysFromJointPositionsAndTheHipLineAgree) {
    // The same poses built as joint positions: the front then comes from the
    // hips (METHOD §2), not from a given root vector.
    IndexConfig config;
    for (const auto& facing : all_facings()) {
        for (const auto& pose : all_poses()) {
            const auto& b = pose.pose;
            std::vector<glm::dvec3> world(kRoleCount);
            auto at = [&](Role r) -> glm::dvec3& { return world[static_cast<int>(r)]; };
            auto bone = [&](Bone x) { return to_world(b[static_cast<int>(x)], facing); };
            at(Role::pelvis) = glm::dvec3(3, 1, -2) + to_world({0, 0, 0.9}, facing);
            at(Role::right_hip) = at(Role::pelvis) + to_world({0, -0.1, -0.05}, facing);
            at(Role::left_hip) = at(Role::pelvis) + to_world({0, 0.1, -0.05}, facing);
            at(Role::right_knee) = at(Role::right_hip) + bone(Bone::right_thigh);
            at(Role::right_ankle) = at(Role::right_knee) + bone(Bone::right_shin);
            at(Role::left_knee) = at(Role::left_hip) + bone(Bone::left_thigh);
            at(Role::left_ankle) = at(Role::left_knee) + bone(Bone::left_shin);
            at(Role::neck) = at(Role::pelvis) + bone(Bone::torso);
            at(Role::head) = at(Role::neck) + bone(Bone::head);
            at(Role::right_shoulder) = at(Role::neck) + to_world({0, -0.2, -0.05}, facing);
            at(Role::left_shoulder) = at(Role::neck) + to_world({0, 0.2, -0.05}, facing);
            at(Role::right_elbow) = at(Role::right_shoulder) + bone(Bone::right_upper_arm);
            at(Role::right_wrist) = at(Role::right_elbow) + bone(Bone::right_forearm);
            at(Role::left_elbow) = at(Role::left_shoulder) + bone(Bone::left_upper_arm);
            at(Role::left_wrist) = at(Role::left_elbow) + bone(Bone::left_forearm);
            RigMapping mapping;
            for (int r = 0; r < kRoleCount; ++r) mapping.joint[r] = r;

            BoneFrame frame = extract_bone_frame(mapping, world, facing.up, nullptr);
            auto keys = cells_of(frame_keys(compute_angles(frame, facing.up), config));
            for (int p = 0; p < kPartCount; ++p)
                EXPECT_EQ(text_of(keys[p]), text_of(pose.keys[p]))
                    << pose.name << ", " << facing.name << ", part " << part_name(static_cast<Part>(p));
        }
    }
}

// Finer cells, worked by hand from the angles written next to each pose.
TEST(HandBuiltPoses, FinerCellsTellApartWhatNinetyDegreeCellsDoNot) {
    IndexConfig fine = apply_index_config_json(IndexConfig{}, R"({"all": {"horizontal_deg": 45, "vertical_deg": 30}})");
    for (const auto& facing : all_facings()) {
        auto keys = [&](const Pose& p) { return pose_cells(p, facing, fine); };
        // Standing and sitting right legs share a key at 90°; at 30° vertical
        // cells the sitting thigh (φ ≈ 92.9) is cell 3 and the standing one
        // (φ ≈ 176) cell 5. Horizontal at 45°: θ ≈ 354.3 is cell 7, the
        // standing thigh's θ = 315 exactly is a boundary, so take its shin:
        // {0.1, -0.05, -1} θ ≈ 333.4 -> 7, φ ≈ 173.6 -> 5.
        auto sit = keys(sitting());
        auto stand = keys(standing());
        EXPECT_EQ(sit[2][0], 7) << facing.name;
        EXPECT_EQ(sit[2][1], 3) << facing.name;
        EXPECT_EQ(text_of({sit[2][2], sit[2][3], 0, 0}), "7,5,0,0") << facing.name;
        EXPECT_EQ(stand[2][1], 5) << facing.name;
        // T-pose right arm {0.05, -1, -0.05}: θ ≈ 272.86 -> 6, φ ≈ 92.86 -> 3.
        EXPECT_EQ(text_of(keys(t_pose())[0]), "6,3,6,3") << facing.name;
        // Side kick right thigh {0.1, -1, 0.5}: θ ≈ 275.7 -> 6, φ ≈ 63.5 -> 2;
        // shin {0.1, -1, 0.3}: θ ≈ 275.7 -> 6, φ ≈ 73.3 -> 2.
        EXPECT_EQ(text_of(keys(side_kick())[2]), "6,2,6,2") << facing.name;
    }
}

TEST(HandBuiltPoses, SeventyDegreeCellsLeaveANarrowLastCell) {
    IndexConfig seventy = apply_index_config_json(IndexConfig{}, R"({"all": {"horizontal_deg": 70, "vertical_deg": 70}})");
    for (const auto& facing : all_facings()) {
        auto keys = pose_cells(arms_forward(), facing, seventy);
        // Right upper arm {1, -0.05, -0.05}: θ ≈ 357.1 falls in the narrow
        // [350, 360) cell 5; φ ≈ 92.9 -> 1. Forearm {1, 0.05, 0.05}: θ ≈ 2.9 -> 0,
        // φ ≈ 87.1 -> 1.
        EXPECT_EQ(text_of(keys[0]), "5,1,0,1") << facing.name;
        // Standing legs: right shin {-0.05, -0.02, -1}: θ ≈ 201.8 -> 2, φ ≈ 176.9 -> 2.
        EXPECT_EQ(keys[2][2], 2) << facing.name;
        EXPECT_EQ(keys[2][3], 2) << facing.name;
    }
}

TEST(HandBuiltPoses, PolarCapMergesNearVerticalBonesWhateverTheirSmallLean) {
    IndexConfig capped = apply_index_config_json(IndexConfig{}, R"({"polar_cap_deg": 10})");
    IndexConfig narrow_cap = apply_index_config_json(IndexConfig{}, R"({"polar_cap_deg": 3})");
    for (const auto& facing : all_facings()) {
        auto keys = [&](const Pose& p, const IndexConfig& c) { return pose_cells(p, facing, c); };
        // Arms up, φ ≈ 6.4: inside a 10° cap -> polar cell 4; outside a 3° one.
        EXPECT_EQ(text_of(keys(arms_up(), capped)[0]), "4,0,4,0") << facing.name;
        EXPECT_EQ(text_of(keys(arms_up(), narrow_cap)[0]), "3,0,3,0") << facing.name;
        // Standing legs, thigh φ ≈ 176, shin φ ≈ 176.9: all polar with a 10° cap,
        // so the left and right legs, which lean differently, get one key.
        auto stand = keys(standing(), capped);
        EXPECT_EQ(text_of(stand[2]), "4,1,4,1") << facing.name;
        EXPECT_EQ(text_of(stand[3]), "4,1,4,1") << facing.name;
        // Torso {0.05, 0.01, 1} φ ≈ 2.9 and head {0.1, -0.01, 1} φ ≈ 5.7: polar.
        EXPECT_EQ(text_of(stand[4]), "4,0,4,0") << facing.name;
        EXPECT_EQ(text_of(keys(standing(), narrow_cap)[4]), "4,0,3,0") << facing.name;
        // Horizontal bones keep their cells.
        EXPECT_EQ(text_of(keys(t_pose(), capped)[0]), "3,1,3,1") << facing.name;
    }
}

TEST(HandBuiltPoses, APartsOwnCapPutsOnlyThatPartsNearVerticalBonesInThePolarCell) {
    IndexConfig torso_only = apply_index_config_json(IndexConfig{}, R"({"torso": {"polar_cap_deg": 10}})");
    IndexConfig all_but_torso =
        apply_index_config_json(IndexConfig{}, R"({"polar_cap_deg": 10, "torso": {"polar_cap_deg": 3}})");
    IndexConfig right_leg_only = apply_index_config_json(IndexConfig{}, R"({"right_leg": {"polar_cap_deg": 10}})");
    for (const auto& facing : all_facings()) {
        auto keys = [&](const Pose& p, const IndexConfig& c) { return pose_cells(p, facing, c); };
        // Standing, torso cap only: torso φ ≈ 2.9 and head φ ≈ 5.7 are polar;
        // the legs (φ ≈ 176-177) keep their θ cells, as without any cap.
        auto stand = keys(standing(), torso_only);
        EXPECT_EQ(text_of(stand[4]), "4,0,4,0") << facing.name;
        EXPECT_EQ(text_of(stand[2]), "3,1,2,1") << facing.name;
        EXPECT_EQ(text_of(stand[3]), "0,1,1,1") << facing.name;
        EXPECT_EQ(text_of(stand[0]), "2,1,3,1") << facing.name;
        // Arms up (φ ≈ 6.4) are not the torso: no polar cell.
        EXPECT_EQ(text_of(keys(arms_up(), torso_only)[0]), "3,0,3,0") << facing.name;
        // 10° for all but the torso, whose 3° cap holds the torso bone (2.9)
        // but not the head (5.7).
        auto rest = keys(standing(), all_but_torso);
        EXPECT_EQ(text_of(rest[2]), "4,1,4,1") << facing.name;
        EXPECT_EQ(text_of(rest[3]), "4,1,4,1") << facing.name;
        EXPECT_EQ(text_of(rest[4]), "4,0,3,0") << facing.name;
        EXPECT_EQ(text_of(keys(arms_up(), all_but_torso)[1]), "4,0,4,0") << facing.name;
        // One leg capped: the two legs no longer get the same key.
        auto legs = keys(standing(), right_leg_only);
        EXPECT_EQ(text_of(legs[2]), "4,1,4,1") << facing.name;
        EXPECT_EQ(text_of(legs[3]), "0,1,1,1") << facing.name;
        EXPECT_EQ(text_of(legs[4]), "0,0,3,0") << facing.name;
    }
}

TEST(PartKey, ThePolarCellIsCountedInThePartsOwnCells) {
    // Every bone at θ = 100, φ = 5 (near straight up).
    BoneAngles angles{};
    angles.horizontal_deg.fill(100);
    angles.vertical_deg.fill(5);
    IndexConfig c = apply_index_config_json(
        IndexConfig{}, R"({"torso": {"horizontal_deg": [45, 60], "polar_cap_deg": 10}, "left_arm": {"polar_cap_deg": 6}})");
    // Torso: polar cells 8 (eight 45° cells) and 6 (six 60° cells).
    EXPECT_EQ(key_text(part_key(Part::torso, angles, c)), "8,0,6,0");
    EXPECT_EQ(key_text(part_key(Part::left_arm, angles, c)), "4,0,4,0");
    // No cap: θ 100 is cell 1.
    EXPECT_EQ(key_text(part_key(Part::right_arm, angles, c)), "1,0,1,0");
    auto keys = frame_keys(angles, c);
    for (int p = 0; p < kPartCount; ++p) EXPECT_EQ(keys[p], part_key(Part(p), angles, c)) << p;
    // φ = 170 is 10° from straight down: inside neither cap, whose edges are
    // open (φ > 180 - cap).
    angles.vertical_deg.fill(170);
    EXPECT_EQ(key_text(part_key(Part::torso, angles, c)), "2,1,1,1");
    EXPECT_EQ(key_text(part_key(Part::left_arm, angles, c)), "1,1,1,1");
}

TEST(PartKey, UsesEachBonesOwnCellSizes) {
    // Angles given directly: the left leg's thigh with 45°/30° cells and its
    // shin with 60°/90°.
    BoneAngles angles{};
    angles.horizontal_deg.fill(0);
    angles.vertical_deg.fill(90);
    angles.horizontal_deg[static_cast<int>(Bone::left_thigh)] = 100;  // 45° -> 2
    angles.vertical_deg[static_cast<int>(Bone::left_thigh)] = 100;    // 30° -> 3
    angles.horizontal_deg[static_cast<int>(Bone::left_shin)] = 100;   // 60° -> 1
    angles.vertical_deg[static_cast<int>(Bone::left_shin)] = 100;     // 90° -> 1
    IndexConfig c = apply_index_config_json(
        IndexConfig{}, R"({"left_leg": {"horizontal_deg": [45, 60], "vertical_deg": [30, 90]}})");
    EXPECT_EQ(key_text(part_key(Part::left_leg, angles, c)), "2,3,1,1");
    // The same angles with default cells for the right leg: 1,1,0,1.
    angles.horizontal_deg[static_cast<int>(Bone::right_thigh)] = 100;
    angles.vertical_deg[static_cast<int>(Bone::right_thigh)] = 100;
    EXPECT_EQ(key_text(part_key(Part::right_leg, angles, c)), "1,1,0,1");
    auto keys = frame_keys(angles, c);
    EXPECT_EQ(keys[static_cast<int>(Part::left_leg)], part_key(Part::left_leg, angles, c));
    EXPECT_EQ(key_text(keys[static_cast<int>(Part::torso)]), "0,1,0,1");
}

}  // namespace
}  // namespace posesketch
