// bvh_export over the whole shared corpus: every clip exported and imported
// into a new database stores the very same rows (channel blobs, vectors,
// keys, segments, joints), ranges have exactly their frames, and a real peer,
// three.js's BVHLoader, reads every exported clip with the same joints and
// frames and poses them where our kinematics does.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../extension/test_clips.h"
#include "bvh/bvh_reader.h"
#include "clip_tables.h"
#include "features/kinematics.h"
#include "sql_connection.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

// three.js where bench/ingest.sh keeps it, the same version.
constexpr const char* kThreeVersion = "0.187.0";

fs::path three_dir() {
    if (const char* env = std::getenv("POSESKETCH_THREE_DIR")) return env;
    return "/tmp/posesketch-bench-node";
}

std::string padded(long n) {
    std::string s = std::to_string(n);
    return std::string(s.size() < 4 ? 4 - s.size() : 0, '0') + s;
}

// The corpus in a fresh database through the loader, and every clip's id.
class CorpusExport : public ::testing::Test {
protected:
    void SetUp() override {
        POSESKETCH_REQUIRE_CORPUS();
        dir_ = fresh_temp_dir("corpus-export");
        source_ = dir_ / "source.db";
        load(source_, corpus_dir());
        SqlConnection db(source_, true);
        for (const auto& row : db.rows("SELECT clip_id FROM clips ORDER BY clip_id")) clips_.push_back(std::stol(*row[0]));
        ASSERT_GT(clips_.size(), 300u);
    }
    void TearDown() override {
        if (!dir_.empty()) fs::remove_all(dir_);
    }

    void load(const fs::path& db, const fs::path& files) {
        std::string output;
        ASSERT_EQ(run_command(shell_quote(loader_path().string()) + " --quiet --jobs 2 " + shell_quote(db.string()) + " " +
                                  shell_quote(files.string()),
                              &output),
                  0)
            << output;
    }

    // Each clip through bvh_export into out/NNNN.bvh (NNNN its clip_id).
    fs::path export_all(const std::string& folder) {
        const fs::path out = dir_ / folder;
        fs::create_directories(out);
        SqlConnection db(source_, true);
        for (long clip : clips_)
            write_text(out / (padded(clip) + ".bvh"), db.value("SELECT bvh_export(?)", {std::to_string(clip)}));
        return out;
    }

    fs::path dir_, source_;
    std::vector<long> clips_;
};

