// The translation between SQLite and posesketch (extension/sql_translation.h),
// seen from SQL: every function's JSON argument errors read the same way and
// never carry nlohmann's "[json.exception...]" tags; text arguments are read
// NULL-safe; an error message starts with the function's name.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sql_connection.h"
#include "test_clips.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;
using namespace posesketch::testing;

class SqlTranslation : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fresh_temp_dir("translation");
        db_path_ = dir_ / "t.db";
        SqlConnection db(db_path_);
        const fs::path clip = write_clip(dir_ / "walk.bvh", ClipSpec{20, 1.0 / 30, 6, 1.0, 1});
        EXPECT_EQ(db.value("SELECT bvh_import(?)", {clip.string()}), "1");
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path dir_, db_path_;
};

constexpr const char* kSketch = R"({"pelvis": [0, 0], "neck": [0, 10], "head": [0, 14]})";

TEST_F(SqlTranslation, JsonErrorsOfEveryParserReadOneWayWithoutLibraryTags) {
    SqlConnection db(db_path_);
    struct Case {
        std::string sql;
        std::string starts;  // the whole message starts so
    };
    const std::vector<Case> cases = {
        {"SELECT * FROM sketch_search('{\"pelvis\": [0, 0],')",
         "sketch_search: sketch is not valid JSON: parse error at line 1, column"},
        {"SELECT * FROM sketch_search('{\"pelvis\": [0, 1e999]}')",
         "sketch_search: sketch holds a number out of range (not a finite number): "},
        {std::string("SELECT * FROM sketch_search('") + kSketch + "', '{\"limit\": ')",
         "sketch_search: search options are not valid JSON: parse error at line 1, column"},
        {std::string("SELECT * FROM sketch_search('") + kSketch + "', '{\"limit\": 1e999}')",
         "sketch_search: search options hold a number out of range (not a finite number): "},
        {"SELECT posesketch_reindex('{\"torso\": ')",
         "posesketch_reindex: index config is not valid JSON: parse error at line 1, column"},
        {"SELECT bvh_import('x.bvh', '{\"up\": ')",
         "bvh_import options: the text is not valid JSON: parse error at line 1, column"},
        {"SELECT bvh_import('x.bvh', '{\"roles\": {\"head\": \"a\", \"head\": \"b\"}}')",
         "bvh_import options: the text: the key 'head' is given twice in one object"},
        {"SELECT pose_svg(1, 0, '{\"view\": ')", "pose_svg: options are not valid JSON: parse error at line 1, column"},
    };
    for (const Case& c : cases) {
        const std::string message = db.error(c.sql);
        EXPECT_EQ(message.rfind(c.starts, 0), 0u) << c.sql << "\n  gave: " << message;
        EXPECT_EQ(message.find("[json.exception"), std::string::npos) << c.sql << "\n  gave: " << message;
        EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
    }
}

TEST_F(SqlTranslation, TextArgumentsAreReadNullSafe) {
    SqlConnection db(db_path_);
    // NULL where text is read: an error naming the argument, or the default, never a crash.
    EXPECT_EQ(db.error("SELECT * FROM sketch_search(NULL)"),
              "sketch_search: the sketch is NULL; pass a JSON object of joints");
    EXPECT_EQ(db.error("SELECT bvh_import(NULL)"), "bvh_import: path is NULL");
    EXPECT_EQ(db.value("SELECT posesketch_vertical_deg(NULL, 0, 'y') IS NULL"), "1");
    EXPECT_EQ(db.error("SELECT posesketch_vertical_deg(x'00', 0, NULL)"), "posesketch_vertical_deg: up_axis must be 'y' or 'z'");
    EXPECT_EQ(db.error("SELECT posesketch_vertical_deg(x'00', NULL, 'y')"),
              "posesketch_vertical_deg: bone must be 0..9 or a bone name such as 'right_forearm'");
    // The whole text, a NUL byte included: no bone is named 'torso' NUL 'x'.
    EXPECT_EQ(db.error("SELECT posesketch_vertical_deg(x'00', 'torso' || char(0) || 'x', 'y')"),
              "posesketch_vertical_deg: bone must be 0..9 or a bone name such as 'right_forearm'");
    // A NULL options argument is no options.
    EXPECT_NE(db.value(std::string("SELECT count(*) FROM sketch_search('") + kSketch + "', NULL)"), "");
}

}  // namespace
}  // namespace posesketch
