// The command line of posesketch-load.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bvh/bvh_reader.h"
#include "features/body_frame.h"

namespace posesketch {

struct LoaderOptions {
    std::string database;
    std::vector<std::string> paths;  // files and directories, as given
    bool replace = false;
    int jobs = 1;                    // parser threads; 0 parses on the writer thread
    std::optional<UpAxis> up;        // --up y|z; nullopt (--up auto): told from each skeleton
    BvhLimits limits;                // --max-joints, --max-depth
    std::string roles_file;          // JSON {role: joint name}, empty for none
    std::string reindex_json;        // non-empty: re-index instead of importing
    bool reindex = false;
    // --export DB CLIP_ID [FIRST LAST] OUT: write a clip (or frames FIRST to
    // LAST) as BVH to OUT ("-": standard output) instead of importing.
    bool export_clip = false;
    std::int64_t export_clip_id = 0;
    std::optional<long> export_first, export_last;
    std::string export_path;
    bool quiet = false;
    bool help = false;
    bool version = false;            // --version: print the version and exit
};

// Thrown for a command line that cannot be run; what() says why.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

LoaderOptions parse_loader_options(int argc, const char* const* argv);
const char* loader_usage();

}  // namespace posesketch
