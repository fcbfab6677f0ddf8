// The demo clips (posesketch-demo-clips) imported by posesketch-load into a
// database of a test's own, as scripts/demo.sh makes it: for tests of what
// a user sees on them (pictures, the README's examples).
#pragma once

#include <filesystem>

namespace posesketch::testing {

// Writes the clips under dir/clips and returns dir/demo.db. Fails the
// current test (and returns an empty path) when a program fails.
std::filesystem::path make_demo_database(const std::filesystem::path& dir);

}  // namespace posesketch::testing
