// posesketch-bench-ingest-stages: what each stage of the ingest path costs per
// frame, measured on clips held in memory so that neither the disk nor SQLite
// enters: SHA-256, parse, forward kinematics, features (bone vectors, root
// vector, angles), keys + segments, and the whole of process_clip with a sink
// that stores nothing. Each stage is timed over every clip on its own inputs,
// prepared beforehand, so one stage's figure holds none of another's work.
// Thread CPU time is reported beside wall time: on a shared machine it is the
// steadier of the two.
//
//   posesketch-bench-ingest-stages [--repeat N] PATH...   (files or folders)
#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "base/byte_source.h"
#include "base/sha256.h"
#include "bvh/bvh_reader.h"
#include "features/body_frame.h"
#include "features/index_config.h"
#include "features/kinematics.h"
#include "features/part_keys.h"
#include "features/segments.h"
#include "ingest/clip_pipeline.h"
#include "rig/rig_mapping.h"

namespace {

using namespace posesketch;
using Clock = std::chrono::steady_clock;

// Both clocks at once: wall time, and this thread's CPU time, which a machine
// shared with other work disturbs far less (time spent descheduled is not in it).
struct Stamp {
    Clock::time_point wall;
    double cpu;
};

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

Stamp now() { return {Clock::now(), thread_cpu_seconds()}; }

struct LoadedClip {
    std::string path;
    std::string bytes;
};

enum Stage { kHash, kParse, kKinematics, kFeatures, kKeysSegments, kPipeline, kStageCount };
constexpr std::array<const char*, kStageCount> kStageNames = {
    "hash (SHA-256)", "parse", "kinematics", "features (vectors, r, angles)",
    "keys + segments", "process_clip, nothing stored"};

struct Elapsed {
    double wall = 0.0, cpu = 0.0;
};

void add_since(const Stamp& start, Elapsed& total) {
    const Stamp end = now();
    total.wall += std::chrono::duration<double>(end.wall - start.wall).count();
    total.cpu += end.cpu - start.cpu;
}

// Counts what the pipeline hands over, so that none of it is optimised away.
class CountingSink final : public ClipSink {
public:
    void begin_clip(const Skeleton&, const RigMapping&, const MotionHeader&, UpAxis) override {}
    void frame(long, const double* values, const BoneFrame* features,
               const std::array<PartKey, kPartCount>* keys) override {
        checksum += values[0];
        if (features) checksum += features->root_vector.x;
        if (keys) checksum += static_cast<double>((*keys)[0] & 1);
    }
    void segment(const Segment&) override { ++segments; }
    void end_clip(const ClipSummary&) override {}
    double checksum = 0.0;
    long segments = 0;
};

struct Totals {
    std::array<Elapsed, kStageCount> elapsed{};
    long frames = 0;
    long indexed_frames = 0;
    long segments = 0;
    double checksum = 0.0;
};

void run_once(const std::vector<LoadedClip>& clips, const IndexConfig& config, Totals& t) {
    std::vector<double> values;
    std::vector<glm::dvec3> world;
    std::vector<std::vector<glm::dvec3>> all_world;
    std::vector<BoneFrame> features;
    std::vector<BoneAngles> angles;

    for (const LoadedClip& clip : clips) {
        auto start = now();
        Sha256 sha;
        sha.update(clip.bytes.data(), clip.bytes.size());
        t.checksum += sha.finish()[0];
        add_since(start, t.elapsed[kHash]);

        start = now();
        MemorySource source(clip.bytes);
        BvhReader reader(source, clip.path);
        const Skeleton& skeleton = reader.read_header();
        const MotionHeader motion = reader.motion();
        const std::size_t channels = static_cast<std::size_t>(skeleton.channel_count);
        values.resize(static_cast<std::size_t>(motion.frame_count) * channels + channels);
        long frames = 0;
        while (reader.next_frame(values.data() + frames * channels)) ++frames;
        add_since(start, t.elapsed[kParse]);
        t.frames += frames;

        const RigMapping mapping = map_rig(skeleton);
        if (!mapping.complete()) continue;
        t.indexed_frames += frames;

        ForwardKinematics kinematics(skeleton);
        start = now();
        for (long f = 0; f < frames; ++f) {
            kinematics.solve(values.data() + f * channels, world);
            t.checksum += world.back().x;
        }
        add_since(start, t.elapsed[kKinematics]);

        // Untimed: the positions the feature stage reads.
        all_world.resize(static_cast<std::size_t>(frames));
        for (long f = 0; f < frames; ++f) kinematics.solve(values.data() + f * channels, all_world[f]);

        features.resize(static_cast<std::size_t>(frames));
        angles.resize(static_cast<std::size_t>(frames));
        start = now();
        for (long f = 0; f < frames; ++f) {
            features[f] = extract_bone_frame(mapping, all_world[f], UpAxis::y,
                                             f > 0 ? &features[f - 1].root_vector : nullptr);
            angles[f] = compute_angles(features[f], UpAxis::y);
        }
        add_since(start, t.elapsed[kFeatures]);

        start = now();
        long segments = 0;
        SegmentBuilder builder(min_segment_frames(config.min_segment_seconds, motion.frame_time),
                               [&segments](const Segment&) { ++segments; });
        for (long f = 0; f < frames; ++f) builder.add_frame(frame_keys(angles[f], config));
        builder.finish();
        add_since(start, t.elapsed[kKeysSegments]);
        t.segments += segments;
    }

    CountingSink sink;
    ClipOptions options;
    options.index = config;
    const auto start = now();
    for (const LoadedClip& clip : clips) {
        MemorySource source(clip.bytes);
        process_clip(source, clip.path, options, sink);
    }
    add_since(start, t.elapsed[kPipeline]);
    t.checksum += sink.checksum + static_cast<double>(sink.segments);
}

std::vector<LoadedClip> load(const std::vector<std::string>& paths) {
    std::vector<std::string> files;
    for (const std::string& p : paths) {
        if (std::filesystem::is_directory(p)) {
            for (const auto& e : std::filesystem::recursive_directory_iterator(p))
                if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path().string());
        } else {
            files.push_back(p);
        }
    }
    std::sort(files.begin(), files.end());
    std::vector<LoadedClip> clips;
    for (const std::string& f : files) {
        std::ifstream in(f, std::ios::binary);
        if (!in) throw std::runtime_error(f + ": cannot open");
        std::ostringstream text;
        text << in.rdbuf();
        clips.push_back({f, text.str()});
    }
    return clips;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int usage() {
    std::fprintf(stderr, "usage: posesketch-bench-ingest-stages [--repeat N] PATH...\n"
                         "PATH: BVH files, or folders searched for *.bvh\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    int repeat = 5;
    std::vector<std::string> paths;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--repeat" && i + 1 < argc) {
            repeat = std::max(1, std::atoi(argv[++i]));
        } else if (!arg.empty() && arg[0] == '-') {
            return usage();
        } else {
            paths.push_back(arg);
        }
    }
    if (paths.empty()) return usage();

