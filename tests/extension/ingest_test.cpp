// Ingester on real SQLite files: the rows one clip leaves, what a bad file
// leaves (nothing), skipping and replacing by content, unindexed rigs,
// skeleton sharing, and the queued path giving the same tables.
#include "ingest.h"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "database.h"
#include "features/frame_encoding.h"
#include "index_images.h"
#include "features/part_keys.h"
#include "statement.h"
#include "test_clips.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

class Db {
public:
    explicit Db(const fs::path& path) {
        if (sqlite3_open(path.string().c_str(), &db_) != SQLITE_OK) throw std::runtime_error("open failed");
    }
    ~Db() { sqlite3_close(db_); }
    sqlite3* get() const { return db_; }

    // The first column of the first row, as text ("" for none or NULL).
    std::string text(const std::string& sql) const {
        sqlite3_stmt* stmt = nullptr;
        if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK)
            throw std::runtime_error(sql + ": " + sqlite3_errmsg(db_));
        std::string out;
        if (sqlite3_step(stmt) == SQLITE_ROW && sqlite3_column_type(stmt, 0) != SQLITE_NULL)
            out = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
        sqlite3_finalize(stmt);
        return out;
    }
    long long number(const std::string& sql) const { return std::atoll(text(sql).c_str()); }

    // Every row of a query, columns joined by '|', rows by '\n'.
    std::string rows(const std::string& sql) const {
        sqlite3_stmt* stmt = nullptr;
        if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK)
            throw std::runtime_error(sql + ": " + sqlite3_errmsg(db_));
        std::string out;
        while (sqlite3_step(stmt) == SQLITE_ROW) {
            for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
                if (c) out += '|';
                const auto* t = sqlite3_column_text(stmt, c);
                out += t ? reinterpret_cast<const char*>(t) : "NULL";
            }
            out += '\n';
        }
        sqlite3_finalize(stmt);
        return out;
    }

private:
    sqlite3* db_ = nullptr;
};

// Row counts of every table a clip writes to.
std::string table_counts(const Db& db) {
    std::string out;
    for (const char* table : {"clips", "skeletons", "joints", "frames", "frame_vectors", "frame_keys", "segments"})
        out += std::string(table) + "=" + db.text(std::string("SELECT count(*) FROM ") + table) + " ";
    return out;
}

std::string sha256sum(const fs::path& path) {
    std::string output;
    EXPECT_EQ(run_command("sha256sum " + shell_quote(path.string()), &output), 0) << output;
    return output.substr(0, 64);
}

PartKey key_of(int a, int b, int c, int d) { return pack_key({a, b, c, d}); }

class IngestTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fresh_temp_dir("ingest");
        db_ = std::make_unique<Db>(dir_ / "test.db");
    }
    void TearDown() override {
        db_.reset();
        fs::remove_all(dir_);
    }
    fs::path clip(const std::string& name, const ClipSpec& spec) { return write_clip(dir_ / name, spec); }
    IngestResult import(const fs::path& path, const IngestOptions& options = {}) {
        Ingester ingester(db_->get());
        return ingester.ingest_file(path.string(), options);
    }

    fs::path dir_;
    std::unique_ptr<Db> db_;
};

