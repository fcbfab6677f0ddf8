// Forward kinematics on every clip of the shared corpus: rotations must keep
// bone lengths, and a few joints are checked against quaternions.
#include "features/kinematics.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/byte_source.h"
#include "bvh/bvh_reader.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

std::vector<fs::path> clips_in(const fs::path& folder) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(folder))
        if (e.path().extension() == ".bvh") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<fs::path> rig_folders() {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(testing::corpus_dir()))
        if (e.is_directory()) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

// --- the independent reference: unit quaternions (w, x, y, z) -------------
struct Quat {
    double w, x, y, z;
};
Quat operator*(const Quat& a, const Quat& b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
Quat axis_angle(int axis, double degrees) {
    const double h = degrees * kPi / 360.0;
    Quat q{std::cos(h), 0, 0, 0};
    (axis == 0 ? q.x : axis == 1 ? q.y : q.z) = std::sin(h);
    return q;
}
glm::dvec3 rotate(const Quat& q, const glm::dvec3& v) {
    const Quat p{0, v.x, v.y, v.z};
    const Quat r = q * p * Quat{q.w, -q.x, -q.y, -q.z};
    return {r.x, r.y, r.z};
}

// World position of one joint by walking its chain from the root.
glm::dvec3 quaternion_world(const Skeleton& s, int joint, const std::vector<double>& values) {
    std::vector<int> chain;
    for (int j = joint; j >= 0; j = s.joints[j].parent) chain.push_back(j);
    Quat q{1, 0, 0, 0};
    glm::dvec3 p(0.0);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        const Joint& jt = s.joints[*it];
        glm::dvec3 local = jt.offset;
        Quat r{1, 0, 0, 0};
        for (std::size_t k = 0; k < jt.channels.size(); ++k) {
            const double v = values[jt.first_channel + k];
            if (is_rotation(jt.channels[k]))
                r = r * axis_angle(channel_axis(jt.channels[k]), v);
            else
                local[channel_axis(jt.channels[k])] += v;
        }
        p += rotate(q, local);
        q = q * r;
    }
    return p;
}

struct ClipCheck {
    long frames = 0;
    long bones_checked = 0;
    long rigid_bones = 0;
    long reference_checks = 0;
};

// Checks every frame of one clip; compares `reference_frames` evenly spread
// frames with the quaternion reference on every joint.
ClipCheck check_clip(const fs::path& path, int reference_frames) {
    ClipCheck out;
    FileSource source(path.string());
    BvhReader reader(source, path.string());
    const Skeleton& s = reader.read_header();
    const long frame_count = reader.motion().frame_count;
    ForwardKinematics fk(s);
    const int n = static_cast<int>(s.joints.size());

    // A joint is rigid when it has no position channels or they never change.
    std::vector<char> rigid(n, 1);
    std::vector<double> first_values;
    std::vector<double> rigid_length(n, 0.0);
    std::vector<double> values(s.channel_count);
    std::vector<glm::dvec3> world;
    const std::string name = path.filename().string();

    long f = 0;
    while (reader.next_frame(values.data())) {
        fk.solve(values.data(), world);
        if (f == 0) first_values = values;
        for (int j = 0; j < n; ++j) {
            const Joint& joint = s.joints[j];
            glm::dvec3 local = joint.offset;
            for (std::size_t k = 0; k < joint.channels.size(); ++k)
                if (!is_rotation(joint.channels[k])) {
                    const int i = joint.first_channel + static_cast<int>(k);
                    local[channel_axis(joint.channels[k])] += values[i];
                    if (values[i] != first_values[i]) rigid[j] = 0;
                }
            if (joint.parent < 0) continue;
            const double expected = std::sqrt(local.x * local.x + local.y * local.y + local.z * local.z);
            const glm::dvec3 d = world[j] - world[joint.parent];
            const double got = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
            // Relative to the bone, plus the rounding of two large world
            // positions' difference (zero-length End Sites far from the origin).
            const glm::dvec3 wp = world[joint.parent];
            const double scale = std::abs(wp.x) + std::abs(wp.y) + std::abs(wp.z) + 1.0;
            const double tol = 1e-9 * expected + 1e-13 * scale;
            if (std::abs(got - expected) > tol) {
                ADD_FAILURE() << name << " frame " << f << " joint " << j << " '" << joint.name
                              << "': length " << got << ", expected " << expected;
                return out;
            }
            if (f == 0) rigid_length[j] = expected;
            if (rigid[j] && std::abs(got - rigid_length[j]) > tol) {
                ADD_FAILURE() << name << " frame " << f << " rigid joint " << j << " '" << joint.name
                              << "' changed length: " << got << " vs " << rigid_length[j];
                return out;
            }
            ++out.bones_checked;
        }
        const long stride = std::max(1L, frame_count / std::max(1, reference_frames));
        if (reference_frames > 0 && f % stride == 0) {
            for (int j = 0; j < n; ++j) {
                const glm::dvec3 q = quaternion_world(s, j, values);
                const double tol = 1e-9 * (std::abs(q.x) + std::abs(q.y) + std::abs(q.z) + 1.0);
                for (int a = 0; a < 3; ++a)
                    if (std::abs(q[a] - world[j][a]) > tol) {
                        ADD_FAILURE() << name << " frame " << f << " joint '" << s.joints[j].name
                                      << "' axis " << a << ": " << world[j][a]
                                      << " vs quaternions " << q[a];
                        return out;
                    }
                ++out.reference_checks;
            }
        }
        ++f;
    }
    out.frames = f;
    for (int j = 0; j < n; ++j)
        if (rigid[j] && s.joints[j].parent >= 0) ++out.rigid_bones;
    EXPECT_EQ(f, frame_count) << name;
    return out;
}

TEST(KinematicsCorpus, EveryClipOfEveryRigKeepsBoneLengths) {
    POSESKETCH_REQUIRE_CORPUS();
    const auto folders = rig_folders();
    ASSERT_GE(folders.size(), 7u);
    long total_frames = 0;
    for (const fs::path& folder : folders) {
        const auto clips = clips_in(folder);
        ASSERT_FALSE(clips.empty()) << folder;
        ClipCheck rig;
        for (std::size_t i = 0; i < clips.size(); ++i) {
            // The quaternion reference on the first two clips of each rig.
            const ClipCheck c = check_clip(clips[i], i < 2 ? 5 : 0);
            if (::testing::Test::HasFailure()) return;
            rig.frames += c.frames;
            rig.bones_checked += c.bones_checked;
            rig.rigid_bones += c.rigid_bones;
            rig.reference_checks += c.reference_checks;
        }
        EXPECT_GT(rig.rigid_bones, 0) << folder;
        EXPECT_GT(rig.reference_checks, 0) << folder;
        total_frames += rig.frames;
        std::cout << folder.filename().string() << ": " << clips.size() << " clips, " << rig.frames
                  << " frames, " << rig.bones_checked << " bone lengths, " << rig.reference_checks
                  << " joints against quaternions\n";
    }
    // MANIFEST: 82,286 frames in all.
    EXPECT_EQ(total_frames, 82286);
}

}  // namespace
}  // namespace posesketch
