// version() is the version project() sets in CMakeLists.txt, read here from
// that file itself, so that no second copy of it can drift.
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "base/version.h"
#include "test_data.h"

namespace posesketch {
namespace {

TEST(Version, IsTheCMakeProjectVersion) {
    std::ifstream in(testing::source_dir() / "CMakeLists.txt");
    ASSERT_TRUE(in) << testing::source_dir() / "CMakeLists.txt";
    std::stringstream text;
    text << in.rdbuf();
    std::smatch match;
    const std::string cmake = text.str();
    ASSERT_TRUE(std::regex_search(cmake, match, std::regex(R"(project\(posesketch VERSION ([0-9]+\.[0-9]+\.[0-9]+))")));
    EXPECT_EQ(version(), match[1].str());
}

}  // namespace
}  // namespace posesketch