TEST_F(IngestTest, OneClipWritesEveryRow) {
    ClipSpec spec;
    spec.frames = 12;
    const GeneratedClip generated = make_clip(spec);
    const fs::path path = dir_ / "walk.bvh";
    write_text(path, generated.text);

    const IngestResult result = import(path);
    EXPECT_TRUE(result.imported);
    EXPECT_EQ(result.clip_id, 1);
    EXPECT_EQ(result.frame_count, 12);
    EXPECT_TRUE(result.indexed);
    EXPECT_EQ(result.missing_roles, "");

    EXPECT_EQ(db_->rows("SELECT clip_id, name, source_path, byte_size, frame_count, skeleton_id FROM clips"),
              "1|walk|" + path.string() + "|" + std::to_string(fs::file_size(path)) + "|12|1\n");
    EXPECT_EQ(db_->text("SELECT sha256 FROM clips"), sha256sum(path));
    EXPECT_NEAR(std::stod(db_->text("SELECT frame_time FROM clips")), 1.0 / 30.0, 1e-7);
    // 20 joints, 5 End Sites; 6 + 19 * 3 channels.
    EXPECT_EQ(db_->rows("SELECT up_axis, role_overrides, joint_count, channel_count, indexed, missing_roles FROM skeletons"),
              "y|{}|25|63|1|NULL\n");
    EXPECT_EQ(db_->rows("SELECT name, parent_index, role FROM joints WHERE role IS NOT NULL ORDER BY joint_index"),
              "Hips|NULL|pelvis\n"
              "LeftUpLeg|0|left_hip\nLeftLeg|1|left_knee\nLeftFoot|2|left_ankle\n"
              "RightUpLeg|0|right_hip\nRightLeg|6|right_knee\nRightFoot|7|right_ankle\n"
              "Neck|11|neck\nHead|12|head\n"
              "LeftArm|15|left_shoulder\nLeftForeArm|16|left_elbow\nLeftHand|17|left_wrist\n"
              "RightArm|20|right_shoulder\nRightForeArm|21|right_elbow\nRightHand|22|right_wrist\n");
    EXPECT_EQ(db_->rows("SELECT joint_index, name, channels, first_channel FROM joints WHERE joint_index IN (0, 1, 16)"),
              "0|Hips|Xposition Yposition Zposition Zrotation Xrotation Yrotation|0\n"
              "1|LeftUpLeg|Zrotation Xrotation Yrotation|6\n"
              "16|LeftArm|Zrotation Xrotation Yrotation|42\n");
    // End Sites: no name, no channels.
    EXPECT_EQ(db_->rows("SELECT joint_index, name, channels, parent_index FROM joints WHERE name IS NULL ORDER BY joint_index"),
              "5|NULL||4\n10|NULL||9\n14|NULL||13\n19|NULL||18\n24|NULL||23\n");
    EXPECT_EQ(db_->rows("SELECT offset_x, offset_y, offset_z FROM joints WHERE name = 'LeftForeArm'"), "10.0|-20.0|5.0\n");

    EXPECT_EQ(table_counts(*db_), "clips=1 skeletons=1 joints=25 frames=12 frame_vectors=12 frame_keys=12 segments=" +
                                      db_->text("SELECT count(*) FROM segments") + " ");
    // Every stored row reads back as the file's values, bit for bit.
    sqlite3_stmt* stmt = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(db_->get(), "SELECT frame, channels FROM frames ORDER BY frame", -1, &stmt, nullptr),
              SQLITE_OK);
    int frames = 0;
    while (sqlite3_step(stmt) == SQLITE_ROW) {
        const int f = sqlite3_column_int(stmt, 0);
        ASSERT_EQ(f, frames);
        const auto* blob = static_cast<const unsigned char*>(sqlite3_column_blob(stmt, 1));
        EXPECT_NE(blob[0], kChannelsFloat64);  // six significant digits fit a smaller form
        const auto values = decode_channels(blob, sqlite3_column_bytes(stmt, 1));
        ASSERT_EQ(values.size(), generated.values[f].size());
        EXPECT_EQ(std::memcmp(values.data(), generated.values[f].data(), values.size() * sizeof(double)), 0);
        ++frames;
    }
    sqlite3_finalize(stmt);
    EXPECT_EQ(frames, 12);
}

TEST_F(IngestTest, LongValuesAreStoredAsFloat64AndReadBackExactly) {
    ClipSpec spec;
    spec.digits = 12;
    const GeneratedClip generated = make_clip(spec);
    write_text(dir_ / "precise.bvh", generated.text);
    import(dir_ / "precise.bvh");
    EXPECT_EQ(db_->number("SELECT count(*) FROM frames WHERE substr(channels, 1, 1) = x'08'"), spec.frames);
    EXPECT_EQ(db_->number("SELECT length(channels) FROM frames WHERE frame = 3"), 1 + 8 * 63);
    sqlite3_stmt* stmt = nullptr;
    sqlite3_prepare_v2(db_->get(), "SELECT channels FROM frames WHERE frame = 7", -1, &stmt, nullptr);
    ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
    const auto values = decode_channels(sqlite3_column_blob(stmt, 0), sqlite3_column_bytes(stmt, 0));
    sqlite3_finalize(stmt);
    EXPECT_EQ(values, generated.values[7]);
}

TEST_F(IngestTest, RestPoseHasTheHandWorkedVectorsAndKeys) {
    ClipSpec spec;
    spec.frames = 3;
    spec.motion = 0.0;
    import(clip("rest.bvh", spec));
    const std::string expected_keys = std::to_string(key_of(3, 1, 3, 1)) + "|" + std::to_string(key_of(0, 1, 0, 1)) +
                                      "|" + std::to_string(key_of(3, 1, 2, 1)) + "|" +
                                      std::to_string(key_of(0, 1, 1, 1)) + "|" + std::to_string(key_of(0, 0, 3, 0));
    EXPECT_EQ(db_->rows("SELECT DISTINCT right_arm, left_arm, right_leg, left_leg, torso FROM frame_keys"),
              expected_keys + "\n");

    sqlite3_stmt* stmt = nullptr;
    sqlite3_prepare_v2(db_->get(), "SELECT vectors FROM frame_vectors WHERE frame = 1", -1, &stmt, nullptr);
    ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
    const BoneFrame frame = decode_vectors(sqlite3_column_blob(stmt, 0), sqlite3_column_bytes(stmt, 0));
    sqlite3_finalize(stmt);
    EXPECT_EQ(frame.root_vector, glm::vec3(0, 0, 1));
    EXPECT_EQ(frame.bones[0], glm::vec3(-10, -20, 5));  // right upper arm: RightForeArm's offset
    EXPECT_EQ(frame.bones[3], glm::vec3(5, -20, 10));   // left forearm: LeftHand's offset
    EXPECT_EQ(frame.bones[7], glm::vec3(1, -40, -3));   // left shin
    EXPECT_EQ(frame.bones[8], glm::vec3(1, 50, 2));     // torso: Spine + Neck offsets
    EXPECT_EQ(frame.bones[9], glm::vec3(-1, 10, 1));    // head

    // One segment per part covering the whole clip.
    EXPECT_EQ(db_->rows("SELECT part, start_frame, end_frame FROM segments ORDER BY part"),
              "0|0|2\n1|0|2\n2|0|2\n3|0|2\n4|0|2\n");
}

