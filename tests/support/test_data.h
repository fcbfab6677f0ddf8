// Where tests find their data and tools, and how they skip without it.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace posesketch::testing {

// ../shared beside the checkout (POSESKETCH_SHARED_DIR overrides it).
inline std::filesystem::path shared_dir() {
    if (const char* env = std::getenv("POSESKETCH_SHARED_DIR")) return env;
    return POSESKETCH_SHARED_DIR;
}
inline std::filesystem::path corpus_dir() { return shared_dir() / "data" / "bvh"; }
inline bool have_corpus() { return std::filesystem::is_directory(corpus_dir()); }

inline std::filesystem::path build_dir() { return POSESKETCH_BUILD_DIR; }
inline std::filesystem::path source_dir() { return POSESKETCH_SOURCE_DIR; }
inline std::filesystem::path extension_path() { return build_dir() / "posesketch.so"; }
inline std::filesystem::path loader_path() { return build_dir() / "posesketch-load"; }

// A fresh empty directory under the system temp dir, for this test only.
std::filesystem::path fresh_temp_dir(const std::string& tag);

// A file's bytes ("" when it cannot be read).
std::string read_file(const std::filesystem::path& path);

// Runs a shell command, returns its exit status and captures stdout+stderr.
int run_command(const std::string& command, std::string* output);

// What a command that loads posesketch.so into a program of its own (the
// sqlite3 shell, python3) needs in front of it: in a sanitizer build
// (POSESKETCH_SANITIZE) the sanitizer runtime preloaded, so that it comes
// first, and leak checks off (the program's own allocations are not ours);
// nothing otherwise.
std::string extension_host_prefix();

}  // namespace posesketch::testing

// Skips the current test, saying why, when ../shared/data/bvh is absent.
#define POSESKETCH_REQUIRE_CORPUS()                                                        \
    do {                                                                                   \
        if (!::posesketch::testing::have_corpus())                                         \
            GTEST_SKIP() << "shared corpus not found at "                                  \
                         << ::posesketch::testing::corpus_dir()                            \
                         << " (set POSESKETCH_SHARED_DIR); skipping";                      \
    } while (0)
