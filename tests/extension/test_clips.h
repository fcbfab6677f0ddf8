// BVH clips written by the ingest tests: a small humanoid whose every role is
// found by name, with hand-worked keys for its rest pose, and variants (no
// legs, a broken row) for the error paths.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace posesketch::testing {

struct TestJoint {
    const char* name;
    int parent;
    double x, y, z;     // OFFSET
    bool end_site_after;  // an End Site follows as this joint's only child
};

// Y up, facing +Z, the performer's left is +X. In the rest pose the bones
// point so that no angle lies on a 90-degree cell boundary:
//   right_arm (3,1,3,1)  left_arm (0,1,0,1)  right_leg (3,1,2,1)
//   left_leg (0,1,1,1)   torso (0,0,3,0)
inline const std::vector<TestJoint>& humanoid_joints() {
    static const std::vector<TestJoint> joints = {
        {"Hips", -1, 0, 0, 0, false},
        {"LeftUpLeg", 0, 8, -5, 0, false},
        {"LeftLeg", 1, 1, -40, 3, false},
        {"LeftFoot", 2, 1, -40, -3, false},
        {"LeftToeBase", 3, 0, -3, 8, true},
        {"RightUpLeg", 0, -8, -5, 0, false},
        {"RightLeg", 5, -1, -40, 3, false},
        {"RightFoot", 6, -1, -40, -3, false},
        {"RightToeBase", 7, 0, -3, 8, true},
        {"Spine", 0, 0, 10, 0, false},
        {"Neck", 9, 1, 40, 2, false},
        {"Head", 10, -1, 10, 1, true},
        {"LeftShoulder", 9, 5, 38, 0, false},
        {"LeftArm", 12, 10, 0, 0, false},
        {"LeftForeArm", 13, 10, -20, 5, false},
        {"LeftHand", 14, 5, -20, 10, true},
        {"RightShoulder", 9, -5, 38, 0, false},
        {"RightArm", 16, -10, 0, 0, false},
        {"RightForeArm", 17, -10, -20, 5, false},
        {"RightHand", 18, -5, -20, 10, true},
    };
    return joints;
}

struct ClipSpec {
    int frames = 10;
    double frame_time = 1.0 / 30.0;
    int digits = 6;        // significant digits of the motion values (6 fit float32)
    double motion = 1.0;   // 0: every frame is the rest pose
    int seed = 0;          // changes the motion (and so the content hash)
    bool legs = true;      // false: no legs, so the rig cannot be indexed
    int broken_frame = -1; // this frame row gets a bad token
    double yaw = 0.0;      // root Yrotation added to every frame, degrees
    // The same clip turned +90° about X into a Z-up file (y -> z, z -> -y), as
    // a Z-up tool writes it: every OFFSET and root position turned, and every
    // rotation R written as its turned A R A^-1, Rz(a) Rx(b) Ry(c) becoming
    // Ry(-a) Rx(b) Rz(c) (channels "Yrotation Xrotation Zrotation", values
    // -a, b, c). Every world position is then exactly the Y-up one turned, and
    // with up z every angle and key is the Y-up clip's.
    bool z_up = false;
    // Oddities an import accepts with a warning: a name after the first End
    // Site ("End Site <name>"), and one row more than Frames: says (a copy of
    // the last, on line header_lines + frames + 1).
    std::string end_site_name = "";  // an initializer, so that {10, ...} leaves it without a warning
    bool extra_row = false;
};

struct GeneratedClip {
    std::string text;
    int channel_count = 0;
    int header_lines = 0;                    // lines before the first frame row
    std::vector<std::vector<double>> values;  // as the rows say, parsed by strtod
};