// Each frame's direction cells (segments.directions, read through the plain
// SQL view): hand-worked on the rest pose, where left is +X and up +Y.
TEST_F(IngestTest, RestPoseHasTheHandWorkedDirectionCells) {
    ClipSpec spec;
    spec.frames = 3;
    spec.motion = 0.0;
    import(clip("rest.bvh", spec));
    // right upper arm (-10, -20): atan2 -116.565° = 243.435°; left forearm (5, -20): 284.036°;
    // torso (1, 50): 88.854°; head (-1, 10): 95.711°; a cell is 360/65536°.
    EXPECT_EQ(db_->rows("SELECT bone, cell FROM segment_directions WHERE frame = 1 AND bone IN "
                        "('right_upper_arm', 'left_forearm', 'torso', 'head') ORDER BY bone"),
              "head|17423\nleft_forearm|51707\nright_upper_arm|44315\ntorso|16175\n");
    EXPECT_EQ(db_->rows("SELECT printf('%.4f %.4f %.4f', low_deg, high_deg, middle_deg) FROM segment_directions "
                        "WHERE frame = 1 AND bone = 'torso'"),
              "88.8519 88.8574 88.8547\n");
    EXPECT_EQ(db_->number("SELECT count(*) FROM segment_directions"), 3 * 10);
}

// On a moving clip, every frame's cell holds the direction computed here
// from the stored vectors, without the library's projection.
TEST_F(IngestTest, DirectionCellsHoldEachFramesProjectedBones) {
    ClipSpec spec;
    spec.frames = 40;
    spec.yaw = 30.0;
    import(clip("walk.bvh", spec));
    std::map<long, BoneFrame> frames;
    sqlite3_stmt* stmt = nullptr;
    sqlite3_prepare_v2(db_->get(), "SELECT frame, vectors FROM frame_vectors", -1, &stmt, nullptr);
    while (sqlite3_step(stmt) == SQLITE_ROW)
        frames[sqlite3_column_int64(stmt, 0)] = decode_vectors(sqlite3_column_blob(stmt, 1), sqlite3_column_bytes(stmt, 1));
    sqlite3_finalize(stmt);
    ASSERT_EQ(frames.size(), 40u);
    sqlite3_prepare_v2(db_->get(), "SELECT frame, b.bone, low_deg, high_deg FROM segment_directions AS d "
                                   "JOIN bones AS b ON b.name = d.bone", -1, &stmt, nullptr);
    long rows = 0;
    while (sqlite3_step(stmt) == SQLITE_ROW) {
        const BoneFrame& f = frames.at(sqlite3_column_int64(stmt, 0));
        const int bone = sqlite3_column_int(stmt, 1);
        const double low = sqlite3_column_double(stmt, 2), high = sqlite3_column_double(stmt, 3);
        const double rx = f.root_vector.x, rz = f.root_vector.z;  // horizontal for Y-up
        const double n = std::sqrt(rx * rx + rz * rz);
        const double left_x = rz / n, left_z = -rx / n;  // (0, 1, 0) x r
        const glm::vec3 v = f.bones[bone];
        double angle = std::atan2(double(v.y), v.x * left_x + v.z * left_z) * 180.0 / 3.14159265358979323846;
        if (angle < 0) angle += 360.0;
        EXPECT_LE(low, angle + 1e-9) << "frame " << sqlite3_column_int64(stmt, 0) << " bone " << bone;
        EXPECT_LT(angle, high + 1e-9) << "frame " << sqlite3_column_int64(stmt, 0) << " bone " << bone;
        ++rows;
    }
    sqlite3_finalize(stmt);
    EXPECT_EQ(rows, 40 * 10);
}

TEST_F(IngestTest, KeysFollowTheBodyNotTheWorld) {
    ClipSpec spec;
    spec.frames = 2;
    spec.motion = 0.0;
    spec.yaw = 180.0;
    import(clip("turned.bvh", spec));
    EXPECT_EQ(db_->number("SELECT DISTINCT left_arm FROM frame_keys"), key_of(0, 1, 0, 1));
    EXPECT_EQ(db_->number("SELECT DISTINCT right_leg FROM frame_keys"), key_of(3, 1, 2, 1));
    EXPECT_EQ(db_->number("SELECT DISTINCT torso FROM frame_keys"), key_of(0, 0, 3, 0));
}

