// How much near-vertical bones fragment the segments: segments per 1,000
// frames, per part, over a BVH corpus, for several polar caps. A bone close to
// straight up or down has a horizontal angle that is mostly noise, so without
// a cap a standing torso or shin flickers between θ cells and cuts its part's
// runs into short pieces.
//
// Each clip is parsed and solved once; every cap keys the same angles.
//
//   posesketch-bench-fragmentation [--caps 0,10,15,20] [--part-caps JSON]... [--config JSON]
//                                  [--clip NAME]... CORPUS_DIR
//
// --config is applied onto the default index settings before each cap (e.g.
// '{"torso": {"vertical_deg": 30}}'); --caps gives one cap shared by every
// part per row, and each --part-caps one more row of caps set part by part
// (e.g. '{"torso": {"polar_cap_deg": 15}}', the other parts uncapped; by
// default the rows of bench/fragmentation.sh, and --part-caps '' gives
// none); --clip names takes (file name without .bvh, e.g. 02_01) whose torso
// segments are also reported clip by clip.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "base/byte_source.h"
#include "bvh/bvh_reader.h"
#include "features/body_frame.h"
#include "features/index_config.h"
#include "features/kinematics.h"
#include "features/part_keys.h"
#include "features/segments.h"
#include "rig/rig_mapping.h"

namespace ps = posesketch;

namespace {

struct Options {
    std::vector<double> caps{0, 10, 15, 20};
    // JSON changes, each applied after a cap of 0; the same rows as bench/fragmentation.sh.
    std::vector<std::string> part_caps{
        R"({"torso": {"polar_cap_deg": 10}})",
        R"({"torso": {"polar_cap_deg": 15}})",
        R"({"torso": {"polar_cap_deg": 20}})",
        R"({"torso": {"polar_cap_deg": 15}, "right_leg": {"polar_cap_deg": 10}, "left_leg": {"polar_cap_deg": 10}})",
        R"({"torso": {"polar_cap_deg": 15}, "right_leg": {"polar_cap_deg": 20}, "left_leg": {"polar_cap_deg": 20}})",
    };
    std::string config_json = "{}";
    std::set<std::string> clips_to_report{"02_01"};
    std::filesystem::path corpus;
};

[[noreturn]] void usage(const char* why) {
    std::fprintf(stderr,
                 "error: %s\nusage: posesketch-bench-fragmentation [--caps 0,10,15,20] [--part-caps JSON]... "
                 "[--config JSON] [--clip NAME]... CORPUS_DIR\n",
                 why);
    std::exit(2);
}

Options parse_options(int argc, char** argv) {
    Options o;
    bool clips_given = false, part_caps_given = false;
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage((arg + " needs a value").c_str());
            return argv[++i];
        };
        if (arg == "--caps") {
            o.caps.clear();
            std::stringstream list(value());
            std::string item;
            while (std::getline(list, item, ',')) {
                char* end = nullptr;
                double cap = std::strtod(item.c_str(), &end);
                if (item.empty() || *end != '\0') usage(("bad cap '" + item + "'").c_str());
                o.caps.push_back(cap);
            }
            if (o.caps.empty()) usage("--caps is empty");
        } else if (arg == "--part-caps") {
            if (!part_caps_given) o.part_caps.clear();
            part_caps_given = true;
            std::string change = value();
            if (!change.empty()) o.part_caps.push_back(change);
        } else if (arg == "--config") {
            o.config_json = value();
        } else if (arg == "--clip") {
            if (!clips_given) o.clips_to_report.clear();
            clips_given = true;
            o.clips_to_report.insert(value());
        } else if (!arg.empty() && arg[0] == '-') {
            usage(("unknown option " + arg).c_str());
        } else if (o.corpus.empty()) {
            o.corpus = arg;
        } else {
            usage("more than one corpus directory");
        }
    }
    if (o.corpus.empty()) usage("no corpus directory");
    return o;
}