inline GeneratedClip make_clip(const ClipSpec& spec) {
    const auto& all = humanoid_joints();
    std::vector<int> kept;
    for (int j = 0; j < static_cast<int>(all.size()); ++j) {
        bool leg = false;
        for (int a = j; a >= 0; a = all[a].parent)
            if (std::string(all[a].name).find("Leg") != std::string::npos ||
                std::string(all[a].name).find("Foot") != std::string::npos)
                leg = true;
        if (spec.legs || !leg) kept.push_back(j);
    }
    GeneratedClip clip;
    std::string& out = clip.text;
    char buf[256];
    // Children are written inside their parent's braces.
    std::vector<int> depth(all.size(), 0);
    out += "HIERARCHY\n";
    std::vector<int> open;  // stack of open joints
    auto close_until = [&](int parent) {
        while (!open.empty() && open.back() != parent) {
            open.pop_back();
            out += std::string(open.size(), '\t') + "}\n";
        }
    };
    for (int j : kept) {
        const TestJoint& t = all[j];
        close_until(t.parent);
        const std::string indent(open.size(), '\t');
        out += indent + (t.parent < 0 ? "ROOT " : "JOINT ") + t.name + "\n" + indent + "{\n";
        if (spec.z_up)
            std::snprintf(buf, sizeof buf, "%s\tOFFSET %g %g %g\n", indent.c_str(), t.x, t.z == 0 ? 0.0 : -t.z, t.y);
        else
            std::snprintf(buf, sizeof buf, "%s\tOFFSET %g %g %g\n", indent.c_str(), t.x, t.y, t.z);
        out += buf;
        const std::string rotations = spec.z_up ? "Yrotation Xrotation Zrotation" : "Zrotation Xrotation Yrotation";
        if (t.parent < 0) {
            out += indent + "\tCHANNELS 6 Xposition Yposition Zposition " + rotations + "\n";
            clip.channel_count += 6;
        } else {
            out += indent + "\tCHANNELS 3 " + rotations + "\n";
            clip.channel_count += 3;
        }
        if (t.end_site_after) {
            const std::string name = spec.end_site_name.empty() || out.find("End Site") != std::string::npos
                                         ? std::string()
                                         : " " + spec.end_site_name;
            out += indent + "\tEnd Site" + name + "\n" + indent + "\t{\n" + indent + (spec.z_up ? "\t\tOFFSET 0 -3 0\n" : "\t\tOFFSET 0 0 3\n") +
                   indent + "\t}\n";
        }
        open.push_back(j);
    }
    close_until(-1);
    std::snprintf(buf, sizeof buf, "MOTION\nFrames: %d\nFrame Time: %.7f\n", spec.frames, spec.frame_time);
    out += buf;
    for (char c : out) clip.header_lines += c == '\n';

    for (int f = 0; f < spec.frames; ++f) {
        std::vector<double> row;
        std::string line;
        std::vector<double> y_up(static_cast<std::size_t>(clip.channel_count));
        for (int c = 0; c < clip.channel_count; ++c) {
            if (c < 3) {
                y_up[c] = (c == 1 ? 90.0 : 0.0) + spec.motion * (c == 2 ? 0.7 * f : 0.3 * std::sin(0.1 * f + c));
            } else {
                const double phase = 0.37 * c + 1.3 * spec.seed;
                y_up[c] = spec.motion * 35.0 * std::sin(0.05 * f * (1 + c % 5) + phase);
                if (c == 5) y_up[c] += spec.yaw;
            }
        }
        for (int c = 0; c < clip.channel_count; ++c) {
            double v = y_up[c];
            if (spec.z_up) {
                // Positions (x, y, z) -> (x, -z, y); rotations (a, b, c) -> (-a, b, c).
                if (c == 1) v = -y_up[2];
                if (c == 2) v = y_up[1];
                if (c >= 3 && c % 3 == 0) v = -y_up[c];
                if (v == 0) v = 0;  // no "-0" in the text
            }
            std::snprintf(buf, sizeof buf, "%.*g", spec.digits, v);
            const double parsed = std::strtod(buf, nullptr);
            row.push_back(parsed);
            if (c) line += ' ';
            line += (f == spec.broken_frame && c == 4) ? std::string("1.5x") : std::string(buf);
        }
        out += line + "\n";
        clip.values.push_back(row);
        if (spec.extra_row && f == spec.frames - 1) out += line + "\n";
    }
    return clip;
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out << text;
}

inline std::filesystem::path write_clip(const std::filesystem::path& path, const ClipSpec& spec) {
    write_text(path, make_clip(spec).text);
    return path;
}

// Quotes a path for /bin/sh.
inline std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace posesketch::testing
