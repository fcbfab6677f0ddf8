#include "corpus.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "base/byte_source.h"
#include "features/kinematics.h"
#include "ingest/clip_pipeline.h"

namespace posesketch::quality {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ',')) {
        if (!field.empty() && field.back() == '\r') field.pop_back();
        fields.push_back(field);
    }
    return fields;
}

// file name -> content, or nothing when the folder has no content labels.
std::map<std::string, std::string> read_content_labels(const fs::path& folder) {
    std::map<std::string, std::string> labels;
    std::ifstream in(folder / "labels.csv");
    if (!in) return labels;
    std::string line;
    if (!std::getline(in, line)) return labels;
    const auto header = split_csv_line(line);
    const auto file_col = std::find(header.begin(), header.end(), "file") - header.begin();
    const auto content_col = std::find(header.begin(), header.end(), "content") - header.begin();
    if (file_col == static_cast<long>(header.size()) || content_col == static_cast<long>(header.size()))
        return labels;
    while (std::getline(in, line)) {
        const auto fields = split_csv_line(line);
        if (static_cast<long>(fields.size()) <= std::max(file_col, content_col)) continue;
        labels[fields[file_col]] = fields[content_col];
    }
    return labels;
}

// Keeps what process_clip hands over, plus the shoulder and hip links, which
// need the joints' world positions: the sink solves the kinematics of each
// row once more for them.
class CorpusSink final : public ClipSink {
public:
    explicit CorpusSink(CorpusClip& clip) : clip_(clip) {}

    void begin_clip(const Skeleton& skeleton, const RigMapping& mapping, const MotionHeader& motion,
                    UpAxis) override {
        mapping_ = mapping;
        clip_.frame_time = motion.frame_time;
        if (mapping.complete()) kinematics_ = std::make_unique<ForwardKinematics>(skeleton);
    }

    void frame(long, const double* values, const BoneFrame* features,
               const std::array<PartKey, kPartCount>* keys) override {
        if (!features || !keys) return;
        kinematics_->solve(values, world_);
        const auto at = [&](Role r) { return world_[mapping_[r]]; };
        DrawablePose pose;
        pose.frame = *features;
        pose.neck_to_right_shoulder = glm::vec3(at(Role::right_shoulder) - at(Role::neck));
        pose.neck_to_left_shoulder = glm::vec3(at(Role::left_shoulder) - at(Role::neck));
        pose.pelvis_to_right_hip = glm::vec3(at(Role::right_hip) - at(Role::pelvis));
        pose.pelvis_to_left_hip = glm::vec3(at(Role::left_hip) - at(Role::pelvis));
        clip_.poses.push_back(pose);
        clip_.keys.push_back(*keys);
    }

    void segment(const Segment& segment) override { clip_.segments.push_back(segment); }

    void end_clip(const ClipSummary& summary) override { clip_.sha256 = summary.sha256; }

private:
    CorpusClip& clip_;
    RigMapping mapping_;
    std::unique_ptr<ForwardKinematics> kinematics_;
    std::vector<glm::dvec3> world_;
};

std::vector<fs::path> sorted_entries(const fs::path& dir, bool folders) {
    std::vector<fs::path> out;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (folders ? entry.is_directory()
                    : (entry.is_regular_file() && entry.path().extension() == ".bvh"))
            out.push_back(entry.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

Corpus load_corpus(const fs::path& root, const IndexConfig& config) {
    if (!fs::is_directory(root))
        throw std::runtime_error("corpus folder " + root.string() + " does not exist");
    Corpus corpus;
    ClipOptions options;
    options.index = config;
    for (const auto& folder : sorted_entries(root, true)) {
        const auto labels = read_content_labels(folder);
        bool any = false;
        for (const auto& file : sorted_entries(folder, false)) {
            CorpusClip clip;
            clip.folder = folder.filename().string();
            clip.name = file.stem().string();
            clip.path = file.string();
            const auto label = labels.find(file.filename().string());
            if (label != labels.end()) clip.content_label = label->second;
            try {
                FileSource source(clip.path);
                CorpusSink sink(clip);
                const ClipSummary summary = process_clip(source, clip.path, options, sink);
                if (!summary.indexed) {
                    ++corpus.skipped_clips;
                    continue;
                }
            } catch (const std::exception& e) {
                throw std::runtime_error(clip.path + ": " + e.what());
            }
            corpus.frame_count += static_cast<long>(clip.poses.size());
            corpus.clips.push_back(std::move(clip));
            any = true;
        }
        if (any) corpus.folders.push_back(folder.filename().string());
    }
    if (corpus.clips.empty())
        throw std::runtime_error("no indexable BVH clip found under " + root.string());
    return corpus;
}

std::vector<std::string> content_labels(const Corpus& corpus) {
    std::vector<std::string> labels;
    labels.reserve(corpus.clips.size());
    for (const auto& clip : corpus.clips) labels.push_back(clip.content_label);
    return labels;
}

}  // namespace posesketch::quality