// "15°" when every part has the same cap, else "torso 15°, others 0°": the
// parts whose cap is not the one most parts use, then that one.
std::string caps_label(const ps::IndexConfig& config) {
    std::array<double, ps::kPartCount> caps{};
    for (int p = 0; p < ps::kPartCount; ++p) caps[p] = config.polar_cap_for(static_cast<ps::Part>(p));
    double shared = caps[0];
    long shared_uses = 0;
    for (double cap : caps) {
        long uses = std::count(caps.begin(), caps.end(), cap);
        if (uses > shared_uses || (uses == shared_uses && cap < shared)) {
            shared = cap;
            shared_uses = uses;
        }
    }
    auto degrees = [](double x) {
        char text[32];
        std::snprintf(text, sizeof text, "%g°", x);
        return std::string(text);
    };
    std::string label;
    for (int p = 0; p < ps::kPartCount; ++p) {
        if (caps[p] == shared) continue;
        label += std::string(ps::part_name(static_cast<ps::Part>(p))) + " " + degrees(caps[p]) + ", ";
    }
    return label.empty() ? degrees(shared) : label + "others " + degrees(shared);
}

// Which part each bone belongs to, for its cap.
std::array<ps::Part, ps::kBoneCount> bone_parts() {
    std::array<ps::Part, ps::kBoneCount> parts{};
    for (int p = 0; p < ps::kPartCount; ++p)
        for (ps::Bone b : ps::part_bones(static_cast<ps::Part>(p))) parts[static_cast<int>(b)] = static_cast<ps::Part>(p);
    return parts;
}

struct PartCounts {
    std::array<long, ps::kPartCount> segments{};
};

struct ClipReport {
    std::string path;
    long frames = 0;
    double frame_time = 0;
    std::vector<long> torso_segments;          // per cap
    std::vector<std::set<ps::PartKey>> torso_keys;  // per cap
};

}  // namespace

