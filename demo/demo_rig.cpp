#include "demo_rig.h"

#include <string>
#include <vector>

namespace posesketch::demo {

namespace {

class RigBuilder {
public:
    explicit RigBuilder(Skeleton& skeleton) : skeleton_(skeleton) {}

    int add(const std::string& name, int parent, glm::dvec3 offset, bool root = false) {
        Joint joint;
        joint.name = name;
        joint.parent = parent;
        joint.offset = offset;
        if (root)
            joint.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                              Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
        else
            joint.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
        joint.first_channel = skeleton_.channel_count;
        skeleton_.channel_count += static_cast<int>(joint.channels.size());
        skeleton_.joints.push_back(joint);
        return static_cast<int>(skeleton_.joints.size()) - 1;
    }

    void end_site(int parent, glm::dvec3 offset) {
        Joint joint;
        joint.parent = parent;
        joint.offset = offset;
        joint.end_site = true;
        joint.first_channel = skeleton_.channel_count;
        skeleton_.joints.push_back(joint);
    }

private:
    Skeleton& skeleton_;
};

DemoRig build_rig() {
    DemoRig rig{};
    RigBuilder b(rig.skeleton);
    // The root carries no offset: its position channels place it in the world.
    rig.hips = b.add("Hips", -1, {0, 0, 0}, true);
    rig.spine = b.add("Spine", rig.hips, {0, 8, 0});
    rig.chest = b.add("Chest", rig.spine, {0, 17, 0});
    rig.neck = b.add("Neck", rig.chest, {0, 22, 0});
    rig.head = b.add("Head", rig.neck, {0, 9, 0});
    b.end_site(rig.head, {0, 18, 0});

    // The performer's left is +X when facing +Z with Y up.
    for (int side = 0; side < 2; ++side) {
        const double s = side == 0 ? 1.0 : -1.0;
        const std::string prefix = side == 0 ? "Left" : "Right";
        int clavicle = b.add(prefix + "Shoulder", rig.chest, {3 * s, 18, 0});
        int upper = b.add(prefix + "Arm", clavicle, {14 * s, 0, 0});
        int fore = b.add(prefix + "ForeArm", upper, {29 * s, 0, 0});
        int hand = b.add(prefix + "Hand", fore, {25 * s, 0, 0});
        b.end_site(hand, {17 * s, 0, 0});
        if (side == 0) {
            rig.left_clavicle = clavicle, rig.left_upper_arm = upper;
            rig.left_forearm = fore, rig.left_hand = hand;
        } else {
            rig.right_clavicle = clavicle, rig.right_upper_arm = upper;
            rig.right_forearm = fore, rig.right_hand = hand;
        }
    }
    for (int side = 0; side < 2; ++side) {
        const double s = side == 0 ? 1.0 : -1.0;
        const std::string prefix = side == 0 ? "Left" : "Right";
        int thigh = b.add(prefix + "UpLeg", rig.hips, {9 * s, -4, 0});
        int shin = b.add(prefix + "Leg", thigh, {0, -42, 0});
        int foot = b.add(prefix + "Foot", shin, {0, -41, 0});
        int toe = b.add(prefix + "ToeBase", foot, {0, -6, 13});
        b.end_site(toe, {0, 0, 6});
        if (side == 0) {
            rig.left_thigh = thigh, rig.left_shin = shin, rig.left_foot = foot, rig.left_toe = toe;
        } else {
            rig.right_thigh = thigh, rig.right_shin = shin, rig.right_foot = foot, rig.right_toe = toe;
        }
    }
    return rig;
}

}  // namespace

const DemoRig& demo_rig() {
    static const DemoRig rig = build_rig();
    return rig;
}

}  // namespace posesketch::demo