TEST_F(CorpusExport, EveryClipAndRangeImportedAgainStoresTheSameRows) {
    const fs::path out = export_all("whole");
    const fs::path again = dir_ / "again.db";
    load(again, out);
    {
        const SqlConnection a(source_, true), b(again, true);
        // The loader imports the files in name order: clip n is NNNN.bvh.
        ASSERT_EQ(b.value("SELECT count(*) FROM clips"), std::to_string(clips_.size()));
        long frames = 0, negative_zero_clips = 0;
        for (long clip : clips_) {
            SCOPED_TRACE(a.value("SELECT source_path FROM clips WHERE clip_id = ?", {std::to_string(clip)}));
            const std::string id = b.value("SELECT clip_id FROM clips WHERE name = ?", {padded(clip)});
            ASSERT_FALSE(id.empty());
            const ClipTables x = clip_tables(a, clip), y = clip_tables(b, std::stol(id));
            EXPECT_EQ(x.clip, y.clip);
            if (x.skeleton != y.skeleton) {
                // The signature digests the parsed hierarchy, which tells an
                // OFFSET of -0 from 0; SQLite stores the REAL -0.0 as 0, so
                // the joints table and the export say 0. Then, and only then,
                // the new digest is the old hierarchy's with its zeros made +0.
                const std::string path = a.value("SELECT source_path FROM clips WHERE clip_id = ?", {std::to_string(clip)});
                const std::string text = read_file(path);
                MemorySource file(text);
                BvhReader reader(file, path);
                Skeleton skeleton = reader.read_header();
                bool negative_zero = false;
                for (Joint& joint : skeleton.joints)
                    for (int k = 0; k < 3; ++k)
                        if (joint.offset[k] == 0.0) negative_zero |= std::signbit(joint.offset[k]), joint.offset[k] = 0.0;
                EXPECT_TRUE(negative_zero) << x.skeleton << " against " << y.skeleton;
                EXPECT_EQ(y.skeleton.substr(0, 64), skeleton.signature());
                EXPECT_EQ(x.skeleton.substr(64), y.skeleton.substr(64));
                negative_zero_clips += negative_zero;
            }
            EXPECT_EQ(x.joints, y.joints);
            EXPECT_TRUE(x.frames == y.frames) << x.frames.size() << " frames against " << y.frames.size();
            EXPECT_TRUE(x.vectors == y.vectors);
            EXPECT_TRUE(x.keys == y.keys);
            EXPECT_TRUE(x.segments == y.segments) << x.segments.size() << " segments against " << y.segments.size();
            frames += static_cast<long>(x.frames.size());
        }
        EXPECT_EQ(std::to_string(frames), a.value("SELECT count(*) FROM frames"));
        std::printf("%zu clips (%ld frames) exported and imported again: the same rows; %ld of them have an OFFSET "
                    "of -0, written back as 0\n",
                    clips_.size(), frames, negative_zero_clips);
    }

    // Ranges: 40 of them, fixed seed, of one frame to a whole clip.
    std::mt19937 rng(12);
    const fs::path ranges = dir_ / "ranges";
    fs::create_directories(ranges);
    struct Range {
        long clip, first, last;
    };
    std::vector<Range> picked;
    {
        const SqlConnection a(source_, true);
        for (int i = 0; i < 40; ++i) {
            const long clip = clips_[rng() % clips_.size()];
            const long count = std::stol(a.value("SELECT frame_count FROM clips WHERE clip_id = ?", {std::to_string(clip)}));
            long first = static_cast<long>(rng() % count), last = first + static_cast<long>(rng() % 200);
            if (i == 0) first = last = 0;
            if (i == 1) first = 0, last = count - 1;
            last = std::min(last, count - 1);
            picked.push_back({clip, first, last});
            write_text(ranges / (padded(i) + ".bvh"),
                       a.value("SELECT bvh_export(?, ?, ?)", {std::to_string(clip), std::to_string(first), std::to_string(last)}));
        }
    }
    const fs::path range_db = dir_ / "ranges.db";
    load(range_db, ranges);
    const SqlConnection a(source_, true), b(range_db, true);
    for (int i = 0; i < static_cast<int>(picked.size()); ++i) {
        const Range& r = picked[i];
        SCOPED_TRACE("clip " + std::to_string(r.clip) + " frames " + std::to_string(r.first) + " to " + std::to_string(r.last));
        const std::string id = b.value("SELECT clip_id FROM clips WHERE name = ?", {padded(i)});
        ASSERT_FALSE(id.empty());
        EXPECT_EQ(b.value("SELECT frame_count FROM clips WHERE clip_id = ?", {id}), std::to_string(r.last - r.first + 1));
        const ClipTables x = clip_tables(a, r.clip, r.first, r.last), y = clip_tables(b, std::stol(id), 0, r.last - r.first);
        EXPECT_EQ(x.frames.size(), static_cast<std::size_t>(r.last - r.first + 1));
        EXPECT_TRUE(x.frames == y.frames);
        EXPECT_EQ(x.joints, y.joints);
        // The root vector of a range's first frame has no frame before it to
        // fall back on; every corpus hip line gives a direction, so they agree.
        EXPECT_TRUE(x.vectors == y.vectors);
        EXPECT_TRUE(x.keys == y.keys);
    }
}

