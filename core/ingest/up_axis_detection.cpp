#include "ingest/up_axis_detection.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>

namespace posesketch {

namespace {

// More than halfway from the ground plane to the axis: a performer bowing or
// leaning still stands along it, one lying down or on the side does not.
constexpr double kMinUpCosine = 0.70710678118654752;  // cos 45°

std::string axis_text(UpAxis up) { return up == UpAxis::z ? "+Z" : "+Y"; }

}  // namespace

std::optional<UpAxis> up_axis_of_pose(const RigMapping& mapping, const std::vector<glm::dvec3>& world) {
    const int pelvis = mapping[Role::pelvis];
    const int top = mapping[Role::head] >= 0 ? mapping[Role::head] : mapping[Role::neck];
    const int n = static_cast<int>(world.size());
    if (pelvis < 0 || top < 0 || pelvis >= n || top >= n) return std::nullopt;
    const glm::dvec3 torso = world[top] - world[pelvis];
    const double length = glm::length(torso);
    if (!(length > 0.0) || !std::isfinite(length)) return std::nullopt;
    if (torso.y > kMinUpCosine * length) return UpAxis::y;
    if (torso.z > kMinUpCosine * length) return UpAxis::z;
    return std::nullopt;
}

std::optional<UpAxis> up_axis_of_rest_pose(const Skeleton& skeleton, const RigMapping& mapping) {
    std::vector<glm::dvec3> world(skeleton.joints.size());
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
        const int p = skeleton.joints[j].parent;
        // Parents come first in a BVH; any other parent counts as a root.
        const glm::dvec3 base = (p >= 0 && static_cast<std::size_t>(p) < j) ? world[p] : glm::dvec3(0.0);
        world[j] = base + skeleton.joints[j].offset;
    }
    return up_axis_of_pose(mapping, world);
}

UpAxis choose_up_axis(std::optional<UpAxis> forced, const SkeletonUp& skeleton, bool indexed,
                      std::vector<ClipWarning>& warnings) {
    if (forced) {
        if (skeleton.axis && *skeleton.axis != *forced)
            warnings.push_back({WarningKind::up_axis, 0,
                                std::string("up axis ") + up_axis_name(*forced) +
                                    " was given, but the skeleton stands along " + axis_text(*skeleton.axis) +
                                    " (pelvis to head, " + skeleton.pose + "); indexed with " +
                                    up_axis_name(*forced) + " as given (leave the up axis to auto to use " +
                                    up_axis_name(*skeleton.axis) + ")"});
        return *forced;
    }
    if (skeleton.axis) return *skeleton.axis;
    if (indexed)
        warnings.push_back({WarningKind::up_axis, 0,
                            std::string("the skeleton stands along neither +Y nor +Z (pelvis to head, ") +
                                (std::string_view(skeleton.pose) == "first frame" ? "rest pose and first frame"
                                                                                  : skeleton.pose) +
                                "); indexed with y (give the up axis, y or z, to choose)"});
    return UpAxis::y;
}

bool parse_up_setting(std::string_view text, std::optional<UpAxis>& setting) {
    if (text == "auto" || text == "AUTO" || text == "Auto") {
        setting.reset();
        return true;
    }
    const auto axis = up_axis_from_name(text);
    if (!axis) return false;
    setting = *axis;
    return true;
}

}  // namespace posesketch
