// Parsing a drawn stick figure, and the cells each drawn bone may stand for.
//
// The candidate cells are computed exactly rather than by sampling: a drawn
// direction, rotated by up to ±tolerance in the drawing plane, covers the set
// R of 3D directions whose frontal projection lies in a wedge of angles
// ψ ∈ [ψ0 − tol, ψ0 + tol] (ψ = atan2(up, left)). R does not depend on the
// depth (front) component at all, so for a cell of θ ∈ [θa, θb], φ ∈ [φa, φb]
// only λ = sin θ matters: a direction of the cell projects to
// (left, up) = (λ sin φ, cos φ). On each hemisphere of the cell, the angle ψ of
// that point moves monotonically along every edge of the (λ, φ) rectangle and
// has no critical point inside it (the map is a local diffeomorphism and the
// angle has none away from the origin), so its range over the cell is spanned
// by its values at the rectangle's corners. The cell is a candidate when that
// range meets the wedge. Cells are treated as closed, so a drawn direction
// exactly on a cell boundary includes the cells on both sides.
#include "query/sketch.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "json/json_input.h"

namespace posesketch {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Slack for comparing angles in degrees: boundaries count as touching even
// after rounding, which only ever adds a neighbouring cell, never drops one.
constexpr double kAngleSlackDeg = 1e-9;

// Exact at multiples of 90 degrees, so that cell edges on the axes give the
// exact zeros the corner analysis relies on.
double sin_deg(double deg) {
    const double q = deg / 90.0;
    if (q == std::floor(q)) {
        static const double kQuarter[4] = {0.0, 1.0, 0.0, -1.0};
        return kQuarter[static_cast<int>(std::fmod(std::fmod(q, 4.0) + 4.0, 4.0))];
    }
    return std::sin(deg * kPi / 180.0);
}
double cos_deg(double deg) { return sin_deg(deg + 90.0); }

std::string json_type_description(const nlohmann::json& value) {
    if (value.is_null()) return "null";
    if (value.is_boolean()) return "a boolean";
    if (value.is_number()) return "a number";
    if (value.is_string()) return "a string";
    if (value.is_array()) return "an array of " + std::to_string(value.size());
    if (value.is_object()) return "an object";
    return value.type_name();
}

std::string joint_list() {
    std::string names;
    for (int r = 0; r < kRoleCount; ++r) {
        if (r) names += ", ";
        names += role_name(static_cast<Role>(r));
    }
    return names;
}

std::string part_joint_list(Part p) {
    std::string text = std::string(part_name(p)) + ": ";
    const auto bones = part_bones(p);
    text += role_name(bone_from(bones[0]));
    text += ", ";
    text += role_name(bone_to(bones[0]));
    if (bone_from(bones[1]) != bone_to(bones[0])) {
        text += ", ";
        text += role_name(bone_from(bones[1]));
    }
    text += ", ";
    text += role_name(bone_to(bones[1]));
    return text;
}

double read_coordinate(const nlohmann::json& value, const std::string& joint, const char* axis) {
    if (!value.is_number())
        throw std::invalid_argument("sketch joint '" + joint + "': " + axis +
                                    " must be a finite number, got " + json_type_description(value));
    const double v = value.get<double>();
    if (!std::isfinite(v))
        throw std::invalid_argument("sketch joint '" + joint + "': " + axis +
                                    " must be a finite number, got " + std::to_string(v));
    return v;
}

// A circular range of angles [lo, hi] in degrees, hi - lo < 360.
struct AngleRange {
    double lo;
    double hi;
};

bool ranges_meet(AngleRange a, AngleRange b) {
    for (int turn = -2; turn <= 2; ++turn) {
        const double shift = 360.0 * turn;
        if (a.lo <= b.hi + shift + kAngleSlackDeg && b.lo + shift <= a.hi + kAngleSlackDeg)
            return true;
    }
    return false;
}

// Range of ψ over directions with sin θ ∈ [lambda_lo, lambda_hi] and φ in
// [phi_lo, phi_hi], all on one hemisphere (upper: phi_hi <= 90, lower:
// phi_lo >= 90). Upper angles lie in [0, 180], lower ones in [180, 360].
// Returns false when the region is only the front/back point (no ψ).
bool projected_angle_range(double lambda_lo, double lambda_hi, double phi_lo, double phi_hi,
                           bool upper, AngleRange& out) {
    bool any = false;
    double lo = 0.0, hi = 0.0;
    for (double lambda : {lambda_lo, lambda_hi}) {
        for (double phi : {phi_lo, phi_hi}) {
            const double left = lambda * sin_deg(phi);
            double up = cos_deg(phi);
            up = upper ? std::max(up, 0.0) : std::min(up, 0.0);
            if (left == 0.0 && up == 0.0) continue;  // the front or back point itself
            double psi;
            if (up == 0.0) {
                psi = left < 0.0 ? 180.0 : (upper ? 0.0 : 360.0);
            } else {
                psi = std::atan2(up, left) * 180.0 / kPi;
                if (psi < 0.0) psi += 360.0;
            }
            if (!any) {
                lo = hi = psi;
                any = true;
            } else {
                lo = std::min(lo, psi);
                hi = std::max(hi, psi);
            }
        }
    }
    out = {lo, hi};
    return any;
}

// Whether [lo, hi] holds an angle congruent to `at` modulo 360.
bool holds_angle(double lo, double hi, double at) {
    const double k = std::ceil((lo - at) / 360.0);
    return at + 360.0 * k <= hi;
}

// The range of sin θ over θ in [theta_lo, theta_hi] (any degrees: a view's
// turn may take them past 0 or 360).
void sine_range(double theta_lo, double theta_hi, double& lo, double& hi) {
    const double a = sin_deg(theta_lo), b = sin_deg(theta_hi);
    lo = std::min(a, b);
    hi = std::max(a, b);
    if (holds_angle(theta_lo, theta_hi, 90.0)) hi = 1.0;
    if (holds_angle(theta_lo, theta_hi, 270.0)) lo = -1.0;
}

// Whether directions of θ in [theta_lo, theta_hi] and φ in [phi_lo, phi_hi]
// (closed) include one that projects into the wedge.
bool region_meets_wedge(double theta_lo, double theta_hi, double phi_lo, double phi_hi,
                        AngleRange wedge) {
    if (phi_lo > phi_hi) return false;
    double lambda_lo, lambda_hi;
    sine_range(theta_lo, theta_hi, lambda_lo, lambda_hi);
    if (phi_lo == 90.0 && phi_hi == 90.0) {
        // Only the horizon: its directions project onto the left axis, to
        // ψ = 0 or 180 and nothing between (the corner rule needs an area).
        return (lambda_hi > 0.0 && ranges_meet({0.0, 0.0}, wedge)) ||
               (lambda_lo < 0.0 && ranges_meet({180.0, 180.0}, wedge));
    }
    AngleRange psi{};
    if (phi_lo < 90.0 &&
        projected_angle_range(lambda_lo, lambda_hi, phi_lo, std::min(phi_hi, 90.0), true, psi) &&
        ranges_meet(psi, wedge))
        return true;
    if (phi_hi > 90.0 &&
        projected_angle_range(lambda_lo, lambda_hi, std::max(phi_lo, 90.0), phi_hi, false, psi) &&
        ranges_meet(psi, wedge))
        return true;
    return false;
}

}  // namespace

