// The whole shared corpus through posesketch-load (with parser threads), once: every clip imported with its announced frame count, every rig
// mapped, rigid bones of constant length, segments tiling every clip per part,
// raw values stored exactly, and a database smaller than the BVH text.
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "features/frame_encoding.h"
#include "features/part_keys.h"
#include "statement.h"
#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;
using posesketch::testing::corpus_dir;

struct CorpusFile {
    std::string path;
    std::string text;
    long header_frames = -1;  // from "Frames:"
    std::size_t first_row = 0;  // offset of the first frame row
};

std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

class CorpusImport : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        if (!testing::have_corpus()) return;
        dir_ = new fs::path(testing::fresh_temp_dir("corpus"));
        const fs::path db = *dir_ / "corpus.db";
        files_ = new std::vector<CorpusFile>();
        for (const auto& entry : fs::recursive_directory_iterator(corpus_dir())) {
            std::string ext = entry.path().extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
            if (!entry.is_regular_file() || ext != ".bvh") continue;
            CorpusFile file;
            file.path = entry.path().string();
            std::ifstream in(entry.path(), std::ios::binary);
            file.text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
            const std::size_t frames = file.text.find("Frames:");
            if (frames != std::string::npos) file.header_frames = std::atol(file.text.c_str() + frames + 7);
            const std::size_t frame_time = file.text.find("Frame Time:");
            if (frame_time != std::string::npos) file.first_row = file.text.find('\n', frame_time) + 1;
            files_->push_back(std::move(file));
        }
        std::sort(files_->begin(), files_->end(), [](const auto& a, const auto& b) { return a.path < b.path; });
        std::string output;
        load_status_ = testing::run_command(quoted(testing::loader_path().string()) + " --quiet --jobs 2 " +
                                                quoted(db.string()) + " " + quoted(corpus_dir().string()),
                                            &output);
        load_output_ = new std::string(output);
        sqlite3_open_v2(db.string().c_str(), &db_, SQLITE_OPEN_READONLY, nullptr);
    }
    static void TearDownTestSuite() {
        if (db_) sqlite3_close(db_);
        db_ = nullptr;
        if (dir_) fs::remove_all(*dir_);
        delete dir_;
        delete files_;
        delete load_output_;
        dir_ = nullptr;
        files_ = nullptr;
        load_output_ = nullptr;
    }
    void SetUp() override {
        POSESKETCH_REQUIRE_CORPUS();
        ASSERT_EQ(load_status_, 0) << *load_output_;
        ASSERT_NE(db_, nullptr);
    }

    static void EveryClipHasTheFrameCountItsHeaderAnnounces();
    static void EveryRigIsMapped();
    static void RigidBonesKeepTheirLength();
    static void SegmentsTileEveryClipPerPart();
    static void StoredValuesAreTheFilesValues();
    static void DatabaseIsSmallerThanTheText();

    static long long number(const std::string& sql) {
        Statement query(db_, sql.c_str());
        return query.step() ? query.column_int64(0) : -1;
    }

    static fs::path* dir_;
    static std::vector<CorpusFile>* files_;
    static std::string* load_output_;
    static int load_status_;
    static sqlite3* db_;
};

fs::path* CorpusImport::dir_ = nullptr;
std::vector<CorpusFile>* CorpusImport::files_ = nullptr;
std::string* CorpusImport::load_output_ = nullptr;
int CorpusImport::load_status_ = -1;
sqlite3* CorpusImport::db_ = nullptr;

void CorpusImport::EveryClipHasTheFrameCountItsHeaderAnnounces() {
    EXPECT_EQ(number("SELECT count(*) FROM clips"), static_cast<long long>(files_->size()));
    Statement clip(db_, "SELECT frame_count, (SELECT count(*) FROM frames f WHERE f.clip_id = c.clip_id), "
                        "(SELECT count(*) FROM frame_vectors v WHERE v.clip_id = c.clip_id) "
                        "FROM clips c WHERE source_path = ?");
    long total = 0;
    for (const auto& file : *files_) {
        clip.bind_text(1, file.path);
        ASSERT_TRUE(clip.step()) << file.path << " was not imported";
        EXPECT_EQ(clip.column_int64(0), file.header_frames) << file.path;
        EXPECT_EQ(clip.column_int64(1), file.header_frames) << file.path;
        EXPECT_EQ(clip.column_int64(2), file.header_frames) << file.path;
        total += file.header_frames;
        clip.reset();
    }
    EXPECT_EQ(number("SELECT count(*) FROM frames"), total);
}

