// Every input kept for the fuzz targets (tests/fuzz/inputs/<target>/: the
// seeds, and each crash or hang a fuzzer once found, named after it) replayed
// through the targets in the ordinary test suite, so that what was fixed
// stays fixed in every build, sanitized or not. A target that meets a broken
// invariant aborts, which fails the test.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz_targets.h"
#include "test_data.h"

namespace posesketch::fuzz {
namespace {

namespace fs = std::filesystem;

using Target = int (*)(const std::uint8_t*, std::size_t);

struct Named {
    const char* name;
    Target target;
};

const Named kTargets[] = {
    {"bvh_reader", bvh_reader},         {"ingest", ingest},             {"sketch", sketch},
    {"search_options", search_options}, {"index_config", index_config}, {"role_overrides", role_overrides},
    {"index_image", index_image},
};

std::string bytes_of(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int run(Target target, const std::string& input) {
    return target(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
}

class FuzzInputs : public ::testing::TestWithParam<Named> {};

TEST_P(FuzzInputs, ReplayThroughTheTarget) {
    const fs::path dir = testing::source_dir() / "tests" / "fuzz" / "inputs" / GetParam().name;
    ASSERT_TRUE(fs::is_directory(dir)) << dir;
    std::vector<fs::path> inputs;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.is_regular_file()) inputs.push_back(entry.path());
    std::sort(inputs.begin(), inputs.end());
    EXPECT_GE(inputs.size(), 3u);
    for (const fs::path& input : inputs) {
        SCOPED_TRACE(input.filename().string());
        EXPECT_EQ(run(GetParam().target, bytes_of(input)), 0);
    }
}

// Inputs too large to keep as files: the bounds the issue tracker's reports
// broke (100,000 levels of '[', values of a megabyte), through every target.
TEST_P(FuzzInputs, HugeAndDeepInputs) {
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    const std::string big(1 << 20, 'x');
    for (const std::string& input :
         {deep, "{\"a\": " + deep + "}", "{\"" + big + "\": 1}", "{\"head\": \"" + big + "\"}",
          "{\"rank\": \"" + big + "\"}", "HIERARCHY\nROOT " + big + "\n{\n"}) {
        EXPECT_EQ(run(GetParam().target, input), 0);
    }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzInputs, ::testing::ValuesIn(kTargets),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace posesketch::fuzz
