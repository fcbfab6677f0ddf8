#include "query_generator.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "plane_rotation.h"

namespace posesketch::quality {
namespace {

constexpr double kDrawnTorsoLength = 100.0;

// Length factor and jitter of one drawn line, in the fixed order the seed
// promises.
glm::dvec2 draw_line(const glm::dvec2& projected, const DrawingStyle& style,
                     DeterministicRandom& random) {
    const double factor = random.uniform(style.length_min, style.length_max);
    const double jitter = style.normal_jitter ? style.jitter_deg * random.normal()
                                              : random.uniform(-style.jitter_deg, style.jitter_deg);
    return rotate(projected * factor, jitter);
}

}  // namespace

FrontalView frontal_view(const glm::vec3& root_vector, UpAxis up) {
    const glm::dvec3 u = up_vector(up);
    glm::dvec3 front(root_vector);
    front -= u * glm::dot(front, u);
    const double length = glm::length(front);
    // Stored root vectors are unit and horizontal; the fallback only guards
    // against a hand-made frame.
    if (!(length > 0.0)) front = up == UpAxis::z ? glm::dvec3(0, -1, 0) : glm::dvec3(0, 0, 1);
    else front /= length;
    return {glm::cross(u, front), u};
}

glm::dvec3 turn_about_up(const glm::dvec3& v, UpAxis up, double turn_deg) {
    const glm::dvec3 k = up_vector(up);
    const double c = std::cos(turn_deg * kPi / 180.0), s = std::sin(turn_deg * kPi / 180.0);
    // Rodrigues' formula for a right-handed turn about the unit axis k.
    return v * c + glm::cross(k, v) * s + k * glm::dot(k, v) * (1.0 - c);
}

glm::dvec2 project(const FrontalView& view, const glm::dvec3& v) {
    return {glm::dot(v, view.left), glm::dot(v, view.up)};
}

std::array<glm::dvec2, kBoneCount> frontal_projection(const BoneFrame& frame, UpAxis up,
                                                      double turn_deg) {
    const FrontalView view = frontal_view(frame.root_vector, up);
    std::array<glm::dvec2, kBoneCount> out;
    for (int b = 0; b < kBoneCount; ++b)
        out[b] = project(view, turn_about_up(glm::dvec3(frame.bones[b]), up, turn_deg));
    return out;
}

bool drawable(const DrawablePose& pose, UpAxis up, double turn_deg) {
    const auto projected = frontal_projection(pose.frame, up, turn_deg);
    for (int b = 0; b < kBoneCount; ++b) {
        const double length = glm::length(glm::dvec3(pose.frame.bones[b]));
        if (!(length > 0.0) || !std::isfinite(length)) return false;
        if (glm::length(projected[b]) < kMinProjectedFraction * length) return false;
    }
    return true;
}

std::optional<DrawnQuery> draw_query(const DrawablePose& pose, UpAxis up, const DrawingStyle& style,
                                     DeterministicRandom& random) {
    if (!drawable(pose, up, style.turn_deg)) return std::nullopt;
    const FrontalView view = frontal_view(pose.frame.root_vector, up);
    const double scale =
        kDrawnTorsoLength / glm::length(glm::dvec3(pose.frame.bones[static_cast<int>(Bone::torso)]));
    const auto flat = [&](const glm::vec3& v) {
        return project(view, turn_about_up(glm::dvec3(v), up, style.turn_deg)) * scale;
    };
    const auto bone = [&](Bone b) { return draw_line(flat(pose.frame.bones[static_cast<int>(b)]), style, random); };
    const auto link = [&](const glm::vec3& v) { return draw_line(flat(v), style, random); };

    std::array<glm::dvec2, kRoleCount> at{};
    const auto put = [&](Role r, glm::dvec2 p) { at[static_cast<int>(r)] = p; };
    const auto get = [&](Role r) { return at[static_cast<int>(r)]; };

    // Pelvis outward: spine and head, then each arm from the neck, each leg
    // from the pelvis.
    put(Role::pelvis, {0.0, 0.0});
    put(Role::neck, get(Role::pelvis) + bone(Bone::torso));
    put(Role::head, get(Role::neck) + bone(Bone::head));
    put(Role::right_shoulder, get(Role::neck) + link(pose.neck_to_right_shoulder));
    put(Role::right_elbow, get(Role::right_shoulder) + bone(Bone::right_upper_arm));
    put(Role::right_wrist, get(Role::right_elbow) + bone(Bone::right_forearm));
    put(Role::left_shoulder, get(Role::neck) + link(pose.neck_to_left_shoulder));
    put(Role::left_elbow, get(Role::left_shoulder) + bone(Bone::left_upper_arm));
    put(Role::left_wrist, get(Role::left_elbow) + bone(Bone::left_forearm));
    put(Role::right_hip, get(Role::pelvis) + link(pose.pelvis_to_right_hip));
    put(Role::right_knee, get(Role::right_hip) + bone(Bone::right_thigh));
    put(Role::right_ankle, get(Role::right_knee) + bone(Bone::right_shin));
    put(Role::left_hip, get(Role::pelvis) + link(pose.pelvis_to_left_hip));
    put(Role::left_knee, get(Role::left_hip) + bone(Bone::left_thigh));
    put(Role::left_ankle, get(Role::left_knee) + bone(Bone::left_shin));

    // Role order keeps the text stable; nlohmann writes doubles so that they
    // read back exactly.
    nlohmann::ordered_json doc = nlohmann::ordered_json::object();
    for (int r = 0; r < kRoleCount; ++r) doc[role_name(static_cast<Role>(r))] = {at[r].x, at[r].y};
    DrawnQuery query;
    query.joints_json = doc.dump();
    query.sketch = parse_sketch_json(query.joints_json);
    return query;
}

}  // namespace posesketch::quality