TEST_F(IngestTest, BrokenFileLeavesNothingAndNamesPathAndLine) {
    import(clip("good.bvh", {}));
    const std::string before = table_counts(*db_);

    ClipSpec broken;
    broken.frames = 20;
    broken.broken_frame = 13;
    broken.legs = false;  // a skeleton of its own, which must not remain either
    const GeneratedClip generated = make_clip(broken);
    const fs::path path = dir_ / "broken.bvh";
    write_text(path, generated.text);
    try {
        import(path);
        FAIL() << "no error";
    } catch (const IngestError& e) {
        const std::string expected = path.string() + ":" + std::to_string(generated.header_lines + 13 + 1) + ": ";
        EXPECT_EQ(std::string(e.what()).substr(0, expected.size()), expected) << e.what();
        EXPECT_NE(std::string(e.what()).find("1.5x"), std::string::npos) << e.what();
    }
    EXPECT_EQ(table_counts(*db_), before);
    EXPECT_EQ(db_->number("SELECT count(*) FROM clips WHERE name = 'broken'"), 0);

    // The connection is usable afterwards, with no transaction left open.
    EXPECT_TRUE(sqlite3_get_autocommit(db_->get()));
    EXPECT_TRUE(import(clip("after.bvh", ClipSpec{12, 1.0 / 30, 6, 1.0, 5})).imported);
}

TEST_F(IngestTest, MissingFileIsAnErrorNamingIt) {
    try {
        import(dir_ / "nope.bvh");
        FAIL() << "no error";
    } catch (const IngestError& e) {
        EXPECT_EQ(std::string(e.what()).rfind((dir_ / "nope.bvh").string() + ": cannot open", 0), 0u) << e.what();
    }
    EXPECT_EQ(db_->number("SELECT count(*) FROM clips"), 0);
}

TEST_F(IngestTest, SameContentIsSkippedAndReplaceReimportsInPlace) {
    const fs::path a = clip("a.bvh", {});
    EXPECT_TRUE(import(a).imported);
    const std::string once = table_counts(*db_);

    const IngestResult again = import(a);
    EXPECT_FALSE(again.imported);
    EXPECT_EQ(again.clip_id, 1);
    fs::copy_file(a, dir_ / "copy.bvh");
    EXPECT_FALSE(import(dir_ / "copy.bvh").imported);
    EXPECT_EQ(table_counts(*db_), once);

    IngestOptions replace;
    replace.replace = true;
    const IngestResult replaced = import(dir_ / "copy.bvh", replace);
    EXPECT_TRUE(replaced.imported);
    EXPECT_EQ(replaced.clip_id, 1);
    EXPECT_EQ(table_counts(*db_), once);
    EXPECT_EQ(db_->rows("SELECT clip_id, name FROM clips"), "1|copy\n");
}

TEST_F(IngestTest, SameSizeOtherContentIsImported) {
    const GeneratedClip generated = make_clip({});
    std::string other = generated.text;
    // One digit changed in the last row: same size, other content.
    const std::size_t at = other.find_last_of("123456789", other.size() - 2);
    other[at] = other[at] == '1' ? '2' : '1';
    write_text(dir_ / "one.bvh", generated.text);
    write_text(dir_ / "two.bvh", other);
    ASSERT_EQ(fs::file_size(dir_ / "one.bvh"), fs::file_size(dir_ / "two.bvh"));
    EXPECT_TRUE(import(dir_ / "one.bvh").imported);
    const IngestResult second = import(dir_ / "two.bvh");
    EXPECT_TRUE(second.imported);
    EXPECT_EQ(second.clip_id, 2);
    EXPECT_EQ(db_->number("SELECT count(DISTINCT sha256) FROM clips"), 2);
}

TEST_F(IngestTest, UnmappedRigKeepsItsFramesButIsNotIndexed) {
    ClipSpec spec;
    spec.legs = false;
    spec.frames = 7;
    const IngestResult result = import(clip("torso_only.bvh", spec));
    EXPECT_TRUE(result.imported);
    EXPECT_FALSE(result.indexed);
    EXPECT_NE(result.missing_roles.find("left_ankle"), std::string::npos) << result.missing_roles;
    EXPECT_EQ(db_->rows("SELECT indexed, missing_roles FROM skeletons"),
              "0|pelvis,right_hip,right_knee,right_ankle,left_hip,left_knee,left_ankle\n");
    EXPECT_EQ(table_counts(*db_), "clips=1 skeletons=1 joints=15 frames=7 frame_vectors=0 frame_keys=0 segments=0 ");
}