bool Sketch::incomplete(Part p) const {
    const auto bones = part_bones(p);
    int drawn = 0;
    for (Role r : {bone_from(bones[0]), bone_to(bones[0]), bone_from(bones[1]), bone_to(bones[1])})
        drawn += joints[static_cast<int>(r)] ? 1 : 0;
    // A part's two bones share their middle joint: four ends, three joints.
    return drawn > 0 && !constrained(p);
}

Sketch mirror_sketch(const Sketch& sketch) {
    // Role names pair up as left_x and right_x.
    const auto counterpart = [](Role r) {
        const std::string name = role_name(r);
        std::string other = name;
        if (name.rfind("left_", 0) == 0) other = "right_" + name.substr(5);
        else if (name.rfind("right_", 0) == 0) other = "left_" + name.substr(6);
        const auto role = role_from_name(other);
        if (!role) throw std::logic_error("role " + name + " has no counterpart " + other);
        return *role;
    };
    Sketch out;
    for (int r = 0; r < kRoleCount; ++r)
        if (const auto& p = sketch.joints[r])
            out.joints[static_cast<int>(counterpart(static_cast<Role>(r)))] = glm::dvec2(-p->x, p->y);
    return out;
}

std::optional<glm::dvec2> Sketch::bone(Bone b) const {
    const auto& from = joints[static_cast<int>(bone_from(b))];
    const auto& to = joints[static_cast<int>(bone_to(b))];
    if (!from || !to) return std::nullopt;
    return *to - *from;
}

