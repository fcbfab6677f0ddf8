// The whole BVH corpus held in memory: per clip, every frame's features
// exactly as an import computes them (through process_clip), its part keys and
// segments, and the links a drawing needs. Queries are drawn from it, the
// nearest-neighbour baseline scans it, and the in-process search runs on it.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "features/body_frame.h"
#include "features/index_config.h"
#include "features/part_keys.h"
#include "features/segments.h"
#include "query_generator.h"

namespace posesketch::quality {

struct CorpusClip {
    std::string folder;       // the corpus folder, e.g. "bandai-namco-1"
    std::string name;         // file name without .bvh
    std::string path;
    std::string sha256;       // of the file's bytes, as the clips table stores it
    double frame_time = 0.0;
    UpAxis up = UpAxis::y;
    std::string content_label;  // from the folder's labels.csv; empty when none
    std::vector<DrawablePose> poses;                    // one per frame
    std::vector<std::array<PartKey, kPartCount>> keys;  // one per frame
    std::vector<Segment> segments;
};

struct Corpus {
    std::vector<CorpusClip> clips;  // folders, then files, in name order
    std::vector<std::string> folders;
    long frame_count = 0;
    long skipped_clips = 0;  // clips whose rig lacks a role (not indexed)
};

// Reads every *.bvh file one folder below root (and the folders'
// labels.csv, columns file and content). Throws std::runtime_error naming the
// file on any error.
Corpus load_corpus(const std::filesystem::path& root, const IndexConfig& config);

// The content label of each clip, by corpus index.
std::vector<std::string> content_labels(const Corpus& corpus);

}  // namespace posesketch::quality