TEST_F(IngestTest, ClipsShareASkeletonPerRigUpAxisAndOverrides) {
    import(clip("a.bvh", ClipSpec{10, 1.0 / 30, 6, 1.0, 1}));
    import(clip("b.bvh", ClipSpec{11, 1.0 / 30, 6, 1.0, 2}));
    EXPECT_EQ(db_->number("SELECT count(*) FROM skeletons"), 1);

    IngestOptions z_up;
    z_up.up = UpAxis::z;
    import(clip("c.bvh", ClipSpec{12, 1.0 / 30, 6, 1.0, 3}), z_up);
    IngestOptions overridden;
    overridden.roles = parse_role_overrides(R"({"left_wrist": "LeftForeArm"})");
    const IngestResult d = import(clip("d.bvh", ClipSpec{13, 1.0 / 30, 6, 1.0, 4}), overridden);
    EXPECT_EQ(db_->rows("SELECT skeleton_id, up_axis, role_overrides FROM skeletons ORDER BY skeleton_id"),
              "1|y|{}\n2|z|{}\n3|y|{\"left_wrist\":\"LeftForeArm\"}\n");
    EXPECT_EQ(db_->rows("SELECT name, role FROM joints WHERE skeleton_id = 3 AND name LIKE 'Left%Arm' ORDER BY joint_index"),
              "LeftArm|left_elbow\nLeftForeArm|left_wrist\n");
    EXPECT_EQ(db_->number("SELECT skeleton_id FROM clips WHERE clip_id = " + std::to_string(d.clip_id)), 3);
}

TEST_F(IngestTest, OverrideNamingNoJointFailsWithThePath) {
    IngestOptions options;
    options.roles = parse_role_overrides(R"({"left_wrist": "LeftPaw"})");
    const fs::path path = clip("a.bvh", {});
    try {
        import(path, options);
        FAIL() << "no error";
    } catch (const IngestError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(path.string() + ": ", 0), 0u) << e.what();
        EXPECT_NE(std::string(e.what()).find("LeftPaw"), std::string::npos) << e.what();
    }
    EXPECT_EQ(table_counts(*db_), "clips=0 skeletons=0 joints=0 frames=0 frame_vectors=0 frame_keys=0 segments=0 ");
}

TEST_F(IngestTest, NameOptionNamesTheClip) {
    IngestOptions options;
    options.name = "take 7";
    import(clip("x.BVH", {}), options);
    import(clip("y.BVH", ClipSpec{10, 1.0 / 30, 6, 1.0, 9}));
    EXPECT_EQ(db_->rows("SELECT name FROM clips ORDER BY clip_id"), "take 7\ny\n");
}

TEST_F(IngestTest, MinimumSegmentDurationDropsShortRuns) {
    ensure_schema(db_->get());
    IndexConfig config;
    config.min_segment_seconds = 0.2;  // 6 frames at 30 fps
    write_index_config(db_->get(), config);
    ClipSpec spec;
    spec.frames = 120;
    import(clip("long.bvh", spec));
    EXPECT_GT(db_->number("SELECT count(*) FROM segments"), 0);
    EXPECT_EQ(db_->number("SELECT count(*) FROM segments WHERE end_frame - start_frame + 1 < 6"), 0);
}

// The writer holds a clip's segments back and writes them sorted, in
// batches of 4096 and 32 rows a statement: a clip of many thousands of
// segments, most batches full and the last ones not, still stores exactly
// the maximal runs of equal keys that its frame_keys rows make, each with one
// direction blob of 4 bytes a frame (worked out here from frame_keys alone).
TEST_F(IngestTest, SegmentsOfALongClipAreTheRunsOfItsFrameKeys) {
    ensure_schema(db_->get());
    IndexConfig config;
    for (auto& part : config.cells)
        for (BoneCells& bone : part) bone = {10.0, 10.0};  // small cells: a new key every few frames
    write_index_config(db_->get(), config);
    ClipSpec spec;
    spec.frames = 6000;
    spec.motion = 2.0;
    import(clip("long.bvh", spec));

    std::string expected;
    long runs = 0;
    for (int part = 0; part < kPartCount; ++part) {
        const char* column[] = {"right_arm", "left_arm", "right_leg", "left_leg", "torso"};
        sqlite3_stmt* stmt = nullptr;
        sqlite3_prepare_v2(db_->get(), (std::string("SELECT frame, ") + column[part] + " FROM frame_keys ORDER BY frame").c_str(),
                           -1, &stmt, nullptr);
        long start = 0, last = -1;
        long long key = -1;
        std::vector<std::string> rows;
        const auto close_run = [&] {
            if (last < 0) return;
            rows.push_back(std::to_string(part) + "|" + std::to_string(key) + "|1|" + std::to_string(start) + "|" +
                           std::to_string(last) + "|" + std::to_string(4 * (last - start + 1)));
        };
        while (sqlite3_step(stmt) == SQLITE_ROW) {
            const long frame = sqlite3_column_int64(stmt, 0);
            const long long k = sqlite3_column_int64(stmt, 1);
            if (last < 0 || k != key) {
                close_run();
                start = frame;
                key = k;
            }
            last = frame;
        }
        close_run();
        sqlite3_finalize(stmt);
        std::sort(rows.begin(), rows.end(), [](const std::string& a, const std::string& b) {
            // part|key|clip|start: numeric order of key, then of start
            const auto field = [](const std::string& r, int i) {
                std::size_t at = 0;
                for (int n = 0; n < i; ++n) at = r.find('|', at) + 1;
                return std::atoll(r.c_str() + at);
            };
            return std::make_pair(field(a, 1), field(a, 3)) < std::make_pair(field(b, 1), field(b, 3));
        });
        for (const std::string& r : rows) expected += r + "\n";
        runs += static_cast<long>(rows.size());
    }
    EXPECT_GT(runs, 2 * 4096 + 32) << "the clip should fill many statements and then some";
    EXPECT_NE(runs % 32, 0) << "the last statement should be short";
    // Compared line by line: a diff of the whole text would take minutes to print.
    const std::string stored = db_->rows("SELECT part, key, clip_id, start_frame, end_frame, length(directions) "
                                         "FROM segments ORDER BY part, key, clip_id, start_frame");
    std::size_t at = 0;
    while (at < stored.size() && at < expected.size() && stored[at] == expected[at]) ++at;
    const std::size_t line = stored.rfind('\n', at) == std::string::npos ? 0 : stored.rfind('\n', at) + 1;
    EXPECT_EQ(stored.size(), expected.size());
    EXPECT_EQ(stored.substr(line, stored.find('\n', line) - line), expected.substr(line, expected.find('\n', line) - line))
        << "first difference, at byte " << at;
}

