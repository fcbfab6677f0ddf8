#include "bench_sketches.h"

#include <random>
#include <sstream>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "features/body_frame.h"
#include "features/frame_encoding.h"
#include "query_generator.h"
#include "rig/roles.h"
#include "statement.h"

namespace posesketch::search_bench {
namespace {

struct Point {
    double x, y;
};

// Shoulders and hips sit beside the neck and pelvis; only bone directions
// reach a key or a score, so their spacing is arbitrary.
constexpr double kShoulderHalfWidth = 0.2;
constexpr double kHipHalfWidth = 0.12;

std::string joints_json(const std::vector<std::pair<Role, Point>>& joints) {
    std::ostringstream out;
    out.precision(17);
    out << "{";
    for (std::size_t i = 0; i < joints.size(); ++i)
        out << (i ? ", " : "") << '"' << role_name(joints[i].first) << "\": [" << joints[i].second.x << ", "
            << joints[i].second.y << "]";
    out << "}";
    return out.str();
}

// The frame's bones in the drawing plane, each drawn one unit long (a
// drawing, not the performer), or false when one cannot be drawn.
bool project(const BoneFrame& frame, UpAxis up_axis, std::array<Point, kBoneCount>& out) {
    if (!quality::drawable({frame}, up_axis, 0.0)) return false;
    const auto projected = quality::frontal_projection(frame, up_axis, 0.0);
    for (int b = 0; b < kBoneCount; ++b) {
        const double length = glm::length(glm::dvec3(frame.bones[b]));
        out[b] = {projected[b].x / length, projected[b].y / length};
    }
    return true;
}

Point plus(Point a, Point b) { return {a.x + b.x, a.y + b.y}; }

std::vector<std::pair<Role, Point>> figure(const std::array<Point, kBoneCount>& bone, bool arms_only) {
    const Point pelvis{0, 0};
    const Point neck = plus(pelvis, bone[int(Bone::torso)]);
    // The figure faces the viewer: its right side is on the viewer's left (x < 0).
    const Point right_shoulder{neck.x - kShoulderHalfWidth, neck.y};
    const Point left_shoulder{neck.x + kShoulderHalfWidth, neck.y};
    const Point right_elbow = plus(right_shoulder, bone[int(Bone::right_upper_arm)]);
    const Point left_elbow = plus(left_shoulder, bone[int(Bone::left_upper_arm)]);
    std::vector<std::pair<Role, Point>> j = {
        {Role::right_shoulder, right_shoulder},
        {Role::right_elbow, right_elbow},
        {Role::right_wrist, plus(right_elbow, bone[int(Bone::right_forearm)])},
        {Role::left_shoulder, left_shoulder},
        {Role::left_elbow, left_elbow},
        {Role::left_wrist, plus(left_elbow, bone[int(Bone::left_forearm)])},
    };
    if (arms_only) return j;
    const Point right_hip{pelvis.x - kHipHalfWidth, pelvis.y};
    const Point left_hip{pelvis.x + kHipHalfWidth, pelvis.y};
    const Point right_knee = plus(right_hip, bone[int(Bone::right_thigh)]);
    const Point left_knee = plus(left_hip, bone[int(Bone::left_thigh)]);
    j.insert(j.end(), {
        {Role::pelvis, pelvis},
        {Role::neck, neck},
        {Role::head, plus(neck, bone[int(Bone::head)])},
        {Role::right_hip, right_hip},
        {Role::right_knee, right_knee},
        {Role::right_ankle, plus(right_knee, bone[int(Bone::right_shin)])},
        {Role::left_hip, left_hip},
        {Role::left_knee, left_knee},
        {Role::left_ankle, plus(left_knee, bone[int(Bone::left_shin)])},
    });
    return j;
}

// Drawn by hand, y up, the figure facing the viewer.
const char* const kArmsRaised =
    R"({"pelvis": [0, 0], "neck": [0, 5], "head": [0, 6.5], "right_shoulder": [-1, 5], "right_elbow": [-1.4, 7], "right_wrist": [-1.6, 9], "left_shoulder": [1, 5], "left_elbow": [1.4, 7], "left_wrist": [1.6, 9], "right_hip": [-0.6, 0], "right_knee": [-0.7, -2.5], "right_ankle": [-0.7, -5], "left_hip": [0.6, 0], "left_knee": [0.7, -2.5], "left_ankle": [0.7, -5]})";
const char* const kTPose =
    R"({"pelvis": [0, 0], "neck": [0, 5], "head": [0, 6.5], "right_shoulder": [-1, 5], "right_elbow": [-3, 5.1], "right_wrist": [-5, 5.2], "left_shoulder": [1, 5], "left_elbow": [3, 5.1], "left_wrist": [5, 5.2], "right_hip": [-0.6, 0], "right_knee": [-0.7, -2.5], "right_ankle": [-0.7, -5], "left_hip": [0.6, 0], "left_knee": [0.7, -2.5], "left_ankle": [0.7, -5]})";
const char* const kSideKick =
    R"({"pelvis": [0, 0], "neck": [-0.8, 4.8], "head": [-1.1, 6.2], "right_shoulder": [-1.7, 4.7], "right_elbow": [-2.4, 3], "right_wrist": [-2, 1.5], "left_shoulder": [0.1, 4.9], "left_elbow": [1.2, 3.6], "left_wrist": [1.6, 2.2], "right_hip": [-0.6, 0], "right_knee": [-0.8, -2.5], "right_ankle": [-0.9, -5], "left_hip": [0.6, 0], "left_knee": [3, 0.3], "left_ankle": [5.4, 0.6]})";
const char* const kBow =
    R"({"pelvis": [0, 0], "neck": [0.3, 3.2], "head": [0.4, 2.2], "right_shoulder": [-0.7, 3.2], "right_elbow": [-0.8, 1.2], "right_wrist": [-0.8, -0.8], "left_shoulder": [1.3, 3.2], "left_elbow": [1.4, 1.2], "left_wrist": [1.4, -0.8], "right_hip": [-0.6, 0], "right_knee": [-0.7, -2.5], "right_ankle": [-0.7, -5], "left_hip": [0.6, 0], "left_knee": [0.7, -2.5], "left_ankle": [0.7, -5]})";
// Nobody in the corpus does this (both knees raised high to the sides, arms
// up): no full match, so the search falls back to its partial levels.
const char* const kKneesUp =
    R"({"pelvis": [0, 0], "neck": [0, 5], "head": [0, 6.5], "right_shoulder": [-1, 5], "right_elbow": [-1.4, 7], "right_wrist": [-1.6, 9], "left_shoulder": [1, 5], "left_elbow": [1.4, 7], "left_wrist": [1.6, 9], "right_hip": [-0.6, 0], "right_knee": [-2.4, 1.8], "right_ankle": [-2.6, -0.6], "left_hip": [0.6, 0], "left_knee": [2.4, 1.8], "left_ankle": [2.6, -0.6]})";
const char* const kArmsRaisedArms =
    R"({"right_shoulder": [-1, 5], "right_elbow": [-1.4, 7], "right_wrist": [-1.6, 9], "left_shoulder": [1, 5], "left_elbow": [1.4, 7], "left_wrist": [1.6, 9]})";
const char* const kTPoseArms =
    R"({"right_shoulder": [-1, 5], "right_elbow": [-3, 5.1], "right_wrist": [-5, 5.2], "left_shoulder": [1, 5], "left_elbow": [3, 5.1], "left_wrist": [5, 5.2]})";

}  // namespace

std::vector<BenchSketch> make_bench_sketches(sqlite3* db, int whole_figures, int arms_only, int first_clips,
                                             std::uint32_t seed) {
    struct ClipRow {
        std::int64_t id;
        long frames;
        UpAxis up;
    };
    std::vector<ClipRow> clips;
    {
        Statement q(db,
                    "SELECT c.clip_id, c.frame_count, k.up_axis FROM clips AS c JOIN skeletons AS k USING (skeleton_id) "
                    "WHERE k.indexed AND c.frame_count > 0 ORDER BY c.clip_id LIMIT ?1");
        q.bind(1, std::int64_t(first_clips));
        while (q.step())
            clips.push_back({q.column_int64(0), long(q.column_int64(1)), q.column_text(2) == "z" ? UpAxis::z : UpAxis::y});
    }
    if (clips.empty()) throw std::runtime_error("the database has no indexed clips to draw from");

    Statement vectors(db, "SELECT vectors FROM frame_vectors WHERE clip_id = ?1 AND frame = ?2");
    std::mt19937 rng(seed);
    std::vector<BenchSketch> out;
    for (int made = 0, tries = 0; made < whole_figures + arms_only; ++tries) {
        if (tries > 100 * (whole_figures + arms_only)) throw std::runtime_error("too few drawable frames");
        const ClipRow& clip = clips[rng() % clips.size()];
        const long frame = long(rng() % std::uint32_t(clip.frames));
        vectors.bind(1, clip.id).bind(2, std::int64_t(frame));
        if (!vectors.step()) continue;
        const BoneFrame f = decode_vectors(vectors.column_blob(0), vectors.column_bytes(0));
        vectors.reset();
        std::array<Point, kBoneCount> bones;
        if (!project(f, clip.up, bones)) continue;
        const bool arms = made >= whole_figures;
        out.push_back({"frame " + std::to_string(clip.id) + ":" + std::to_string(frame) + (arms ? " arms" : ""),
                       joints_json(figure(bones, arms)), arms});
        ++made;
    }
    out.push_back({"arms raised", kArmsRaised, false});
    out.push_back({"T-pose", kTPose, false});
    out.push_back({"side kick", kSideKick, false});
    out.push_back({"bow", kBow, false});
    out.push_back({"knees up", kKneesUp, false});
    out.push_back({"arms raised, arms", kArmsRaisedArms, true});
    out.push_back({"T-pose, arms", kTPoseArms, true});
    return out;
}

}  // namespace posesketch::search_bench