int main(int argc, char** argv) {
    Options options = parse_options(argc, argv);

    std::vector<ps::IndexConfig> configs;
    try {
        ps::IndexConfig base = ps::apply_index_config_json(ps::IndexConfig{}, options.config_json);
        for (double cap : options.caps) {
            configs.push_back(ps::apply_index_config_json(base, "{\"polar_cap_deg\": " + std::to_string(cap) + "}"));
        }
        const ps::IndexConfig uncapped = ps::apply_index_config_json(base, R"({"polar_cap_deg": 0})");
        for (const auto& change : options.part_caps) configs.push_back(ps::apply_index_config_json(uncapped, change));
    } catch (const std::exception& e) {
        usage(e.what());
    }
    const std::size_t n = configs.size();
    const auto part_of_bone = bone_parts();

    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(options.corpus))
        if (entry.is_regular_file() && entry.path().extension() == ".bvh") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) usage("no .bvh files under the corpus directory");

    std::vector<PartCounts> counts(n);
    long total_frames = 0, clips = 0, skipped = 0;
    // Bone-frames inside each cap, per bone: how near-vertical the bones are.
    std::vector<std::array<long, ps::kBoneCount>> inside_cap(n);
    std::vector<ClipReport> reports;

    for (const auto& path : files) {
        try {
            ps::FileSource source(path.string());
            ps::BvhReader reader(source, path.string());
            const ps::Skeleton& skeleton = reader.read_header();
            ps::RigMapping mapping = ps::map_rig(skeleton);
            if (!mapping.complete()) {
                std::fprintf(stderr, "skipped (roles not mapped): %s\n", path.c_str());
                ++skipped;
                continue;
            }
            ps::ForwardKinematics kinematics(skeleton);
            std::vector<double> values(static_cast<std::size_t>(skeleton.channel_count));
            std::vector<glm::dvec3> world;

            ClipReport report;
            report.path = path.parent_path().filename().string() + "/" + path.filename().string();
            report.frame_time = reader.motion().frame_time;
            report.torso_segments.assign(n, 0);
            report.torso_keys.assign(n, {});
            bool reported = options.clips_to_report.count(path.stem().string()) > 0;

            std::vector<std::unique_ptr<ps::SegmentBuilder>> builders;
            for (std::size_t c = 0; c < n; ++c) {
                long min_frames = ps::min_segment_frames(configs[c].min_segment_seconds, reader.motion().frame_time);
                builders.push_back(std::make_unique<ps::SegmentBuilder>(min_frames, [&, c](const ps::Segment& s) {
                    ++counts[c].segments[static_cast<int>(s.part)];
                    if (s.part == ps::Part::torso) {
                        ++report.torso_segments[c];
                        report.torso_keys[c].insert(s.key);
                    }
                }));
            }

            ps::BoneFrame features;
            long frame = 0;
            while (reader.next_frame(values.data())) {
                kinematics.solve(values.data(), world);
                features = ps::extract_bone_frame(mapping, world, ps::UpAxis::y,
                                                  frame > 0 ? &features.root_vector : nullptr);
                ps::BoneAngles angles = ps::compute_angles(features, ps::UpAxis::y);
                for (std::size_t c = 0; c < n; ++c) {
                    builders[c]->add_frame(ps::frame_keys(angles, configs[c]));
                    for (int b = 0; b < ps::kBoneCount; ++b) {
                        double cap = configs[c].polar_cap_for(part_of_bone[b]);
                        double phi = angles.vertical_deg[b];
                        if (cap > 0 && (phi < cap || phi > 180 - cap)) ++inside_cap[c][b];
                    }
                }
                ++frame;
            }
            for (auto& builder : builders) builder->finish();
            report.frames = frame;
            total_frames += frame;
            ++clips;
            if (reported) reports.push_back(report);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "skipped (%s): %s\n", e.what(), path.c_str());
            ++skipped;
        }
    }

    std::printf("%ld clips, %ld frames (%ld skipped); cells from %s\n\n", clips, total_frames, skipped,
                options.config_json.c_str());
    std::printf("Segments per 1,000 frames:\n\n");
    std::printf("| polar cap | right_arm | left_arm | right_leg | left_leg | torso | all parts |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (std::size_t c = 0; c < n; ++c) {
        long all = 0;
        std::printf("| %s |", caps_label(configs[c]).c_str());
        for (int p = 0; p < ps::kPartCount; ++p) {
            all += counts[c].segments[p];
            std::printf(" %.1f |", 1000.0 * counts[c].segments[p] / total_frames);
        }
        std::printf(" %.1f |\n", 1000.0 * all / total_frames);
    }

    std::printf("\nShare of bone-frames inside their part's cap (percent):\n\n| polar cap |");
    for (int b = 0; b < ps::kBoneCount; ++b) std::printf(" %s |", ps::bone_name(static_cast<ps::Bone>(b)));
    std::printf("\n|---|");
    for (int b = 0; b < ps::kBoneCount; ++b) std::printf("---|");
    std::printf("\n");
    for (std::size_t c = 0; c < n; ++c) {
        bool any_cap = false;
        for (int p = 0; p < ps::kPartCount; ++p) any_cap = any_cap || configs[c].polar_cap_for(static_cast<ps::Part>(p)) > 0;
        if (!any_cap) continue;
        std::printf("| %s |", caps_label(configs[c]).c_str());
        for (int b = 0; b < ps::kBoneCount; ++b) std::printf(" %.1f |", 100.0 * inside_cap[c][b] / total_frames);
        std::printf("\n");
    }

    if (!reports.empty()) {
        std::printf("\nTorso segments of single takes (segments / distinct keys / mean length in s):\n\n");
        std::printf("| clip | frames |");
        for (std::size_t c = 0; c < n; ++c) std::printf(" cap %s |", caps_label(configs[c]).c_str());
        std::printf("\n|---|---|");
        for (std::size_t c = 0; c < n; ++c) std::printf("---|");
        std::printf("\n");
        for (const auto& r : reports) {
            std::printf("| %s | %ld |", r.path.c_str(), r.frames);
            for (std::size_t c = 0; c < n; ++c) {
                double mean = r.torso_segments[c] ? r.frames * r.frame_time / r.torso_segments[c] : 0.0;
                std::printf(" %ld / %zu / %.2f |", r.torso_segments[c], r.torso_keys[c].size(), mean);
            }
            std::printf("\n");
        }
    }
    return skipped > 0 && clips == 0 ? 1 : 0;
}