// Every page a clip's transaction changes reaches the WAL once. A page
// written twice in one transaction is overwritten in its WAL frame, and then
// the commit reads back and checksums every frame after it (on a 60 MB file,
// most of the WAL). Segments written in batches along the clip did that: each
// batch changed the pages of the ones before, gone from the cache by then.
// The cache is made small here, so that the clip's pages leave it early.
TEST_F(IngestTest, ALongClipWritesEachPageToTheWalOnce) {
    // In place of the automatic checkpoints, which would start the WAL over.
    int wal_frames = 0;  // after the last commit
    sqlite3_wal_hook(
        db_->get(),
        [](void* out, sqlite3*, const char*, int frames) {
            *static_cast<int*>(out) = frames;
            return SQLITE_OK;
        },
        &wal_frames);
    ensure_schema(db_->get());  // in WAL mode, 16 KiB pages
    db_->text("PRAGMA cache_size = 64");  // pages, of a quarter of the clip's
    IndexConfig config;
    for (auto& part : config.cells)
        for (BoneCells& bone : part) bone = {10.0, 10.0};  // many segments: more than the batches were
    write_index_config(db_->get(), config);
    rewrite_index_images(db_->get());  // current again, so that the import writes its clip's image only
    ClipSpec spec;
    spec.frames = 6000;
    spec.motion = 2.0;
    const fs::path path = clip("long.bvh", spec);
    const int frames_before = wal_frames;
    int ignored = 0, written = 0;
    sqlite3_db_status(db_->get(), SQLITE_DBSTATUS_CACHE_WRITE, &ignored, &ignored, 1);  // from 0
    import(path);
    sqlite3_db_status(db_->get(), SQLITE_DBSTATUS_CACHE_WRITE, &written, &ignored, 0);
    sqlite3_wal_hook(db_->get(), nullptr, nullptr);

    EXPECT_GT(db_->number("SELECT count(*) FROM segments"), 3 * 4096);
    const int grew = wal_frames - frames_before;
    EXPECT_GT(grew, 250) << "the clip should fill many pages";
    // Not quite none: SQLite balances a full page with its left neighbours,
    // which may have left the cache already (one page in this clip; written
    // in batches, the segments were 150).
    EXPECT_LE(written - grew, grew / 50) << written << " pages written, for " << grew << " frames of the WAL";
}

long long index_stamp(const Db& db) { return db.number("SELECT value FROM posesketch_meta WHERE key = 'index_stamp'"); }

bool main_triggers_on(sqlite3* db) {
    int on = -1;
    sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_TRIGGER, -1, &on);
    return on == 1;
}

// A long clip's segments are written with the triggers off and the stamp
// moved once (ClipWriter::kSegmentsForOneStamp): the stamp still moves on,
// the triggers are on again after, and they still move it for any other
// write; a short clip's rows move it through the triggers, one by one.
TEST_F(IngestTest, ALongClipMovesTheIndexStampOnceAndLeavesTheTriggersOn) {
    ensure_schema(db_->get());
    IndexConfig config;
    for (auto& part : config.cells)
        for (BoneCells& bone : part) bone = {10.0, 10.0};  // a new key every few frames
    write_index_config(db_->get(), config);
    ClipSpec spec;
    spec.frames = 6000;
    spec.motion = 2.0;
    const long long before = index_stamp(*db_);
    import(clip("long.bvh", spec));
    const long long segments = db_->number("SELECT count(*) FROM segments");
    ASSERT_GT(segments, 4096);
    const long long after = index_stamp(*db_);
    EXPECT_GT(after, before);
    EXPECT_LT(after - before, 10) << "moved " << after - before << " times for " << segments << " segments";
    EXPECT_TRUE(main_triggers_on(db_->get()));
    db_->text("DELETE FROM segments WHERE (part, key, start_frame) = (SELECT part, key, start_frame FROM segments LIMIT 1)");
    EXPECT_EQ(index_stamp(*db_), after + 1) << "a row deleted by hand moves the stamp";

    ClipSpec short_spec;
    short_spec.frames = 60;
    short_spec.motion = 2.0;
    short_spec.seed = 3;
    const long long short_before = index_stamp(*db_);
    import(clip("short.bvh", short_spec));
    const long long short_segments = db_->number("SELECT count(*) FROM segments WHERE clip_id = 2");
    ASSERT_GT(short_segments, 5);
    EXPECT_GE(index_stamp(*db_) - short_before, short_segments);
}

