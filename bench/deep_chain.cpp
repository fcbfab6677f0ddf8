// posesketch-bench-deep-chain: what a hierarchy of hundreds of thousands of
// joints in one chain costs the ingest path, in memory (no disk, no SQLite):
// reading the hierarchy, mapping the rig, and the whole of process_clip. The
// rig mapping was quadratic in the chain's depth (a walk to the root for
// every joint: a 300,000-deep chain took 127 s); the baseline measured beside
// it, in the same run, is that walk, on the chains short enough for it.
//
// The file: a humanoid whose spine holds a chain of N joints (no channels,
// OFFSET 0 1 0 each, about 32 bytes a joint) between the hips and the neck,
// so that the chain is on the way to every upper-body role and kinematics
// goes through it every frame; 10 frames.
//
//   posesketch-bench-deep-chain [--repeat R] N...        the table, for each N
//   posesketch-bench-deep-chain --write N PATH           the file, for the loader
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "base/byte_source.h"
#include "bvh/bvh_reader.h"
#include "ingest/clip_pipeline.h"
#include "rig/rig_mapping.h"

namespace {

using namespace posesketch;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 10;

std::string limb(const char* side, int x, const char* upper, const char* lower, const char* end, int down) {
    const std::string s = side;
    const std::string ox = std::to_string(x), oy = std::to_string(down);
    return "JOINT " + s + upper + "\n{\nOFFSET " + ox + " " + oy + " 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n" +
           "JOINT " + s + lower + "\n{\nOFFSET " + ox + " " + oy + " 1\nCHANNELS 3 Zrotation Xrotation Yrotation\n" +
           "JOINT " + s + end + "\n{\nOFFSET " + ox + " " + oy + " -1\nCHANNELS 3 Zrotation Xrotation Yrotation\n" +
           "End Site\n{\nOFFSET 0 -1 1\n}\n}\n}\n}\n";
}

std::string deep_chain_bvh(long links) {
    std::string text;
    text.reserve(static_cast<std::size_t>(links) * 34 + 4096);
    text += "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    text += limb("Left", 8, "UpLeg", "Leg", "Foot", -40);
    text += limb("Right", -8, "UpLeg", "Leg", "Foot", -40);
    for (long i = 0; i < links; ++i) text += "JOINT link" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
    text += "JOINT Neck\n{\nOFFSET 0 2 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
            "JOINT Head\n{\nOFFSET 0 10 1\nCHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 8 0\n}\n}\n}\n";
    text += limb("Left", 10, "Arm", "ForeArm", "Hand", -20);
    text += limb("Right", -10, "Arm", "ForeArm", "Hand", -20);
    for (long i = 0; i < links; ++i) text += "}\n";
    text += "}\nMOTION\nFrames: " + std::to_string(kFrames) + "\nFrame Time: 0.0333333\n";
    const int channels = 6 + 4 * 9 + 2 * 3;
    for (int f = 0; f < kFrames; ++f) {
        std::string row = "0 90 " + std::to_string(f);
        for (int c = 3; c < channels; ++c) row += " " + std::to_string((c * 7 + f * 3) % 41 - 20);
        text += row + "\n";
    }
    return text;
}

BvhLimits roomy(long links) { return BvhLimits{links + 100, links + 100}; }

class NullSink final : public ClipSink {
public:
    long frames = 0;
    void begin_clip(const Skeleton&, const RigMapping&, const MotionHeader&, UpAxis) override {}
    void frame(long, const double*, const BoneFrame* features, const std::array<PartKey, kPartCount>*) override {
        frames += features != nullptr;
    }
    void segment(const Segment&) override {}
    void end_clip(const ClipSummary&) override {}
};

// The mapping's depths as they were computed before: each joint's own walk
// up to the root.
long long depths_by_walking(const Skeleton& s) {
    long long total = 0;
    for (std::size_t j = 0; j < s.joints.size(); ++j)
        for (int p = s.joints[j].parent; p >= 0; p = s.joints[p].parent) ++total;
    return total;
}

template <typename F>
double median_ms(int repeat, F&& work) {
    std::vector<double> ms;
    for (int r = 0; r < repeat; ++r) {
        const auto start = Clock::now();
        work();
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

Skeleton read_skeleton(const std::string& text, long links) {
    MemorySource source(text);
    BvhReader reader(source, "deep.bvh", roomy(links));
    return reader.read_header();
}

int fail(const char* message) {
    std::fprintf(stderr, "posesketch-bench-deep-chain: %s\n", message);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    int repeat = 3;
    std::vector<long> sizes;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--write" && i + 2 < argc) {
            const std::string text = deep_chain_bvh(std::atol(argv[i + 1]));
            std::ofstream(argv[i + 2], std::ios::binary) << text;
            return 0;
        }
        if (arg == "--repeat" && i + 1 < argc) {
            repeat = std::max(1, std::atoi(argv[++i]));
        } else if (std::atol(arg.c_str()) > 0) {
            sizes.push_back(std::atol(arg.c_str()));
        } else {
            return fail("usage: posesketch-bench-deep-chain [--repeat R] N... | --write N PATH");
        }
    }
    if (sizes.empty()) return fail("give the chain lengths to measure");

    std::printf("| joints in the chain | file MB | read the hierarchy ms | map the rig ms | process_clip ms (%d frames) "
                "| process_clip ns a joint | walk to the root per joint ms (the old depths) |\n",
                kFrames);
    std::printf("|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const long links : sizes) {
        const std::string text = deep_chain_bvh(links);
        const double read_ms = median_ms(repeat, [&] { read_skeleton(text, links); });
        const Skeleton skeleton = read_skeleton(text, links);
        RigMapping mapping;
        const double map_ms = median_ms(repeat, [&] { mapping = map_rig(skeleton); });
        if (!mapping.complete()) return fail("the deep rig does not map");
        ClipOptions options;
        options.limits = roomy(links);
        long frames = 0;
        const double clip_ms = median_ms(repeat, [&] {
            MemorySource source(text);
            NullSink sink;
            process_clip(source, "deep.bvh", options, sink);
            frames = sink.frames;
        });
        if (frames != kFrames) return fail("the deep clip was not indexed");
        // The old walk is quadratic: 10^5 joints take seconds, 3 * 10^5 minutes.
        std::string walk = "(not run)";
        if (links <= 30000) {
            long long steps = 0;
            const double walk_ms = median_ms(1, [&] { steps = depths_by_walking(skeleton); });
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.0f (%.2g steps)", walk_ms, static_cast<double>(steps));
            walk = buf;
        }
        std::printf("| %ld | %.1f | %.1f | %.1f | %.1f | %.0f | %s |\n", links, text.size() / 1e6, read_ms, map_ms,
                    clip_ms, clip_ms * 1e6 / static_cast<double>(skeleton.joints.size()), walk.c_str());
        std::fflush(stdout);
    }
    return 0;
}
