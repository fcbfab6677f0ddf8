#include "base/excerpt.h"

#include <string>

#include <gtest/gtest.h>

namespace posesketch {
namespace {

TEST(Excerpt, KeepsShortPrintableTokens) {
    EXPECT_EQ(quoted_excerpt("Hips"), "'Hips'");
    EXPECT_EQ(quoted_excerpt(""), "''");
    EXPECT_EQ(quoted_excerpt(std::string(40, 'a')), "'" + std::string(40, 'a') + "'");
}

TEST(Excerpt, CutsAfterFortyBytes) {
    EXPECT_EQ(quoted_excerpt(std::string(41, 'a')), "'" + std::string(40, 'a') + "...'");
    EXPECT_EQ(excerpt(std::string(100000000, 'b')).size(), 43u);
}

TEST(Excerpt, WritesOtherBytesAsHex) {
    EXPECT_EQ(quoted_excerpt(std::string("a\0b\x7f\xc3\xa9", 6)), "'a\\x00b\\x7f\\xc3\\xa9'");
}

}  // namespace
}  // namespace posesketch