// A connection whose user turned the triggers off keeps them off, and the
// long clip still moves the stamp (the rows' triggers would not have).
TEST_F(IngestTest, TriggersTurnedOffByTheUserStayOffAndTheStampStillMoves) {
    ensure_schema(db_->get());
    IndexConfig config;
    for (auto& part : config.cells)
        for (BoneCells& bone : part) bone = {10.0, 10.0};
    write_index_config(db_->get(), config);
    int on = -1;
    sqlite3_db_config(db_->get(), SQLITE_DBCONFIG_ENABLE_TRIGGER, 0, &on);
    ClipSpec spec;
    spec.frames = 6000;
    spec.motion = 2.0;
    const long long before = index_stamp(*db_);
    import(clip("long.bvh", spec));
    ASSERT_GT(db_->number("SELECT count(*) FROM segments"), 4096);
    EXPECT_GT(index_stamp(*db_), before);
    EXPECT_FALSE(main_triggers_on(db_->get()));
}

// A parser thread feeding the writer through a ClipQueue leaves the same
// tables, byte for byte in every row, as parsing on the writer's thread.
TEST_F(IngestTest, QueuedParsingWritesTheSameRows) {
    std::vector<fs::path> paths;
    for (int i = 0; i < 4; ++i) {
        ClipSpec spec;
        spec.frames = 300 + 50 * i;
        spec.seed = i;
        spec.digits = i % 2 ? 6 : 10;
        spec.legs = i != 2;
        paths.push_back(clip("clip" + std::to_string(i) + ".bvh", spec));
    }
    // One clip with warnings: a named End Site and a row more than announced.
    ClipSpec odd{40, 1.0 / 30, 6, 1.0, 7};
    odd.end_site_name = "Toe_end";
    odd.extra_row = true;
    paths.push_back(clip("odd.bvh", odd));
    auto dump = [](const Db& db) {
        std::string out;
        for (const char* sql :
             {"SELECT * FROM clips", "SELECT * FROM skeletons", "SELECT * FROM joints", "SELECT clip_id, frame, hex(channels) FROM frames",
              "SELECT clip_id, frame, hex(vectors) FROM frame_vectors", "SELECT * FROM frame_keys", "SELECT * FROM segments",
              "SELECT * FROM clip_warnings"})
            out += db.rows(sql);
        return out;
    };
    {
        Ingester ingester(db_->get());
        for (const auto& p : paths) ingester.ingest_file(p.string(), {});
    }
    Db queued(dir_ / "queued.db");
    Ingester ingester(queued.get());
    const ClipOptions options = ingester.clip_options({});
    for (const auto& p : paths) {
        ClipQueue queue(64 * 1024);  // small, so that the parser has to wait for the writer
        std::thread parser([&] {
            try {
                FileSource source(p.string());
                process_clip(source, p.string(), options, queue.sink());
            } catch (...) {
                queue.fail(std::current_exception());
            }
        });
        const IngestResult result = ingester.ingest(
            p.string(), {}, [&](const ContentHashCheck& check, EncodedClipSink& sink) { queue.replay(sink, check); });
        parser.join();
        EXPECT_TRUE(result.imported);
    }
    EXPECT_EQ(dump(queued), dump(*db_));
    EXPECT_EQ(db_->number("SELECT count(*) FROM clip_warnings"), 2);
}

// A clip with a named End Site and one frame row too many.
ClipSpec odd_clip() {
    ClipSpec spec;
    spec.frames = 5;
    spec.end_site_name = "LeftToe_end";
    spec.extra_row = true;
    return spec;
}

