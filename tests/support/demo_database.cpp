#include "demo_database.h"

#include <gtest/gtest.h>

#include "test_data.h"

namespace posesketch::testing {

namespace {

std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace

std::filesystem::path make_demo_database(const std::filesystem::path& dir) {
    const std::filesystem::path clips = dir / "clips", db = dir / "demo.db";
    std::string output;
    if (run_command(quoted((build_dir() / "posesketch-demo-clips").string()) + " " + quoted(clips.string()), &output) != 0) {
        ADD_FAILURE() << "posesketch-demo-clips failed: " << output;
        return {};
    }
    if (run_command(quoted(loader_path().string()) + " --quiet " + quoted(db.string()) + " " + quoted(clips.string()),
                    &output) != 0) {
        ADD_FAILURE() << "posesketch-load failed: " << output;
        return {};
    }
    return db;
}

}  // namespace posesketch::testing