bool Sketch::constrained(Part p) const {
    for (Bone b : part_bones(p))
        if (!bone(b)) return false;
    return true;
}

Sketch parse_sketch_json(const std::string& json_text, const SketchParseOptions& options) {
    const nlohmann::json doc = read_json_input(json_text, "sketch");
    if (!doc.is_object())
        throw std::invalid_argument(
            "sketch must be a JSON object mapping joint names to [x, y], got " +
            json_type_description(doc));

    Sketch sketch;
    for (const auto& [name, value] : doc.items()) {
        const auto role = role_from_name(name);
        if (!role)
            throw std::invalid_argument("unknown joint name " + quoted_excerpt(name) +
                                        " in sketch; the joints are " + joint_list());
        if (!value.is_array() || value.size() != 2)
            throw std::invalid_argument("sketch joint '" + name + "' must be [x, y], got " +
                                        json_type_description(value));
        double x = read_coordinate(value[0], name, "x");
        double y = read_coordinate(value[1], name, "y");
        if (options.canvas_coordinates) y = -y;
        sketch.joints[static_cast<int>(*role)] = glm::dvec2(x, y);
    }

    for (int b = 0; b < kBoneCount; ++b) {
        const auto bone = static_cast<Bone>(b);
        const auto d = sketch.bone(bone);
        if (d && d->x == 0.0 && d->y == 0.0)
            throw std::invalid_argument(std::string("sketch bone '") + bone_name(bone) +
                                        "' has zero length: " + role_name(bone_from(bone)) +
                                        " and " + role_name(bone_to(bone)) +
                                        " are drawn at the same point");
        // Finite joints can still be too far apart for their difference to be.
        if (d && !(std::isfinite(d->x) && std::isfinite(d->y)))
            throw std::invalid_argument(std::string("sketch bone '") + bone_name(bone) + "' is too long: " +
                                        role_name(bone_from(bone)) + " and " + role_name(bone_to(bone)) +
                                        " are drawn so far apart that their distance is not a finite number");
    }

    bool any_part = false;
    for (int p = 0; p < kPartCount; ++p) any_part = any_part || sketch.constrained(static_cast<Part>(p));
    if (!any_part) {
        std::string parts;
        for (int p = 0; p < kPartCount; ++p) {
            if (p) parts += "; ";
            parts += part_joint_list(static_cast<Part>(p));
        }
        throw std::invalid_argument(
            "sketch has nothing to match: no part is fully drawn (draw every joint of at "
            "least one part: " + parts + ")");
    }
    return sketch;
}

std::string sketch_to_json(const Sketch& sketch) {
    std::string json = "{";
    char text[32];
    const auto number = [&](double v) {
        if (!std::isfinite(v)) throw std::invalid_argument("a sketch coordinate is not a finite number");
        // + 0.0 writes -0 as 0: the parser reads "-0" as the integer 0 anyway.
        const auto written = std::to_chars(text, text + sizeof text, v + 0.0);
        json.append(text, written.ptr);
    };
    for (int r = 0; r < kRoleCount; ++r) {
        const auto& joint = sketch.joints[r];
        if (!joint) continue;
        if (json.size() > 1) json += ',';
        json += '"';
        json += role_name(static_cast<Role>(r));
        json += "\":[";
        number(joint->x);
        json += ',';
        number(joint->y);
        json += ']';
    }
    json += '}';
    return json;
}