void CorpusImport::EveryRigIsMapped() {
    EXPECT_GE(number("SELECT count(*) FROM skeletons"), 7);
    EXPECT_EQ(number("SELECT count(*) FROM skeletons WHERE NOT indexed"), 0);
    // Fifteen roles in every skeleton.
    EXPECT_EQ(number("SELECT count(*) FROM (SELECT skeleton_id, count(*) n FROM joints, json_each('[\"' || "
                     "replace(role, ',', '\",\"') || '\"]') WHERE role IS NOT NULL GROUP BY skeleton_id) WHERE n != 15"),
              0);
}

// A bone from a joint to its child is rigid: its length never changes. (The
// torso and head may span several joints, whose rotations bend them.)
void CorpusImport::RigidBonesKeepTheirLength() {
    // Per skeleton, which bones join a joint to its own child.
    std::map<std::int64_t, std::array<bool, kBoneCount>> direct;
    Statement joints(db_, "SELECT skeleton_id, joint_index, parent_index, role FROM joints WHERE role IS NOT NULL");
    std::map<std::int64_t, std::map<std::string, std::pair<int, int>>> roles;  // role -> (joint, parent)
    while (joints.step()) {
        std::stringstream names(joints.column_text(3));
        for (std::string role; std::getline(names, role, ',');)
            roles[joints.column_int64(0)][role] = {static_cast<int>(joints.column_int64(1)),
                                                    joints.column_is_null(2) ? -1 : static_cast<int>(joints.column_int64(2))};
    }
    for (auto& [skeleton, by_role] : roles) {
        for (int b = 0; b < kBoneCount; ++b) {
            const auto from = by_role[role_name(bone_from(static_cast<Bone>(b)))];
            const auto to = by_role[role_name(bone_to(static_cast<Bone>(b)))];
            direct[skeleton][b] = to.second == from.first;
        }
        for (int b = 0; b < 8; ++b) EXPECT_TRUE(direct[skeleton][b]) << "skeleton " << skeleton << " bone " << b;
    }

    Statement vectors(db_,
                      "SELECT v.clip_id, c.skeleton_id, v.vectors FROM frame_vectors v JOIN clips c USING (clip_id) "
                      "ORDER BY v.clip_id, v.frame");
    std::int64_t clip = -1, skeleton = 0;
    std::array<double, kBoneCount> low{}, high{};
    long checked_clips = 0;
    auto finish_clip = [&] {
        if (clip < 0) return;
        ++checked_clips;
        for (int b = 0; b < kBoneCount; ++b) {
            if (!direct[skeleton][b]) continue;
            EXPECT_LE(high[b] - low[b], 1e-4 * high[b] + 1e-4)
                << "clip " << clip << " bone " << bone_name(static_cast<Bone>(b)) << ": " << low[b] << " to " << high[b];
        }
    };
    while (vectors.step()) {
        if (vectors.column_int64(0) != clip) {
            finish_clip();
            clip = vectors.column_int64(0);
            skeleton = vectors.column_int64(1);
            low.fill(HUGE_VAL);
            high.fill(-HUGE_VAL);
        }
        const BoneFrame frame = decode_vectors(vectors.column_blob(2), vectors.column_bytes(2));
        for (int b = 0; b < kBoneCount; ++b) {
            const double length = glm::length(glm::dvec3(frame.bones[b]));
            low[b] = std::min(low[b], length);
            high[b] = std::max(high[b], length);
        }
    }
    finish_clip();
    EXPECT_EQ(checked_clips, static_cast<long>(files_->size()));
}

