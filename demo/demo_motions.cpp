#include "demo_motions.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "demo_track.h"

namespace posesketch::demo {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

// Mirrors a direction to the performer's other side (x is their left).
glm::dvec3 mirrored(const glm::dvec3& v) { return {-v.x, v.y, v.z}; }

// The foot's rest direction (ankle to toe): kept flat on the ground.
glm::dvec3 flat_foot() { return glm::normalize(glm::dvec3(0, -6, 13)); }

// Relaxed arms: hanging, slightly away from the body, elbows a little bent.
const glm::dvec3 kLeftArmDown = direction_deg(90, 172);
const glm::dvec3 kLeftForearmDown = direction_deg(50, 166);

void relaxed_arms(PoseSpec& p) {
    p.left_upper_arm = kLeftArmDown;
    p.left_forearm = kLeftForearmDown;
    p.right_upper_arm = mirrored(kLeftArmDown);
    p.right_forearm = mirrored(kLeftForearmDown);
}

// Knees bend forward and a little outward, as a person's do.
void plant_leg(PoseSpec& p, bool left, const glm::dvec3& ankle) {
    const double side = left ? 1.0 : -1.0;
    const LegDirections leg = solve_leg(hip_position(p, left), ankle, {0.15 * side, 0, 1});
    if (left) {
        p.left_thigh = leg.thigh, p.left_shin = leg.shin, p.left_foot = flat_foot();
    } else {
        p.right_thigh = leg.thigh, p.right_shin = leg.shin, p.right_foot = flat_foot();
    }
}

// A relaxed stance: knees just off straight, the trunk and head a few degrees
// forward of vertical (so their horizontal angle is the front, not noise).
constexpr double kRelaxedHipsHeight = 94.6;
constexpr double kSpineLean = 3.0;
constexpr double kNeckLean = 5.0;

PoseSpec upright() {
    PoseSpec p;
    p.root_position = {0.0, kRelaxedHipsHeight, 0.0};
    p.spine = rot_x(kSpineLean);
    p.neck = rot_x(kNeckLean);
    return p;
}

void plant_feet(PoseSpec& p, double half_stance = 10.0) {
    plant_leg(p, true, {half_stance, 8, 0});
    plant_leg(p, false, {-half_stance, 8, 0});
}

// Idle standing: the weight shifts from foot to foot, the head turns a little.
PoseSpec standing(double t) {
    PoseSpec p = upright();
    const double sway = std::sin(kTwoPi * t / 4.0);
    const double breath = std::sin(kTwoPi * t / 2.0);
    p.root_position = {2.0 * sway, kRelaxedHipsHeight - 0.4 + 0.3 * breath, 0.0};
    p.hips = rot_z(-1.5 * sway);
    p.spine = p.spine * rot_z(1.0 * sway);
    p.chest = rot_x(0.8 * breath) * rot_z(0.6 * sway);
    p.head = rot_y(6.0 * std::sin(kTwoPi * t / 4.0 + 1.0));
    relaxed_arms(p);
    p.left_upper_arm = direction_deg(90 - 10 * sway, 172 + sway);
    p.right_upper_arm = mirrored(direction_deg(90 + 10 * sway, 172 - sway));
    plant_feet(p);
    return p;
}

// Arms out to the sides, horizontal; only breathing and the head move. As a
// person holds a T-pose, the elbows and knees are a few degrees off straight
// (no real one stays locked through a take, and an import says so of a limb
// that does): each forearm 3° forward of its upper arm, each shin 2° behind
// its thigh's line. The bones keep the cells a locked T-pose had (the left
// arm just behind the shoulder line, the right just in front, the legs just
// forward and to the left), and seen from the front the arms are still level
// and the legs straight.
PoseSpec t_pose(double t) {
    PoseSpec p = upright();
    const double breath = std::sin(kTwoPi * t / 3.0);
    p.root_position = {0.0, kStandingHipsHeight, 0.0};
    p.chest = rot_x(0.8 * breath);
    p.head = rot_y(5.0 * breath);
    p.left_upper_arm = direction_deg(94, 91);
    p.left_forearm = direction_deg(91, 91);
    p.right_upper_arm = direction_deg(271, 91);
    p.right_forearm = direction_deg(274, 91);
    p.left_thigh = p.right_thigh = direction_deg(2, 177);
    p.left_shin = p.right_shin = direction_deg(2, 179);
    p.left_foot = p.right_foot = flat_foot();
    return p;
}

// Both arms sweep up through the sides until they are over the head, then down.
PoseSpec arms_raised(double t) {
    static const DirectionTrack upper{
        {0.5, kLeftArmDown}, {1.7, direction_deg(90, 10)}, {2.4, direction_deg(90, 10)},
        {3.5, kLeftArmDown}};
    static const DirectionTrack fore{
        {0.5, kLeftForearmDown}, {1.7, direction_deg(80, 5)}, {2.4, direction_deg(80, 5)},
        {3.5, kLeftForearmDown}};
    static const ScalarTrack look_up{{0.5, 0.0}, {1.7, 1.0}, {2.4, 1.0}, {3.5, 0.0}};
    PoseSpec p = upright();
    p.head = rot_x(-12.0 * look_up.at(t));
    p.left_upper_arm = upper.at(t);
    p.left_forearm = fore.at(t);
    p.right_upper_arm = mirrored(upper.at(t));
    p.right_forearm = mirrored(fore.at(t));
    plant_feet(p);
    return p;
}

// A steady walk along +Z: each foot stays planted through its stance and
// swings forward with a lift; the arms swing against the legs.
PoseSpec walking(double t) {
    constexpr double kCycle = 1.0;      // seconds per two steps
    constexpr double kSpeed = 90.0;     // cm per second
    constexpr double kStance = 0.6;     // fraction of the cycle a foot is planted
    constexpr double kStride = kSpeed * kCycle;
    const double reach = kSpeed * kCycle * kStance / 2.0;  // foot ahead of the hips at heel strike

    PoseSpec p = upright();
    const double cycle = t / kCycle;
    const double left_phase = cycle - std::floor(cycle);
    p.root_position = {0.0, 90.5 - 2.5 * std::cos(2.0 * kTwoPi * left_phase), kSpeed * t};
    const double pelvis_turn = std::cos(kTwoPi * left_phase);  // +1 when the left foot lands
    p.hips = rot_y(-5.0 * pelvis_turn);
    p.chest = rot_y(8.0 * pelvis_turn);

    for (int side = 0; side < 2; ++side) {
        const bool left = side == 0;
        const double offset = left ? 0.0 : 0.5;
        const double phase_total = cycle + offset;
        const double step = std::floor(phase_total);
        const double phase = phase_total - step;
        const double strike_time = (step - offset) * kCycle;
        const double strike_z = kSpeed * strike_time + reach;
        glm::dvec3 ankle{left ? 10.0 : -10.0, 8.0, strike_z};
        if (phase >= kStance) {
            const double u = (phase - kStance) / (1.0 - kStance);
            ankle.z = strike_z + kStride * ease(u);
            ankle.y = 8.0 + 9.0 * std::sin(u * 3.14159265358979323846);
        }
        plant_leg(p, left, ankle);
    }

    // The left arm is back when the left foot lands, forward half a cycle later.
    const double swing = -18.0 * pelvis_turn;
    const double r = 3.14159265358979323846 / 180.0;
    auto arm = [&](double deg, double outward) {
        return glm::normalize(glm::dvec3(outward, -std::cos(deg * r), std::sin(deg * r)));
    };
    p.left_upper_arm = arm(swing, 0.12);
    p.left_forearm = arm(1.3 * swing + 12.0, 0.10);
    p.right_upper_arm = mirrored(arm(-swing, 0.12));
    p.right_forearm = mirrored(arm(-1.3 * swing + 12.0, 0.10));
    return p;
}

// Down into a deep squat with the arms forward for balance, and back up.
PoseSpec squatting(double t) {
    static const ScalarTrack depth{{0.4, 0.0}, {1.6, 1.0}, {2.3, 1.0}, {3.5, 0.0}};
    const double s = depth.at(t);
    PoseSpec p = upright();
    p.root_position = {0.0, kRelaxedHipsHeight - 40.0 * s, -12.0 * s};
    p.spine = rot_x(kSpineLean + 25.0 * s);
    p.chest = rot_x(10.0 * s);
    p.neck = rot_x(kNeckLean - 15.0 * s);
    p.head = rot_x(-10.0 * s);
    const glm::dvec3 arm_forward = direction_deg(12, 90);
    p.left_upper_arm = slerp_direction(kLeftArmDown, arm_forward, s);
    p.left_forearm = slerp_direction(kLeftForearmDown, direction_deg(8, 88), s);
    p.right_upper_arm = mirrored(*p.left_upper_arm);
    p.right_forearm = mirrored(*p.left_forearm);
    plant_leg(p, true, {13, 8, 0});
    plant_leg(p, false, {-13, 8, 0});
    return p;
}

// Standing on the left leg, the right leg chambers and kicks out to the
// performer's right, the torso leaning away to balance it.
PoseSpec side_kick(double t) {
    // The kicking leg leaves and lands where a planted foot would be.
    static const PoseSpec rest = [] {
        PoseSpec r = upright();
        plant_feet(r);
        return r;
    }();
    static const DirectionTrack thigh{
        {0.7, *rest.right_thigh}, {1.2, direction_deg(290, 115)},
        {1.55, direction_deg(270, 86)}, {2.05, direction_deg(270, 86)},
        {2.45, direction_deg(290, 115)}, {3.0, *rest.right_thigh}};
    static const DirectionTrack shin{
        {0.7, *rest.right_shin}, {1.2, direction_deg(300, 170)},
        {1.55, direction_deg(270, 82)}, {2.05, direction_deg(270, 82)},
        {2.45, direction_deg(300, 170)}, {3.0, *rest.right_shin}};
    static const ScalarTrack lean{{0.6, 0.0}, {1.3, 1.0}, {2.2, 1.0}, {2.9, 0.0}};
    static const ScalarTrack guard{{0.0, 0.0}, {0.6, 1.0}, {3.2, 1.0}, {4.0, 0.0}};
    PoseSpec p = upright();
    const double l = lean.at(t);
    p.root_position = {6.0 * l, kRelaxedHipsHeight, 0.0};
    p.spine = p.spine * rot_z(-22.0 * l);  // negative Z turns the trunk toward +X, the left
    p.neck = p.neck * rot_z(12.0 * l);
    const double g = guard.at(t);
    p.left_upper_arm = slerp_direction(kLeftArmDown, direction_deg(40, 150), g);
    p.left_forearm = slerp_direction(kLeftForearmDown, direction_deg(10, 40), g);
    p.right_upper_arm = mirrored(*p.left_upper_arm);
    p.right_forearm = mirrored(*p.left_forearm);
    plant_leg(p, true, {10, 8, 0});
    p.right_thigh = thigh.at(t);
    p.right_shin = shin.at(t);
    // Toes stay forward: with the shin out to the side the sole faces the kick.
    p.right_foot = flat_foot();
    return p;
}

// A deep bow from the waist, head lowered, arms hanging, and back up.
PoseSpec bow(double t) {
    static const ScalarTrack bend{{0.5, 0.0}, {1.6, 1.0}, {2.4, 1.0}, {3.5, 0.0}};
    const double b = bend.at(t);
    PoseSpec p = upright();
    p.root_position = {0.0, kRelaxedHipsHeight, -6.0 * b};
    p.spine = rot_x(kSpineLean + 45.0 * b);
    p.chest = rot_x(30.0 * b);
    // The head drops below the neck at the bottom: seen from the front, that is
    // what tells a bow from standing up straight.
    p.neck = rot_x(kNeckLean + 25.0 * b);
    // Arms hang between straight down and along the bent trunk.
    const glm::dvec3 along_trunk = rot_x(75.0 * b) * glm::dvec3(0, -1, 0);
    const glm::dvec3 hang = slerp_direction(glm::dvec3(0, -1, 0), along_trunk, 0.4);
    p.left_upper_arm = glm::normalize(hang + glm::dvec3(0.1, 0, 0));
    p.left_forearm = glm::normalize(rot_x(-10.0) * hang + glm::dvec3(0.06, 0, 0));
    p.right_upper_arm = mirrored(*p.left_upper_arm);
    p.right_forearm = mirrored(*p.left_forearm);
    plant_feet(p);
    return p;
}

// The right arm comes up beside the head and the forearm waves side to side.
PoseSpec wave(double t) {
    const glm::dvec3 right_down = mirrored(kLeftArmDown);
    const glm::dvec3 right_fore_down = mirrored(kLeftForearmDown);
    static const DirectionTrack upper{
        {0.3, right_down}, {1.0, direction_deg(275, 80)}, {3.7, direction_deg(275, 80)},
        {4.4, right_down}};
    // Through forward-horizontal on the way, so no two keys are opposite.
    static const DirectionTrack fore{
        {0.3, right_fore_down}, {0.7, direction_deg(300, 90)}, {1.0, direction_deg(285, 22)},
        {3.7, direction_deg(285, 22)}, {4.1, direction_deg(300, 90)}, {4.4, right_fore_down}};
    static const ScalarTrack amplitude{{1.0, 0.0}, {1.3, 18.0}, {3.4, 18.0}, {3.7, 0.0}};
    PoseSpec p = upright();
    p.root_position.x = 1.5 * std::sin(kTwoPi * t / 4.5);
    p.head = rot_z(4.0 * amplitude.at(t) / 18.0);
    relaxed_arms(p);
    p.right_upper_arm = upper.at(t);
    // Rotating about the forward axis keeps the wave in the frontal plane.
    p.right_forearm = rot_z(amplitude.at(t) * std::sin(kTwoPi * 1.6 * (t - 1.0))) * fore.at(t);
    plant_feet(p);
    return p;
}

}  // namespace

const std::vector<DemoClip>& demo_clips() {
    static const std::vector<DemoClip> clips = {
        {"standing", "idle standing, weight shifting from foot to foot", 4.0, standing},
        {"t_pose", "arms straight out to the sides, horizontal", 3.0, t_pose},
        {"arms_raised", "both arms go up over the head and come down", 4.0, arms_raised},
        {"walking", "walking forward along +Z, arms swinging", 5.0, walking},
        {"squatting", "a deep squat and back up, arms forward", 4.0, squatting},
        {"side_kick", "the right leg kicks out to the performer's right", 4.0, side_kick},
        {"bow", "a deep bow from the waist", 4.0, bow},
        {"wave", "the right arm raised, the forearm waving", 4.5, wave},
    };
    return clips;
}

long demo_frame_count(const DemoClip& clip) {
    return static_cast<long>(std::lround(clip.seconds / kDemoFrameTime));
}

}  // namespace posesketch::demo