    try {
        const std::vector<LoadedClip> clips = load(paths);
        if (clips.empty()) throw std::runtime_error("no .bvh files found");
        std::uint64_t bytes = 0;
        for (const LoadedClip& c : clips) bytes += c.bytes.size();

        const IndexConfig config;
        std::array<std::vector<double>, kStageCount> cpu_ns, wall_ns;
        Totals last;
        for (int r = 0; r < repeat; ++r) {
            Totals t;
            run_once(clips, config, t);
            for (int s = 0; s < kStageCount; ++s) {
                const long frames = (s == kHash || s == kParse || s == kPipeline) ? t.frames : t.indexed_frames;
                cpu_ns[s].push_back(frames ? t.elapsed[s].cpu * 1e9 / frames : 0.0);
                wall_ns[s].push_back(frames ? t.elapsed[s].wall * 1e9 / frames : 0.0);
            }
            last = t;
        }

        std::printf("%zu clips, %ld frames (%ld indexed), %.1f MB, %d runs; ns per frame, medians:\n",
                    clips.size(), last.frames, last.indexed_frames, bytes / 1e6, repeat);
        std::printf("  %-34s %9s %9s\n", "stage", "CPU", "wall");
        std::array<double, kStageCount> cpu{}, wall{};
        for (int s = 0; s < kStageCount; ++s) {
            cpu[s] = median(cpu_ns[s]);
            wall[s] = median(wall_ns[s]);
            if (s == kPipeline) {
                std::printf("  %-34s %9.1f %9.1f\n", "index = features + keys + segments",
                            cpu[kFeatures] + cpu[kKeysSegments], wall[kFeatures] + wall[kKeysSegments]);
            }
            std::printf("  %-34s %9.1f %9.1f\n", kStageNames[s], cpu[s], wall[s]);
        }
        std::printf("  process_clip: %.0f frames per CPU-s (%.0f per wall s), %.1f MB per CPU-s;"
                    " %ld segments (checksum %.3g)\n",
                    1e9 / cpu[kPipeline], 1e9 / wall[kPipeline],
                    bytes / 1e6 / (cpu[kPipeline] * last.frames / 1e9), last.segments, last.checksum);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "posesketch-bench-ingest-stages: %s\n", e.what());
        return 1;
    }
    return 0;
}