std::vector<std::array<int, 2>> candidate_cells(glm::dvec2 drawn, const BoneCells& cells,
                                                double polar_cap_deg, double tolerance_deg,
                                                const SketchView& view) {
    if (!std::isfinite(drawn.x) || !std::isfinite(drawn.y) || (drawn.x == 0.0 && drawn.y == 0.0))
        throw std::invalid_argument("a drawn bone needs a finite, non-zero direction");
    if (!(tolerance_deg >= 0.0 && tolerance_deg <= 180.0))
        throw std::invalid_argument("tolerance_deg must lie in [0, 180]");
    if (!std::isfinite(view.view_deg) || !(view.tolerance_deg >= 0.0 && view.tolerance_deg <= 180.0))
        throw std::invalid_argument("a view needs finite degrees and a tolerance in [0, 180]");
    // A cell of θ ∈ [θa, θb] seen from view ψ holds what the frontal cell
    // [θa − ψ, θb − ψ] would; over every view within the tolerance t, the
    // union of those, [θa − ψ − t, θb − ψ + t].
    const double theta_shift = -view.view_deg;
    const double theta_widen = view.tolerance_deg;

    const double psi0 = std::atan2(drawn.y, drawn.x) * 180.0 / kPi;
    const AngleRange wedge{psi0 - tolerance_deg, psi0 + tolerance_deg};

    const double a = cells.horizontal_deg, b = cells.vertical_deg;
    const int h_count = horizontal_cell_count(a);
    const int v_count = vertical_cell_count(b);
    const double cap = std::max(0.0, polar_cap_deg);

    std::vector<std::array<int, 2>> out;
    for (int v = 0; v < v_count; ++v) {
        const double phi_lo = v * b;
        // The last cell runs to the end, however the cell size divides the span.
        const double phi_hi = v == v_count - 1 ? 180.0 : std::min((v + 1) * b, 180.0);
        // Outside the caps the θ cells split the circle.
        const double open_lo = cap > 0.0 ? std::max(phi_lo, cap) : phi_lo;
        const double open_hi = cap > 0.0 ? std::min(phi_hi, 180.0 - cap) : phi_hi;
        for (int h = 0; h < h_count; ++h) {
            double theta_lo = h * a + theta_shift - theta_widen;
            double theta_hi = (h == h_count - 1 ? 360.0 : std::min((h + 1) * a, 360.0)) + theta_shift + theta_widen;
            if (theta_hi - theta_lo >= 360.0) theta_lo = 0.0, theta_hi = 360.0;
            if (region_meets_wedge(theta_lo, theta_hi, open_lo, open_hi, wedge)) out.push_back({h, v});
        }
        if (cap > 0.0) {
            const bool north = region_meets_wedge(0.0, 360.0, phi_lo, std::min(phi_hi, cap), wedge);
            const bool south =
                region_meets_wedge(0.0, 360.0, std::max(phi_lo, 180.0 - cap), phi_hi, wedge);
            if (north || south) out.push_back({h_count, v});
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<PartKey> candidate_keys(const Sketch& sketch, Part part, const IndexConfig& config,
                                    double tolerance_deg, const SketchView& view) {
    if (!sketch.constrained(part)) return {};
    const auto bones = part_bones(part);
    const auto& part_cells = config.cells[static_cast<int>(part)];
    // The same part's cap as part_key, or the polar cells would not line up.
    const double cap = config.polar_cap_for(part);
    const auto first = candidate_cells(*sketch.bone(bones[0]), part_cells[0], cap, tolerance_deg, view);
    const auto second = candidate_cells(*sketch.bone(bones[1]), part_cells[1], cap, tolerance_deg, view);
    if (first.size() * second.size() > kMaxCandidateKeys)
        throw std::invalid_argument(
            std::string("the drawn ") + part_name(part) + " stands for " +
            std::to_string(first.size() * second.size()) + " candidate keys (more than " +
            std::to_string(kMaxCandidateKeys) + "): the index's cells are too fine for tolerance_deg " +
            std::to_string(tolerance_deg) + "; lower tolerance_deg");
    std::vector<PartKey> keys;
    keys.reserve(first.size() * second.size());
    for (const auto& c1 : first)
        for (const auto& c2 : second) keys.push_back(pack_key({c1[0], c1[1], c2[0], c2[1]}));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    return keys;
}

}  // namespace posesketch