// With no minimum duration, each part's segments cover every frame of the
// clip exactly once, in runs that each keep the frame keys' value.
void CorpusImport::SegmentsTileEveryClipPerPart() {
    EXPECT_EQ(number("SELECT instr(value, '\"min_segment_seconds\":0,') > 0 FROM posesketch_meta "
                     "WHERE key = 'index_config'"),
              1);
    std::map<std::int64_t, long> frame_count;
    Statement clips(db_, "SELECT clip_id, frame_count FROM clips");
    while (clips.step()) frame_count[clips.column_int64(0)] = static_cast<long>(clips.column_int64(1));

    // (clip, part) -> frame -> key, from the segments.
    std::map<std::pair<std::int64_t, int>, std::vector<std::pair<long, long>>> runs;
    std::map<std::pair<std::int64_t, int>, std::vector<PartKey>> keys;
    Statement segments(db_, "SELECT clip_id, part, key, start_frame, end_frame FROM segments ORDER BY clip_id, part, start_frame");
    while (segments.step()) {
        const auto id = std::make_pair(segments.column_int64(0), static_cast<int>(segments.column_int64(1)));
        const long start = static_cast<long>(segments.column_int64(3)), end = static_cast<long>(segments.column_int64(4));
        auto& r = runs[id];
        auto& k = keys[id];
        const long expected_start = r.empty() ? 0 : r.back().second + 1;
        ASSERT_EQ(start, expected_start) << "clip " << id.first << " part " << id.second;
        ASSERT_LE(start, end);
        if (!k.empty()) {
            EXPECT_NE(k.back(), segments.column_int64(2)) << "runs not maximal in clip " << id.first;
        }
        r.push_back({start, end});
        for (long f = start; f <= end; ++f) k.push_back(segments.column_int64(2));
    }
    EXPECT_EQ(runs.size(), frame_count.size() * kPartCount);
    for (const auto& [id, k] : keys) EXPECT_EQ(static_cast<long>(k.size()), frame_count[id.first]) << id.first;

    Statement frame_keys(db_, "SELECT clip_id, frame, right_arm, left_arm, right_leg, left_leg, torso FROM frame_keys");
    long mismatches = 0, frames = 0;
    while (frame_keys.step()) {
        ++frames;
        for (int p = 0; p < kPartCount; ++p) {
            const auto& k = keys[{frame_keys.column_int64(0), p}];
            const long f = static_cast<long>(frame_keys.column_int64(1));
            if (f >= static_cast<long>(k.size()) || k[f] != frame_keys.column_int64(2 + p)) ++mismatches;
        }
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_EQ(frames, number("SELECT count(*) FROM frames"));
}

// The first, middle and last rows of every file read back exactly.
void CorpusImport::StoredValuesAreTheFilesValues() {
    Statement row(db_, "SELECT channels FROM frames WHERE clip_id = (SELECT clip_id FROM clips WHERE source_path = ?) "
                       "AND frame = ?");
    for (const auto& file : *files_) {
        const long n = file.header_frames;
        std::vector<std::string> lines;
        std::istringstream in(file.text.substr(file.first_row));
        for (std::string line; std::getline(in, line);) lines.push_back(line);
        for (long f : {0L, n / 2, n - 1}) {
            ASSERT_LT(f, static_cast<long>(lines.size())) << file.path;
            std::vector<double> expected;
            const char* p = lines[f].c_str();
            for (char* end = nullptr;; p = end) {
                const double v = std::strtod(p, &end);
                if (end == p) break;
                expected.push_back(v);
            }
            row.bind_text(1, file.path).bind(2, static_cast<std::int64_t>(f));
            ASSERT_TRUE(row.step()) << file.path << " frame " << f;
            const auto stored = decode_channels(row.column_blob(0), row.column_bytes(0));
            row.reset();
            ASSERT_EQ(stored.size(), expected.size()) << file.path;
            EXPECT_EQ(std::memcmp(stored.data(), expected.data(), stored.size() * sizeof(double)), 0)
                << file.path << " frame " << f;
        }
    }
}

void CorpusImport::DatabaseIsSmallerThanTheText() {
    double text_bytes = 0;
    for (const auto& file : *files_) text_bytes += static_cast<double>(file.text.size());
    const double frames = static_cast<double>(number("SELECT count(*) FROM frames"));
    const double db_bytes = static_cast<double>(number("PRAGMA page_count") * number("PRAGMA page_size"));
    RecordProperty("database_bytes_per_frame", std::to_string(db_bytes / frames));
    RecordProperty("bvh_text_bytes_per_frame", std::to_string(text_bytes / frames));
    std::printf("database %.0f bytes/frame, BVH text %.0f bytes/frame\n", db_bytes / frames, text_bytes / frames);
    EXPECT_LT(db_bytes, text_bytes);
}

// One test, so that the corpus is imported once however the tests are run
// (ctest starts every test in a process of its own).
TEST_F(CorpusImport, WholeCorpus) {
    {
        SCOPED_TRACE("EveryClipHasTheFrameCountItsHeaderAnnounces");
        EveryClipHasTheFrameCountItsHeaderAnnounces();
    }
    {
        SCOPED_TRACE("EveryRigIsMapped");
        EveryRigIsMapped();
    }
    {
        SCOPED_TRACE("RigidBonesKeepTheirLength");
        RigidBonesKeepTheirLength();
    }
    {
        SCOPED_TRACE("SegmentsTileEveryClipPerPart");
        SegmentsTileEveryClipPerPart();
    }
    {
        SCOPED_TRACE("StoredValuesAreTheFilesValues");
        StoredValuesAreTheFilesValues();
    }
    {
        SCOPED_TRACE("DatabaseIsSmallerThanTheText");
        DatabaseIsSmallerThanTheText();
    }
}

}  // namespace
}  // namespace posesketch