TEST_F(IngestTest, WarningsAreStoredWithTheClipAndGoWithIt) {
    const int header_lines = make_clip(odd_clip()).header_lines;
    const fs::path path = clip("odd.bvh", odd_clip());
    IngestOptions forced;
    forced.up = UpAxis::z;
    const IngestResult result = import(path, forced);
    EXPECT_TRUE(result.imported);
    EXPECT_EQ(result.frame_count, 5);
    ASSERT_EQ(result.warnings.size(), 3u);
    // The End Site of LeftToeBase is on line 22 of the generated hierarchy.
    EXPECT_EQ(db_->rows("SELECT clip_id, seq, kind, coalesce(line, 'NULL') FROM clip_warnings ORDER BY seq"),
              "1|0|named_end_site|22\n1|1|extra_frame_row|" + std::to_string(header_lines + 6) + "\n1|2|up_axis|NULL\n");
    EXPECT_EQ(db_->text("SELECT message FROM clip_warnings WHERE seq = 1"),
              "one frame row more than the 5 announced by 'Frames:': the 5 announced frames are imported, this row "
              "is ignored");
    EXPECT_EQ(db_->text("SELECT up_axis FROM skeletons"), "z");

    // Skipped (the same content): the stored warnings stay as they were.
    EXPECT_FALSE(import(path).imported);
    EXPECT_EQ(db_->number("SELECT count(*) FROM clip_warnings"), 3);
    // Replaced, detecting the axis: the up-axis warning is gone with the old rows.
    IngestOptions replace;
    replace.replace = true;
    EXPECT_EQ(import(path, replace).warnings.size(), 2u);
    EXPECT_EQ(db_->rows("SELECT clip_id, seq, kind FROM clip_warnings ORDER BY seq"),
              "1|0|named_end_site\n1|1|extra_frame_row\n");
    EXPECT_EQ(db_->text("SELECT group_concat(up_axis) FROM skeletons"), "y");
}

TEST_F(IngestTest, UpAxisIsToldFromTheSkeletonAndStored) {
    ClipSpec spec;
    spec.frames = 30;
    const IngestResult y = import(clip("y.bvh", spec));
    spec.z_up = true;
    const IngestResult z = import(clip("z.bvh", spec));
    EXPECT_TRUE(y.warnings.empty());
    EXPECT_TRUE(z.warnings.empty());
    EXPECT_EQ(db_->rows("SELECT c.name, k.up_axis FROM clips c JOIN skeletons k USING (skeleton_id) ORDER BY clip_id"),
              "y|y\nz|z\n");
    // The Z-up file is the Y-up one turned: the same keys, frame by frame.
    const std::string keys = "SELECT frame, right_arm, left_arm, right_leg, left_leg, torso FROM frame_keys WHERE clip_id = ";
    EXPECT_EQ(db_->rows(keys + std::to_string(z.clip_id)), db_->rows(keys + std::to_string(y.clip_id)));
}

TEST_F(IngestTest, HierarchyPastTheLimitsFailsAtItsLineAndLeavesNothing) {
    const fs::path path = clip("a.bvh", {});
    IngestOptions options;
    options.limits.max_depth = 3;
    try {
        import(path, options);
        FAIL() << "no error";
    } catch (const IngestError& e) {
        // Hips > LeftUpLeg > LeftLeg > LeftFoot > LeftToeBase, opened on line 18.
        EXPECT_EQ(std::string(e.what()), path.string() +
                                             ":18: hierarchy too deep: joint 'LeftToeBase' is 4 levels below ROOT, "
                                             "over the limit of 3 (raise it with the max_depth option, --max-depth)");
    }
    EXPECT_EQ(table_counts(*db_), "clips=0 skeletons=0 joints=0 frames=0 frame_vectors=0 frame_keys=0 segments=0 ");
    // 20 joints and 5 End Sites; the hands' End Sites 6 levels down.
    options.limits = {24, 6};
    EXPECT_THROW(import(path, options), IngestError);
    options.limits = {25, 5};
    EXPECT_THROW(import(path, options), IngestError);
    options.limits = {25, 6};
    EXPECT_TRUE(import(path, options).imported);
}

// Version 3 is version 4 without clip_warnings: an import upgrades it in
// place and keeps every clip.
TEST_F(IngestTest, VersionThreeDatabaseIsUpgradedInPlace) {
    import(clip("a.bvh", {}));
    exec_sql(db_->get(), "DROP TABLE clip_warnings; UPDATE posesketch_meta SET value = 3 WHERE key = 'schema_version'");
    const std::string first_clip =
        "SELECT (SELECT count(*) FROM frames WHERE clip_id = 1) || ' ' || (SELECT count(*) FROM frame_keys WHERE "
        "clip_id = 1) || ' ' || (SELECT count(*) FROM segments WHERE clip_id = 1)";
    const std::string before = db_->text(first_clip);
    const IngestResult odd = import(clip("odd.bvh", odd_clip()));
    EXPECT_TRUE(odd.imported);
    EXPECT_EQ(db_->text("SELECT value FROM posesketch_meta WHERE key = 'schema_version'"), "4");
    EXPECT_EQ(db_->number("SELECT count(*) FROM clips"), 2);
    EXPECT_EQ(db_->number("SELECT count(*) FROM clip_warnings WHERE clip_id = " + std::to_string(odd.clip_id)), 2);
    EXPECT_EQ(db_->text(first_clip), before);
    EXPECT_EQ(before.substr(0, 6), "10 10 ");
}

}  // namespace
}  // namespace posesketch
