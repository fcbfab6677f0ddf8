#include "loader_options.h"

#include <charconv>
#include <cstring>

#include "ingest/up_axis_detection.h"

namespace posesketch {

namespace {

constexpr int kMostJobs = 64;

int parse_jobs(const std::string& text) {
    int jobs = -1;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), jobs);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size() || jobs < 0 || jobs > kMostJobs)
        throw UsageError("--jobs: expected a number of parser threads from 0 to " + std::to_string(kMostJobs) +
                         ", got '" + text + "'");
    return jobs;
}

constexpr long kMostLimit = 1000000000;

long parse_limit(const char* option, const std::string& text) {
    long value = -1;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size() || value < 1 || value > kMostLimit)
        throw UsageError(std::string(option) + ": expected a whole number from 1 to " + std::to_string(kMostLimit) +
                         ", got '" + text + "'");
    return value;
}

// A whole number for an --export argument, or a usage error naming it.
long long parse_export_number(const std::string& text, const char* what) {
    long long n = -1;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), n);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size() || n < 0)
        throw UsageError(std::string("--export: ") + what + " must be a whole number, got '" + text + "'");
    return n;
}

void read_export_arguments(const std::vector<std::string>& positional, LoaderOptions& options) {
    if (positional.size() != 3 && positional.size() != 5)
        throw UsageError("--export takes DB CLIP_ID OUT.bvh or DB CLIP_ID FIRST LAST OUT.bvh");
    options.database = positional[0];
    options.export_clip_id = parse_export_number(positional[1], "CLIP_ID");
    if (positional.size() == 5) {
        options.export_first = static_cast<long>(parse_export_number(positional[2], "FIRST"));
        options.export_last = static_cast<long>(parse_export_number(positional[3], "LAST"));
    }
    options.export_path = positional.back();
}

}  // namespace

const char* loader_usage() {
    return "usage: posesketch-load [options] DB PATH...\n"
           "       posesketch-load --reindex JSON DB\n"
           "       posesketch-load --export DB CLIP_ID [FIRST LAST] OUT.bvh\n"
           "Imports BVH files (directories are searched recursively for *.bvh) into the\n"
           "posesketch database DB, creating it if needed. Files already imported (same\n"
           "content) are skipped.\n"
           "  --replace        re-import files whose content is already imported\n"
           "  --jobs N         parse with N threads while one thread writes (default 1;\n"
           "                   0 parses on the writing thread)\n"
           "  --up auto|y|z    the files' up axis; auto (the default) tells it from each\n"
           "                   skeleton, y or z forces it (with a warning where the\n"
           "                   skeleton disagrees)\n"
           "  --roles FILE     JSON {\"role\": \"joint name\"} overriding the rig mapping\n"
           "  --reindex JSON   rebuild the index with new settings, e.g.\n"
           "                   '{\"torso\": {\"vertical_deg\": 30}}' (no files needed)\n"
           "  --max-joints N   refuse a hierarchy of more than N joints, End Sites\n"
           "                   included (default 10000)\n"
           "  --max-depth N    refuse a joint more than N levels below ROOT (default 1000)\n"
           "  --export         write clip CLIP_ID (or its frames FIRST to LAST, 0-based,\n"
           "                   inclusive) as BVH to OUT.bvh, '-' for standard output:\n"
           "                   the hierarchy as imported and the stored values, exactly\n"
           "  --quiet          print only errors\n"
           "  --version        print the version of posesketch and of SQLite, and exit\n"
           "A file accepted with something odd in it is imported and the oddity printed\n"
           "as path:line: warning: ... (stored in the table clip_warnings).\n"
           "Exit status: 0 when every file imported or was skipped, 1 when any failed\n"
           "(each failure is printed as path:line: reason), 2 for a bad command line,\n"
           "3 when the paths given hold no *.bvh file at all.\n";
}

LoaderOptions parse_loader_options(int argc, const char* const* argv) {
    LoaderOptions options;
    std::vector<std::string> positional;
    bool options_done = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        auto value = [&](const char* name) -> std::string {
            if (i + 1 >= argc) throw UsageError(std::string(name) + " needs a value");
            return argv[++i];
        };
        if (options_done || arg.empty() || arg[0] != '-' || arg == "-") {
            positional.push_back(arg);
        } else if (arg == "--") {
            options_done = true;
        } else if (arg == "--help" || arg == "-h") {
            options.help = true;
        } else if (arg == "--version") {
            options.version = true;
        } else if (arg == "--replace") {
            options.replace = true;
        } else if (arg == "--quiet" || arg == "-q") {
            options.quiet = true;
        } else if (arg == "--jobs" || arg == "-j") {
            options.jobs = parse_jobs(value("--jobs"));
        } else if (arg.rfind("--jobs=", 0) == 0) {
            options.jobs = parse_jobs(arg.substr(7));
        } else if (arg == "--up") {
            const std::string up = value("--up");
            if (!parse_up_setting(up, options.up)) throw UsageError("--up: expected auto, y or z, got '" + up + "'");
        } else if (arg == "--max-joints") {
            options.limits.max_joints = parse_limit("--max-joints", value("--max-joints"));
        } else if (arg == "--max-depth") {
            options.limits.max_depth = parse_limit("--max-depth", value("--max-depth"));
        } else if (arg == "--roles") {
            options.roles_file = value("--roles");
        } else if (arg == "--export") {
            options.export_clip = true;
        } else if (arg == "--reindex") {
            options.reindex = true;
            options.reindex_json = value("--reindex");
        } else {
            throw UsageError("unknown option " + arg);
        }
    }
    if (options.help || options.version) return options;
    if (options.export_clip && (options.reindex || options.replace || !options.roles_file.empty()))
        throw UsageError("--export reads a database; it takes no import or --reindex options");
    if (options.export_clip) {
        read_export_arguments(positional, options);
        return options;
    }
    if (positional.empty()) throw UsageError("missing DB");
    options.database = positional.front();
    options.paths.assign(positional.begin() + 1, positional.end());
    if (options.reindex && !options.paths.empty())
        throw UsageError("--reindex rebuilds the index from the database alone; give no files");
    if (!options.reindex && options.paths.empty()) throw UsageError("no files or directories to import");
    return options;
}

}  // namespace posesketch
