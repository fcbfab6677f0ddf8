// The README's pictures (docs/pictures/*.svg) are what the picture functions
// make now on the demo clips: sql/examples/pictures.sql run again, in the
// stock sqlite3 shell, writes the same bytes. When the drawing changes on
// purpose, scripts/readme-pictures.sh makes them anew.
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "../extension/test_clips.h"
#include "demo_database.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

TEST(ReadmePictures, AreWhatTheFunctionsMakeOnTheDemoClips) {
    const fs::path dir = fresh_temp_dir("readme-pictures");
    const fs::path db = make_demo_database(dir);
    ASSERT_FALSE(db.empty());
    fs::create_directories(dir / "docs" / "pictures");
    std::string output;
    const int status = run_command("cd " + shell_quote(dir.string()) + " && " + extension_host_prefix() + "sqlite3 -bail " +
                                       shell_quote(db.string()) + " -cmd " + shell_quote(".load " + extension_path().string()) +
                                       " < " + shell_quote((source_dir() / "sql/examples/pictures.sql").string()),
                                   &output);
    ASSERT_EQ(status, 0) << output;
    int pictures = 0;
    for (const auto& made : fs::directory_iterator(dir / "docs" / "pictures")) {
        const fs::path committed = source_dir() / "docs" / "pictures" / made.path().filename();
        ASSERT_TRUE(fs::exists(committed)) << committed << " is missing: run scripts/readme-pictures.sh";
        EXPECT_TRUE(read_file(made.path()) == read_file(committed))
            << committed << " is not what the picture functions make now: run scripts/readme-pictures.sh";
        ++pictures;
    }
    EXPECT_EQ(pictures, 4);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace posesketch