// npm's three, installed where bench/ingest.sh keeps it when it is missing.
// Returns false (and why) when it cannot be had: no node, or npm could not
// fetch it (no network).
bool have_three(std::string& why) {
    std::string output;
    if (run_command("node --version", &output) != 0) {
        why = "node is not installed: " + output;
        return false;
    }
    const fs::path dir = three_dir();
    const fs::path package = dir / "node_modules" / "three" / "package.json";
    if (fs::exists(package) && read_file(package).find("\"version\": \"" + std::string(kThreeVersion) + "\"") != std::string::npos)
        return true;
    output.clear();
    fs::create_directories(dir);
    const int status = run_command("npm install --prefix " + shell_quote(dir.string()) +
                                       " --no-audit --no-fund --silent three@" + kThreeVersion,
                                   &output);
    if (status != 0 || !fs::exists(package)) {
        why = "npm could not install three@" + std::string(kThreeVersion) + " into " + dir.string() +
              " (is the network unavailable?): " + output;
        return false;
    }
    return true;
}

TEST_F(CorpusExport, ThreeJsReadsEveryExportedClipAndPosesItWhereWeDo) {
    std::string why;
    if (!have_three(why)) GTEST_SKIP() << why;
    const fs::path out = export_all("peer");
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(out)) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    const fs::path report = dir_ / "three.json";
    std::string command = "node " + shell_quote((source_dir() / "tests/integration/threejs_bvh_peer.mjs").string()) +
                          " --three " + shell_quote(three_dir().string()) + " --out " + shell_quote(report.string());
    for (const fs::path& f : files) command += " " + shell_quote(f.string());
    std::string output;
    ASSERT_EQ(run_command(command, &output), 0) << output;
    const nlohmann::json peer = nlohmann::json::parse(read_file(report));
    ASSERT_EQ(peer.size(), files.size());

    double worst = 0;
    std::string worst_at;
    long poses = 0;
    for (const auto& clip : peer) {
        const std::string file = clip.at("file");
        SCOPED_TRACE(file);
        ASSERT_FALSE(clip.contains("error")) << clip.value("error", "");
        const std::string text = read_file(file);
        MemorySource source(text);
        BvhReader reader(source, file);
        const Skeleton skeleton = reader.read_header();
        EXPECT_EQ(clip.at("joints").get<std::size_t>(), skeleton.joints.size());
        EXPECT_EQ(clip.at("frames").get<long>(), reader.motion().frame_count);
        // Our kinematics on the same rows.
        std::vector<std::vector<double>> rows;
        std::vector<double> row(skeleton.channel_count);
        while (reader.next_frame(row.data())) rows.push_back(row);
        ForwardKinematics fk(skeleton);
        std::vector<glm::dvec3> world;
        for (const auto& pose : clip.at("poses")) {
            const long frame = pose.at("frame");
            fk.solve(rows.at(frame).data(), world);
            const auto& p = pose.at("positions");
            ASSERT_EQ(p.size(), 3 * world.size());
            for (std::size_t j = 0; j < world.size(); ++j) {
                const glm::dvec3 theirs(p[3 * j].get<double>(), p[3 * j + 1].get<double>(), p[3 * j + 2].get<double>());
                const double apart = glm::length(theirs - world[j]);
                // three.js keeps its tracks in float32: about 1e-7 of the
                // distance from the origin, and a little more down a chain.
                const double allowed = 1e-4 + 2e-6 * glm::length(world[j]);
                EXPECT_LE(apart, allowed) << "frame " << frame << " joint " << j << " '" << skeleton.joints[j].name << "'";
                if (apart > worst) worst = apart, worst_at = file + " frame " + std::to_string(frame) + " joint " + std::to_string(j);
            }
            ++poses;
        }
    }
    std::printf("three.js BVHLoader read %zu exported clips; %ld poses compared, largest distance from ours %.3g (%s)\n",
                peer.size(), poses, worst, worst_at.c_str());
}

}  // namespace
}  // namespace posesketch
