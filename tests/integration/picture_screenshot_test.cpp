// A page of pictures made by pose_svg, sketch_svg and motion_svg on the demo
// clips, rendered by a real browser: Debian's chromium, headless, takes a
// screenshot, which is kept in the build tree as the test's artifact
// (build/test-artifacts/pictures.png, beside the page it shows) for a person
// to look at. The test checks that the browser rendered the page to a PNG of
// the window's size; whether an animator can tell the poses apart is for the
// person who looks. scripts/test.sh installs chromium when it is missing.
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "../extension/test_clips.h"
#include "demo_database.h"
#include "sql_connection.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

constexpr int kWidth = 1400, kHeight = 2560;

fs::path chromium() {
    if (const char* env = std::getenv("POSESKETCH_CHROMIUM")) return env;
    return "/usr/bin/chromium";
}

std::uint32_t big_endian(const std::string& bytes, std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes.at(at + i));
    return v;
}

// The side kick drawing of sql/examples/side_kick.sql.
constexpr const char* kSideKick =
    R"({"head":[12,170], "neck":[8,148], "pelvis":[0,100],
        "left_shoulder":[20,140], "left_elbow":[29,115], "left_wrist":[32,134],
        "right_shoulder":[-5,145], "right_elbow":[-14,120], "right_wrist":[-17,139],
        "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8],
        "right_hip":[-10,95], "right_knee":[-52,98], "right_ankle":[-92,104]})";

std::string page(const SqlConnection& db) {
    std::string html =
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>posesketch pictures</title><style>"
        "body{font-family:sans-serif;margin:16px;background:#fff;color:#212529}"
        "h2{font-size:16px;margin:18px 0 6px}table{border-collapse:collapse}"
        "td{padding:4px;vertical-align:middle;font-size:13px}svg{display:block}"
        ".row{display:flex;gap:8px;align-items:flex-start}</style></head><body>\n"
        "<h2>Each demo clip at its middle frame: front, side (from the performer's left), top, turned 45&deg;</h2>"
        "<table>\n";
    for (const auto& row : db.rows("SELECT clip_id, name, frame_count / 2 FROM clips ORDER BY clip_id")) {
        const std::string id = *row[0], frame = *row[2];
        html += "<tr><td>" + *row[1] + "<br>frame " + frame + "</td>";
        for (const char* options : {R"({"size": 150})", R"({"size": 150, "view": "side"})", R"({"size": 150, "view": "top"})",
                                    R"({"size": 150, "view": 45})"})
            html += "<td>" + db.value("SELECT pose_svg(?, ?, ?)", {id, frame, options}) + "</td>";
        html += "</tr>\n";
    }
    html += "</table>\n<h2>A drawing (sketch_svg), the pose it finds first with the drawing laid over it, and the found range"
            " (motion_svg)</h2><div class=\"row\">";
    const SqlRows found = db.rows(
        "SELECT clip_id, best_frame, start_frame, end_frame FROM sketch_search(?) WHERE rank = 1", {kSideKick});
    html += db.value("SELECT sketch_svg(?, '{\"size\": 200}')", {kSideKick});
    html += db.value("SELECT pose_svg(?, ?, json_object('size', 200, 'sketch', json(?)))", {*found[0][0], *found[0][1], kSideKick});
    html += "</div>\n<h2>Strips of five poses: the walk from the side and from the front, the side kick, the bow, "
            "the wave</h2>\n";
    for (const auto& [clip, options] : std::vector<std::pair<std::string, std::string>>{
             {"walking", R"({"size": 160, "view": "side"})"}, {"walking", R"({"size": 160})"},
             {"side_kick", R"({"size": 160})"}, {"bow", R"({"size": 160, "view": "side"})"}, {"wave", R"({"size": 160})"}}) {
        const SqlRows r = db.rows("SELECT clip_id, frame_count - 1 FROM clips WHERE name = ?", {clip});
        html += "<div>" + db.value("SELECT motion_svg(?, 0, ?, ?)", {*r[0][0], *r[0][1], options}) + "</div>\n";
    }
    html += "</body></html>\n";
    return html;
}

TEST(PictureScreenshot, ChromiumRendersAPageOfPictures) {
    if (!fs::exists(chromium()))
        GTEST_SKIP() << chromium() << " is not installed (scripts/test.sh installs Debian's chromium); skipping";
    const fs::path dir = fresh_temp_dir("screenshot");
    const fs::path db_path = make_demo_database(dir);
    ASSERT_FALSE(db_path.empty());
    const fs::path artifacts = build_dir() / "test-artifacts";
    fs::create_directories(artifacts);
    const fs::path html = artifacts / "pictures.html", png = artifacts / "pictures.png";
    {
        const SqlConnection db(db_path, true);
        std::ofstream(html, std::ios::binary) << page(db);
    }
    fs::remove(png);
    // As root chromium needs --no-sandbox; the rest keep it off this machine's closed network.
    const std::string command =
        "timeout 120 " + shell_quote(chromium().string()) +
        " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
        " --disable-component-update --disable-sync --hide-scrollbars --user-data-dir=" +
        shell_quote((dir / "profile").string()) + " --window-size=" + std::to_string(kWidth) + "," + std::to_string(kHeight) +
        " --screenshot=" + shell_quote(png.string()) + " " + shell_quote("file://" + html.string());
    std::string output;
    const int status = run_command(command, &output);
    ASSERT_EQ(status, 0) << command << "\n" << output;
    const std::string bytes = read_file(png);
    ASSERT_GT(bytes.size(), 24u) << output;
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(big_endian(bytes, 16), static_cast<std::uint32_t>(kWidth));   // IHDR width
    EXPECT_EQ(big_endian(bytes, 20), static_cast<std::uint32_t>(kHeight));  // and height
    // A blank page compresses to a few kilobytes; this one holds dozens of figures.
    EXPECT_GT(bytes.size(), 50000u);
    std::printf("screenshot: %s (%zu bytes) of %s\n", png.c_str(), bytes.size(), html.c_str());
    fs::remove_all(dir);
}

}  // namespace
}  // namespace posesketch
