// sketch_search() on real SQLite database files: against the core search run
// on the same synthetic clips, in joins and the lateral form, every error,
// clips imported from the corpus, and Debian's python3 loading posesketch.so.
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "database.h"
#include "features/body_frame.h"
#include "features/frame_encoding.h"
#include "features/frontal_projection.h"
#include "features/part_keys.h"
#include "features/segments.h"
#include "query/length_fit.h"
#include "query/search.h"
#include "query/shape_score.h"
#include "query/sketch.h"
#include "statement.h"
#include "test_data.h"

extern "C" int sqlite3_posesketch_init(sqlite3* db, char** error, const struct sqlite3_api_routines* api);

namespace posesketch {
namespace {

namespace fs = std::filesystem;

// ---- a database of synthetic clips -------------------------------------------

struct SyntheticClip {
    std::int64_t id = 0;
    std::string name;
    double frame_time = 1.0 / 30.0;
    UpAxis up = UpAxis::y;
    std::vector<BoneFrame> frames;
    std::vector<std::array<PartKey, kPartCount>> keys;
};

glm::dvec3 up_of(UpAxis up) { return up == UpAxis::y ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1); }

// Bone directions that wander and now and then jump, as limbs do.
std::vector<SyntheticClip> make_clips(std::mt19937& rng, int count, const IndexConfig& config) {
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<SyntheticClip> clips;
    std::int64_t id = 3;
    for (int c = 0; c < count; ++c) {
        SyntheticClip clip;
        clip.id = id;
        id += 1 + rng() % 3;
        clip.name = "clip" + std::to_string(clip.id);
        clip.frame_time = c % 2 ? 1.0 / 120.0 : 1.0 / 30.0;
        clip.up = c % 3 == 2 ? UpAxis::z : UpAxis::y;
        const glm::dvec3 up = up_of(clip.up);
        std::array<glm::dvec3, kBoneCount> bones;
        for (auto& b : bones) b = glm::normalize(glm::dvec3(g(rng), g(rng), g(rng)));
        double heading = u(rng) * 6.283;
        const long frames = 20 + rng() % 150;
        for (long f = 0; f < frames; ++f) {
            for (auto& b : bones) {
                if (u(rng) < 0.01) b = glm::dvec3(g(rng), g(rng), g(rng));
                b = glm::normalize(b + 0.08 * glm::dvec3(g(rng), g(rng), g(rng)));
            }
            heading += 0.02 * g(rng);
            const glm::dvec3 front = clip.up == UpAxis::y ? glm::dvec3(std::sin(heading), 0, std::cos(heading))
                                                           : glm::dvec3(std::sin(heading), -std::cos(heading), 0);
            BoneFrame frame{};
            frame.root_vector = glm::vec3(front);
            for (int b = 0; b < kBoneCount; ++b) frame.bones[b] = glm::vec3(bones[b] * 20.0);
            clip.frames.push_back(frame);
            clip.keys.push_back(frame_keys(compute_angles(frame, clip.up), config));
            (void)up;
        }
        clips.push_back(std::move(clip));
    }
    return clips;
}

void write_clips(sqlite3* db, const std::vector<SyntheticClip>& clips, const IndexConfig& config) {
    ensure_schema(db);
    write_index_config(db, config);
    exec_sql(db, "BEGIN");
    exec_sql(db,
             "INSERT INTO skeletons(skeleton_id, signature, up_axis, joint_count, channel_count, indexed) "
             "VALUES (1, 'synthetic', 'y', 16, 48, 1), (2, 'synthetic', 'z', 16, 48, 1)");
    Statement clip_row(db,
                       "INSERT INTO clips(clip_id, name, source_path, sha256, byte_size, frame_count, frame_time, "
                       "skeleton_id) VALUES (?1, ?2, ?2, ?2, 0, ?3, ?4, ?5)");
    Statement vectors(db, "INSERT INTO frame_vectors(clip_id, frame, vectors) VALUES (?1, ?2, ?3)");
    Statement key_row(db, "INSERT INTO frame_keys VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
    Statement segment(db, "INSERT INTO segments VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    for (const auto& c : clips) {
        clip_row.bind(1, c.id).bind_text(2, c.name).bind(3, std::int64_t(c.frames.size()));
        clip_row.bind(4, c.frame_time).bind(5, std::int64_t(c.up == UpAxis::y ? 1 : 2)).run();
        SegmentBuilder builder(min_segment_frames(config.min_segment_seconds, c.frame_time), [&](const Segment& s) {
            segment.bind(1, std::int64_t(s.part)).bind(2, s.key).bind(3, c.id);
            segment.bind(4, std::int64_t(s.start_frame)).bind(5, std::int64_t(s.end_frame));
            std::vector<unsigned char> directions;
            encode_direction_cells(s.directions, directions);
            segment.bind_static_blob(6, directions.data(), directions.size()).run();
        });
        for (std::size_t f = 0; f < c.frames.size(); ++f) {
            unsigned char blob[kVectorBlobSize];
            encode_vectors(c.frames[f], blob);
            vectors.bind(1, c.id).bind(2, std::int64_t(f)).bind_static_blob(3, blob, sizeof blob).run();
            key_row.bind(1, c.id).bind(2, std::int64_t(f));
            for (int p = 0; p < kPartCount; ++p) key_row.bind(3 + p, c.keys[f][p]);
            key_row.run();
            const auto directions = frame_direction_cells(c.frames[f], c.up);
            builder.add_frame(c.keys[f], &directions);
        }
        builder.finish();
    }
    exec_sql(db, "COMMIT");
}

// The same clips for the core search, straight from memory.
class MemoryIndex : public SegmentSource, public FrameSource {
public:
    MemoryIndex(const std::vector<SyntheticClip>& clips, const IndexConfig& config) {
        for (const auto& c : clips) {
            clips_[c.id] = &c;
            SegmentBuilder builder(min_segment_frames(config.min_segment_seconds, c.frame_time),
                                   [&](const Segment& s) {
                                       segments_[{s.part, s.key}].push_back(
                                           {c.id, s.start_frame, s.end_frame, s.key, s.directions});
                                   });
            for (std::size_t f = 0; f < c.keys.size(); ++f) {
                const auto directions = frame_direction_cells(c.frames[f], c.up);
                builder.add_frame(c.keys[f], &directions);
            }
            builder.finish();
        }
    }
    void lookup(Part part, PartKey key, std::vector<ClipInterval>& out) override {
        auto it = segments_.find({part, key});
        if (it != segments_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }
    void frames(std::int64_t clip, long start, long end, std::vector<BoneFrame>& out) override {
        const auto& f = clips_.at(clip)->frames;
        out.insert(out.end(), f.begin() + start, f.begin() + end + 1);
    }
    double frame_time(std::int64_t clip) override { return clips_.at(clip)->frame_time; }
    UpAxis up_axis(std::int64_t clip) override { return clips_.at(clip)->up; }

private:
    std::map<std::int64_t, const SyntheticClip*> clips_;
    std::map<std::pair<Part, PartKey>, std::vector<ClipInterval>> segments_;
};

// ---- sketches -----------------------------------------------------------------

std::string number(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

std::string sketch_json(const std::map<Role, glm::dvec2>& joints) {
    std::string json = "{";
    for (const auto& [role, p] : joints) {
        if (json.size() > 1) json += ", ";
        json += std::string("\"") + role_name(role) + "\": [" + number(p.x) + ", " + number(p.y) + "]";
    }
    return json + "}";
}

// The drawing of a frame seen from the front: each bone projected on the
// body's frontal plane (left, up), chained from the pelvis. Empty when a bone
// points straight at the viewer (it would be drawn with zero length).
std::optional<std::map<Role, glm::dvec2>> drawing_of(const BoneFrame& frame, UpAxis up_axis, double noise_deg,
                                                    std::mt19937& rng) {
    const glm::dvec3 up = up_of(up_axis);
    const glm::dvec3 left = glm::normalize(glm::cross(up, glm::dvec3(frame.root_vector)));
    std::normal_distribution<double> g(0.0, noise_deg * M_PI / 180.0);
    std::map<Role, glm::dvec2> joints;
    joints[Role::pelvis] = {0.0, 0.0};
    auto place = [&](Bone b, Role from) -> bool {
        const glm::dvec3 v(frame.bones[int(b)]);
        glm::dvec2 p(glm::dot(v, left), glm::dot(v, up));
        if (glm::length(p) < 1e-3 * glm::length(v)) return false;
        const double turn = noise_deg > 0 ? g(rng) : 0.0;
        p = glm::dvec2(p.x * std::cos(turn) - p.y * std::sin(turn), p.x * std::sin(turn) + p.y * std::cos(turn));
        joints[bone_to(b)] = joints.at(from) + p;
        return true;
    };
    bool ok = place(Bone::torso, Role::pelvis) && place(Bone::head, Role::neck);
    if (!ok) return std::nullopt;
    joints[Role::right_shoulder] = joints[Role::neck] + glm::dvec2(-3.0, -1.0);
    joints[Role::left_shoulder] = joints[Role::neck] + glm::dvec2(3.0, -1.0);
    joints[Role::right_hip] = glm::dvec2(-2.0, 0.0);
    joints[Role::left_hip] = glm::dvec2(2.0, 0.0);
    for (Bone b : {Bone::right_upper_arm, Bone::right_forearm, Bone::left_upper_arm, Bone::left_forearm,
                   Bone::right_thigh, Bone::right_shin, Bone::left_thigh, Bone::left_shin})
        ok = ok && place(b, bone_from(b));
    if (!ok) return std::nullopt;
    return joints;
}

// ---- SQL helpers ----------------------------------------------------------------

struct Db {
    sqlite3* db = nullptr;
    explicit Db(const fs::path& path) {
        EXPECT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
        char* error = nullptr;
        EXPECT_EQ(sqlite3_posesketch_init(db, &error, nullptr), SQLITE_OK) << (error ? error : "");
        sqlite3_free(error);
    }
    ~Db() {
        // The cached lookup statements must not keep the connection open.
        EXPECT_EQ(sqlite3_close(db), SQLITE_OK) << sqlite3_errmsg(db);
    }
};

using Value = std::optional<std::string>;  // NULL or the text SQLite gives
using Rows = std::vector<std::vector<Value>>;

// Runs a query with text parameters (nullopt binds NULL); on error returns
// no rows and puts the message in *error.
Rows query(sqlite3* db, const std::string& sql, const std::vector<Value>& params = {}, std::string* error = nullptr) {
    Rows rows;
    sqlite3_stmt* stmt = nullptr;
    int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr);
    if (rc == SQLITE_OK) {
        for (std::size_t i = 0; i < params.size(); ++i) {
            if (params[i]) sqlite3_bind_text(stmt, int(i) + 1, params[i]->c_str(), -1, SQLITE_TRANSIENT);
            else sqlite3_bind_null(stmt, int(i) + 1);
        }
        while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
            std::vector<Value> row;
            for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
                if (sqlite3_column_type(stmt, c) == SQLITE_NULL) row.push_back(std::nullopt);
                else row.push_back(std::string(reinterpret_cast<const char*>(sqlite3_column_text(stmt, c))));
            }
            rows.push_back(std::move(row));
        }
        if (rc == SQLITE_DONE) rc = SQLITE_OK;
    }
    if (rc != SQLITE_OK) {
        if (error) *error = sqlite3_errmsg(db);
        else ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db);
        rows.clear();
    }
    sqlite3_finalize(stmt);
    return rows;
}

std::string text(double v) {
    // How SQLite itself renders a REAL as text.
    char* s = sqlite3_mprintf("%!.15g", v);
    std::string out = s;
    sqlite3_free(s);
    return out;
}

// What sketch_search(joints, options) must return: the core search's rows.
Rows expected_rows(const std::string& joints, const std::string& options_json, const IndexConfig& config,
                   MemoryIndex& index) {
    const SearchOptions options = parse_search_options(options_json);
    const Sketch sketch = parse_sketch_json(joints, SketchParseOptions{options.canvas_coordinates});
    Rows rows;
    for (const auto& r : search(sketch, options, config, index, &index)) {
        const double ft = index.frame_time(r.clip_id);
        const long n = r.end_frame - r.start_frame + 1;
        rows.push_back({std::to_string(r.rank), std::to_string(r.clip_id), std::to_string(r.start_frame),
                        std::to_string(r.end_frame), std::to_string(n), text(r.start_frame * ft), text(n * ft),
                        std::to_string(r.matched_parts), r.parts, std::to_string(r.frequency),
                        std::isnan(r.score) ? Value() : Value(text(r.score)), std::to_string(r.best_frame)});
    }
    return rows;
}

const char* kAllColumns =
    "rank, clip_id, start_frame, end_frame, frame_count, start_s, duration_s, matched_parts, parts, frequency, "
    "score, best_frame";

class SketchSearchSql : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = testing::fresh_temp_dir("d-sketch-search");
        path_ = dir_ / "motion.db";
        std::mt19937 rng(4242);
        clips_ = make_clips(rng, 9, config_);
        sqlite3* db = nullptr;
        ASSERT_EQ(sqlite3_open(path_.c_str(), &db), SQLITE_OK);
        write_clips(db, clips_, config_);
        ASSERT_EQ(sqlite3_close(db), SQLITE_OK);
        index_ = std::make_unique<MemoryIndex>(clips_, config_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // Sketches drawn from frames of the data (slightly off), and a few made up.
    std::vector<std::string> sketches(int count, unsigned seed) {
        std::mt19937 rng(seed);
        std::vector<std::string> out;
        std::uniform_real_distribution<double> u(-50.0, 50.0);
        while (static_cast<int>(out.size()) < count) {
            if (out.size() % 4 == 3) {
                std::map<Role, glm::dvec2> joints;
                for (int r = 0; r < kRoleCount; ++r)
                    if (rng() % 5) joints[Role(r)] = {u(rng), u(rng)};
                try {
                    parse_sketch_json(sketch_json(joints));
                } catch (const std::invalid_argument&) {
                    continue;
                }
                out.push_back(sketch_json(joints));
                continue;
            }
            const auto& clip = clips_[rng() % clips_.size()];
            const auto& frame = clip.frames[rng() % clip.frames.size()];
            if (const auto joints = drawing_of(frame, clip.up, 3.0, rng)) out.push_back(sketch_json(*joints));
        }
        return out;
    }

    fs::path dir_, path_;
    IndexConfig config_;
    std::vector<SyntheticClip> clips_;
    std::unique_ptr<MemoryIndex> index_;
};

TEST_F(SketchSearchSql, ReturnsWhatTheCoreSearchReturns) {
    Db db(path_);
    const char* options[] = {"", "{\"limit\": 7}", "{\"rank\": \"paper\"}", "{\"tolerance_deg\": 0, \"limit\": 500}",
                             "{\"min_frames\": 4, \"rank\": \"shape\", \"limit\": 30}"};
    long full = 0, rows_seen = 0;
    int i = 0;
    for (const std::string& joints : sketches(60, 1)) {
        const std::string opts = options[i++ % 5];
        const Rows want = expected_rows(joints, opts, config_, *index_);
        const Rows got = opts.empty()
                             ? query(db.db, std::string("SELECT ") + kAllColumns + " FROM sketch_search(?)", {joints})
                             : query(db.db, std::string("SELECT ") + kAllColumns + " FROM sketch_search(?, ?)",
                                     {joints, opts});
        ASSERT_EQ(got, want) << joints << " " << opts;
        rows_seen += static_cast<long>(got.size());
        for (const auto& r : got) full += r[7] == std::string("5");
    }
    EXPECT_GT(rows_seen, 500);
    EXPECT_GT(full, 100) << "sketches drawn from frames should match whole bodies";
}

TEST_F(SketchSearchSql, CanvasCoordinatesAndHiddenColumns) {
    Db db(path_);
    const std::string up = R"({"pelvis": [0, 0], "neck": [0, 10], "head": [1, 14]})";
    const std::string flipped = R"({"pelvis": [0, 0], "neck": [0, -10], "head": [1, -14]})";
    EXPECT_EQ(query(db.db, "SELECT rank, clip_id, start_frame FROM sketch_search(?)", {up}),
              query(db.db, "SELECT rank, clip_id, start_frame FROM sketch_search(?, '{\"y_down\": true}')", {flipped}));
    const Rows hidden = query(db.db, "SELECT joints_json, options FROM sketch_search(?, '{\"limit\": 1}')", {up});
    ASSERT_EQ(hidden.size(), 1u);
    EXPECT_EQ(hidden[0][0], Value(up));
    EXPECT_EQ(hidden[0][1], Value("{\"limit\": 1}"));
    // The same through WHERE on the hidden columns.
    EXPECT_EQ(query(db.db, "SELECT rank FROM sketch_search WHERE joints_json = ?", {up}),
              query(db.db, "SELECT rank FROM sketch_search(?)", {up}));
    // NULL sketch: an error naming it, never an empty answer; NULL options: the defaults.
    std::string null_error;
    EXPECT_TRUE(query(db.db, "SELECT * FROM sketch_search(NULL)", {}, &null_error).empty());
    EXPECT_NE(null_error.find("sketch_search: the sketch is NULL"), std::string::npos) << null_error;
    EXPECT_EQ(query(db.db, "SELECT rank, clip_id FROM sketch_search(?, NULL)", {up}),
              query(db.db, "SELECT rank, clip_id FROM sketch_search(?)", {up}));
}

TEST_F(SketchSearchSql, JoinsWithMetadata) {
    Db db(path_);
    query(db.db, "CREATE TABLE clip_tags(clip_id INTEGER, tag TEXT)");
    for (const auto& c : clips_)
        query(db.db, "INSERT INTO clip_tags VALUES (?, ?)", {std::to_string(c.id), c.id % 2 ? "odd" : "even"});
    for (const std::string& joints : sketches(8, 2)) {
        const Rows all = query(db.db, "SELECT s.rank, s.clip_id, c.name FROM sketch_search(?) AS s "
                                      "JOIN clips AS c USING (clip_id) ORDER BY s.rank", {joints});
        const Rows plain = query(db.db, "SELECT rank, clip_id FROM sketch_search(?)", {joints});
        ASSERT_EQ(all.size(), plain.size());
        for (std::size_t i = 0; i < all.size(); ++i) {
            EXPECT_EQ(all[i][0], plain[i][0]);
            EXPECT_EQ(all[i][2], Value("clip" + *all[i][1]));
        }
        // Metadata written first in FROM: the same rows, whichever loop the planner puts outside.
        const Rows odd = query(db.db, "SELECT s.rank, s.clip_id FROM clip_tags AS t JOIN sketch_search(?) AS s "
                                      "ON s.clip_id = t.clip_id WHERE t.tag = 'odd' ORDER BY s.rank", {joints});
        Rows expected;
        for (const auto& r : plain)
            if (std::stol(*r[1]) % 2) expected.push_back(r);
        EXPECT_EQ(odd, expected) << joints;
    }
}

TEST_F(SketchSearchSql, LateralFormOverATableOfSketches) {
    Db db(path_);
    query(db.db, "CREATE TABLE sketches(id INTEGER PRIMARY KEY, joints TEXT, options TEXT)");
    const auto drawn = sketches(6, 3);
    for (std::size_t i = 0; i < drawn.size(); ++i)
        query(db.db, "INSERT INTO sketches VALUES (?, ?, ?)",
              {std::to_string(i + 1), drawn[i], i % 2 ? Value("{\"limit\": 5}") : Value()});
    Rows expected;
    for (std::size_t i = 0; i < drawn.size(); ++i)
        for (auto& r : query(db.db, "SELECT rank, clip_id, start_frame FROM sketch_search(?, ?)",
                             {drawn[i], i % 2 ? Value("{\"limit\": 5}") : Value()})) {
            r.insert(r.begin(), std::to_string(i + 1));
            expected.push_back(r);
        }
    ASSERT_GT(expected.size(), 10u);
    EXPECT_EQ(query(db.db, "SELECT q.id, s.rank, s.clip_id, s.start_frame FROM sketches AS q, "
                           "sketch_search(q.joints, q.options) AS s ORDER BY q.id, s.rank"),
              expected);
    // Written the other way round, the planner has to put sketches first.
    EXPECT_EQ(query(db.db, "SELECT q.id, s.rank, s.clip_id, s.start_frame FROM sketch_search(q.joints, q.options) "
                           "AS s, sketches AS q ORDER BY q.id, s.rank"),
              expected);
    // Two searches in one statement share the connection's lookup statements.
    const Rows pairs = query(db.db, "SELECT a.rank, b.rank FROM sketch_search(?1) AS a "
                                    "JOIN sketch_search(?2) AS b USING (clip_id, start_frame, end_frame)",
                             {drawn[0], drawn[0]});
    for (const auto& p : pairs) EXPECT_EQ(p[0], p[1]);
    EXPECT_FALSE(pairs.empty());
}

TEST_F(SketchSearchSql, PlanConsumesOrderByRank) {
    Db db(path_);
    const std::string joints = sketches(1, 4)[0];
    std::string plan;
    for (const auto& r : query(db.db, "EXPLAIN QUERY PLAN SELECT * FROM sketch_search(?) ORDER BY rank", {joints}))
        plan += *r.back() + "\n";
    EXPECT_EQ(plan.find("TEMP B-TREE"), std::string::npos) << plan;
    const Rows ordered = query(db.db, "SELECT rank FROM sketch_search(?) ORDER BY rank", {joints});
    for (std::size_t i = 0; i < ordered.size(); ++i) EXPECT_EQ(ordered[i][0], Value(std::to_string(i + 1)));
}

TEST_F(SketchSearchSql, UsesTheSettingsTheIndexWasBuiltWith) {
    Db db(path_);
    ASSERT_FALSE(query(db.db, "SELECT posesketch_reindex('{\"torso\": {\"vertical_deg\": 30}, "
                              "\"polar_cap_deg\": 10}')")
                     .empty());
    IndexConfig rebuilt = apply_index_config_json(config_, R"({"torso": {"vertical_deg": 30}, "polar_cap_deg": 10})");
    for (auto& c : clips_)
        for (std::size_t f = 0; f < c.frames.size(); ++f)
            c.keys[f] = frame_keys(compute_angles(c.frames[f], c.up), rebuilt);
    MemoryIndex index(clips_, rebuilt);
    for (const std::string& joints : sketches(10, 5))
        ASSERT_EQ(query(db.db, std::string("SELECT ") + kAllColumns + " FROM sketch_search(?)", {joints}),
                  expected_rows(joints, "", rebuilt, index))
            << joints;
}

std::string error_of(sqlite3* db, const std::string& sql, const std::vector<Value>& params = {}) {
    std::string error;
    query(db, sql, params, &error);
    return error;
}

TEST_F(SketchSearchSql, ErrorsNameTheProblem) {
    Db db(path_);
    const std::string torso = R"({"pelvis": [0, 0], "neck": [0, 10], "head": [1, 14]})";
    const std::vector<std::pair<std::string, std::string>> sketch_errors = {
        {"{\"pelvis\": [0, 0],", "sketch_search: sketch is not valid JSON: parse error at line 1, column"},
        {"[1, 2]", "sketch_search: sketch must be a JSON object"},
        {R"({"pelvis": [0, 0], "neck": [0, 10], "head": [1, 14], "tail": [0, -3]})",
         "sketch_search: unknown joint name 'tail'"},
        {R"({"pelvis": [0, 0], "neck": [0], "head": [1, 14]})", "sketch joint 'neck' must be [x, y]"},
        {R"({"pelvis": [0, "a"], "neck": [0, 10], "head": [1, 14]})", "joint 'pelvis': y must be a finite number"},
        {R"({"pelvis": [0, 0], "neck": [0, 1e400], "head": [1, 14]})", "not a finite number"},
        {R"({"pelvis": [0, 0], "neck": [0, 0], "head": [1, 14]})", "bone 'torso' has zero length"},
        {R"({"pelvis": [0, 0], "neck": [0, 10]})", "sketch has nothing to match"},
    };
    for (const auto& [joints, message] : sketch_errors)
        EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search(?)", {joints}).find(message), std::string::npos)
            << joints << " -> " << error_of(db.db, "SELECT * FROM sketch_search(?)", {joints});
    const std::vector<std::pair<std::string, std::string>> option_errors = {
        {"{\"limit\": 0}", "sketch_search: search option 'limit' must be a whole number in [1, 100000], got 0"},
        {"{\"colour\": 1}", "sketch_search: unknown search option 'colour'"},
        {"{\"rank\": \"fast\"}", "'rank' must be \"paper\" or \"shape\""},
        {"{\"tolerance_deg\": 90}", "'tolerance_deg' must be a number of degrees in [0, 45]"},
        {"limit=3", "sketch_search: search options are not valid JSON"},
    };
    for (const auto& [options, message] : option_errors)
        EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search(?, ?)", {torso, options}).find(message),
                  std::string::npos)
            << options << " -> " << error_of(db.db, "SELECT * FROM sketch_search(?, ?)", {torso, options});
    EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search").find("the sketch argument is missing"),
              std::string::npos);
    EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search(12)").find("must be a JSON object mapping joint names to [x, y], got a number"),
              std::string::npos);
    // A sketch that stands for too many keys under very fine cells.
    query(db.db, "SELECT posesketch_reindex('{\"all\": {\"horizontal_deg\": 1, \"vertical_deg\": 1}}')");
    EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search(?, '{\"tolerance_deg\": 45}')", {torso})
                  .find("candidate keys"),
              std::string::npos);
}

// The segments are held in memory per connection: a search after any change
// to them (another connection's commit, this connection's open transaction,
// its rollback) returns what the core search over the changed clips returns.
TEST_F(SketchSearchSql, SeesEveryChangeToTheSegments) {
    Db db(path_), other(path_);
    const auto drawn = sketches(8, 11);
    const std::string columns = std::string("SELECT ") + kAllColumns + " FROM sketch_search(?, '{\"limit\": 1000}')";
    auto expect_clips = [&](const std::vector<std::int64_t>& gone, const std::string& context) {
        std::vector<SyntheticClip> kept;
        for (const auto& c : clips_)
            if (std::find(gone.begin(), gone.end(), c.id) == gone.end()) kept.push_back(c);
        MemoryIndex index(kept, config_);
        for (const auto& joints : drawn)
            ASSERT_EQ(query(db.db, columns, {joints}), expected_rows(joints, "{\"limit\": 1000}", config_, index))
                << context << " " << joints;
    };
    expect_clips({}, "at first");
    const std::int64_t a = clips_[1].id, b = clips_[4].id;
    query(other.db, "DELETE FROM segments WHERE clip_id = " + std::to_string(a));
    expect_clips({a}, "after another connection's delete");
    query(db.db, "BEGIN");
    query(db.db, "DELETE FROM segments WHERE clip_id = " + std::to_string(b));
    expect_clips({a, b}, "inside this connection's transaction");
    query(db.db, "ROLLBACK");
    expect_clips({a}, "after the rollback");
}

// Score and best_frame of paper-ranked rows are computed when read, alone or
// in any order, and are the core search's.
TEST_F(SketchSearchSql, ScoresReadOnDemandAreTheCoreSearchs) {
    Db db(path_);
    for (const std::string& joints : sketches(12, 21)) {
        const std::string paper = "{\"rank\": \"paper\"}";
        const Rows want = expected_rows(joints, paper, config_, *index_);
        const Rows got = query(db.db, "SELECT best_frame, score, rank FROM sketch_search(?, ?)", {joints, paper});
        ASSERT_EQ(got.size(), want.size());
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_EQ(got[i][0], want[i][11]) << joints << " row " << i;
            EXPECT_EQ(got[i][1], want[i][10]) << joints << " row " << i;
            EXPECT_EQ(got[i][2], want[i][0]);
        }
        const Rows plain =
            query(db.db, "SELECT rank, clip_id, start_frame, end_frame FROM sketch_search(?, ?)", {joints, paper});
        ASSERT_EQ(plain.size(), want.size());
        for (std::size_t i = 0; i < plain.size(); ++i)
            EXPECT_EQ(plain[i], (std::vector<Value>{want[i][0], want[i][1], want[i][2], want[i][3]}));
    }
}

// A score can be checked in plain SQL: it is the mean, over the drawn bones,
// of the angle between the drawn bone and the middle of its cell on
// best_frame, as the view segment_directions shows them (90° for no direction).
TEST_F(SketchSearchSql, ScoresAreTheMeanAngleToTheCellMiddlesTheViewShows) {
    Db db(path_);
    constexpr double kPi = 3.14159265358979323846;
    long checked = 0;
    for (const std::string& joints : sketches(16, 33)) {
        const Sketch sketch = parse_sketch_json(joints);
        const Rows got = query(db.db,
                               "SELECT clip_id, best_frame, score FROM sketch_search(?, "
                               "'{\"limit\": 10, \"length_weight_deg\": 0}')",
                               {joints});
        for (const auto& row : got) {
            const Rows cells = query(db.db,
                                     "SELECT b.bone, d.middle_deg FROM segment_directions AS d "
                                     "JOIN bones AS b ON b.name = d.bone WHERE d.clip_id = ? AND d.frame = ?",
                                     {*row[0], *row[1]});
            ASSERT_EQ(cells.size(), std::size_t(kBoneCount)) << "clip " << *row[0] << " frame " << *row[1];
            double sum = 0.0;
            int drawn = 0;
            for (const auto& cell : cells) {
                const auto d = sketch.bone(Bone(std::stoi(*cell[0])));
                if (!d) continue;
                const double drawn_deg = std::atan2(d->y, d->x) * 180.0 / kPi;
                sum += cell[1] ? std::fabs(std::remainder(drawn_deg - std::stod(*cell[1]), 360.0)) : 90.0;
                ++drawn;
            }
            ASSERT_GT(drawn, 0);
            EXPECT_NEAR(std::stod(*row[2]), sum / drawn, 1e-6) << joints << " clip " << *row[0] << " frame " << *row[1];
            ++checked;
        }
    }
    EXPECT_GT(checked, 80);
}

TEST_F(SketchSearchSql, MissingTableIsAnErrorUntilItIsBack) {
    Db db(path_);
    const std::string joints = sketches(1, 7)[0];
    const Rows before = query(db.db, "SELECT rank, clip_id, start_frame FROM sketch_search(?)", {joints});
    ASSERT_FALSE(before.empty());
    Db other(path_);  // a fresh connection, whose statements are not prepared yet
    query(other.db, "ALTER TABLE frame_vectors RENAME TO frame_vectors_away");
    EXPECT_NE(error_of(other.db, "SELECT * FROM sketch_search(?)", {joints}).find("frame_vectors"), std::string::npos);
    query(other.db, "ALTER TABLE frame_vectors_away RENAME TO frame_vectors");
    EXPECT_EQ(query(other.db, "SELECT rank, clip_id, start_frame FROM sketch_search(?)", {joints}), before);
}

// A tampered table gives an SQL error naming what is inconsistent, never a
// wrong answer or undefined behaviour (the sanitizer build runs this too);
// once the row is put right, the search answers as before.
TEST_F(SketchSearchSql, TamperedTablesAreErrorsNamingTheInconsistency) {
    Db db(path_);
    const std::string joints = sketches(1, 7)[0];
    const std::string search = "SELECT rank, clip_id, start_frame, score FROM sketch_search(?)";
    const Rows before = query(db.db, search, {joints});
    ASSERT_FALSE(before.empty());
    const std::string clip = std::to_string(clips_[2].id);
    const std::pair<std::string, std::string> cases[] = {
        {"UPDATE segments SET end_frame = 2147483647 WHERE clip_id = " + clip + " AND part = 1",
         "sketch_search: index is inconsistent: a left_arm segment of clip " + clip + " has frames"},
        {"UPDATE segments SET start_frame = -9223372036854775808 WHERE (part, key, clip_id, start_frame) IN "
         "(SELECT part, key, clip_id, start_frame FROM segments WHERE clip_id = " + clip + " AND part = 0 LIMIT 1)",
         "sketch_search: index is inconsistent: a right_arm segment of clip " + clip + " has frames -9223372036854775808.."},
        {"UPDATE segments SET directions = x'01' WHERE clip_id = " + clip, "bytes of directions, not"},
        {"UPDATE clips SET frame_time = -1", "has frame_time -1.000000 (a positive number of seconds)"},
        {"UPDATE frame_vectors SET vectors = x'0000807f' || substr(vectors, 5)", "vector blob: float 0 is not finite"},
    };
    for (const auto& [tamper, message] : cases) {
        query(db.db, "SAVEPOINT tamper");
        // The vectors are read only for the clips the index holds no cells of,
        // as when short segments are left out.
        const bool vectors = tamper.find("frame_vectors") != std::string::npos;
        if (vectors) query(db.db, "SELECT posesketch_reindex('{\"min_segment_seconds\": 0.5}')");
        query(db.db, tamper);
        const std::string error = error_of(db.db, vectors ? "SELECT * FROM sketch_search(?, '{\"limit\": 100000}')" : search.c_str(),
                                           {joints});
        EXPECT_NE(error.find(message), std::string::npos) << tamper << ": " << error;
        query(db.db, "ROLLBACK TO tamper");
        query(db.db, "RELEASE tamper");
        EXPECT_EQ(query(db.db, search, {joints}), before) << "after " << tamper;
    }
}

TEST(SketchSearchSqlNoSchema, ErrorInADatabaseWithoutPosesketchTables) {
    const fs::path dir = testing::fresh_temp_dir("d-sketch-search-empty");
    {
        Db db(dir / "empty.db");
        const std::string m = error_of(db.db, "SELECT * FROM sketch_search(?)",
                                       {R"({"pelvis": [0, 0], "neck": [0, 10], "head": [1, 14]})"});
        EXPECT_NE(m.find("sketch_search: no posesketch schema in this database"), std::string::npos) << m;
    }
    fs::remove_all(dir);
}

// ---- filters, mirror, views, what the drawing leaves out --------------------------

// The rows of a search but its rank, in rank order.
Rows without_rank(Rows rows) {
    for (auto& r : rows) r.erase(r.begin());
    return rows;
}

// A constraint on clip_id is applied while searching: `limit` counts only the
// allowed clips, and the rows are those of an unlimited search filtered to
// them, in the same order, cut at the limit.
TEST_F(SketchSearchSql, ClipIdFilterMatchesFilteringAnUnlimitedSearch) {
    Db db(path_);
    query(db.db, "CREATE TABLE my_takes(clip_id INTEGER PRIMARY KEY, keep INTEGER)");
    std::vector<std::int64_t> allowed;
    for (std::size_t i = 0; i < clips_.size(); ++i) {
        const bool keep = i % 3 == 1;
        if (keep) allowed.push_back(clips_[i].id);
        query(db.db, "INSERT INTO my_takes VALUES (?, ?)", {std::to_string(clips_[i].id), keep ? "1" : "0"});
    }
    ASSERT_EQ(allowed.size(), 3u);
    const std::string columns = "rank, clip_id, start_frame, end_frame, matched_parts, parts, frequency, score, best_frame";
    struct Case {
        std::string options, unlimited;
        long limit;
    };
    const std::vector<Case> cases = {
        {"{}", "{\"limit\": 100000}", 100},
        {"{\"limit\": 5}", "{\"limit\": 100000}", 5},
        {"{\"rank\": \"paper\", \"limit\": 4}", "{\"rank\": \"paper\", \"limit\": 100000}", 4},
        {"{\"rank\": \"paper\"}", "{\"rank\": \"paper\", \"limit\": 100000}", 100},
        {"{\"min_frames\": 3, \"limit\": 6}", "{\"min_frames\": 3, \"limit\": 100000}", 6},
        {"{\"limit\": 1}", "{\"limit\": 100000}", 1}};
    long compared = 0;
    int i = 0;
    for (const std::string& joints : sketches(24, 51)) {
        const Case& c = cases[i++ % cases.size()];
        const std::string& opts = c.options;
        const std::string& unlimited = c.unlimited;
        const long limit = c.limit;
        Rows expected;
        for (const auto& r : query(db.db, "SELECT " + columns + " FROM sketch_search(?, ?) ORDER BY rank", {joints, unlimited})) {
            if (static_cast<long>(expected.size()) == limit) break;
            if (std::find(allowed.begin(), allowed.end(), std::stoll(*r[1])) != allowed.end()) expected.push_back(r);
        }
        // The IN list through sqlite3_vtab_in, a subquery, and a single clip.
        const Rows in_subquery = query(db.db, "SELECT " + columns + " FROM sketch_search(?, ?) AS s WHERE s.clip_id IN "
                                              "(SELECT clip_id FROM my_takes WHERE keep) ORDER BY rank", {joints, opts});
        EXPECT_EQ(without_rank(in_subquery), without_rank(expected)) << joints << " " << opts;
        for (std::size_t k = 0; k < in_subquery.size(); ++k)
            EXPECT_EQ(in_subquery[k][0], Value(std::to_string(k + 1))) << "ranks count the allowed results only";
        const std::string list = std::to_string(allowed[0]) + ", " + std::to_string(allowed[1]) + ", " +
                                 std::to_string(allowed[2]);
        EXPECT_EQ(query(db.db, "SELECT " + columns + " FROM sketch_search(?, ?) WHERE clip_id IN (" + list +
                                   ") ORDER BY rank", {joints, opts}),
                  in_subquery);
        Rows one;
        for (const auto& r : query(db.db, "SELECT " + columns + " FROM sketch_search(?, ?) ORDER BY rank", {joints, unlimited}))
            if (*r[1] == std::to_string(allowed[1]) && static_cast<long>(one.size()) < limit) one.push_back(r);
        EXPECT_EQ(without_rank(query(db.db, "SELECT " + columns + " FROM sketch_search(?, ?) WHERE clip_id = ? ORDER BY rank",
                                     {joints, opts, std::to_string(allowed[1])})),
                  without_rank(one)) << joints << " " << opts;
        compared += static_cast<long>(expected.size());
    }
    EXPECT_GT(compared, 100);
    // No allowed clip: no rows, not an error.
    EXPECT_TRUE(query(db.db, "SELECT * FROM sketch_search(?) WHERE clip_id IN (SELECT clip_id FROM my_takes WHERE 0)",
                      {sketches(1, 52)[0]}).empty());
    // The filter is taken by the search, not left to run after it.
    std::string plan;
    for (const auto& r : query(db.db, "EXPLAIN QUERY PLAN SELECT * FROM sketch_search(?) WHERE clip_id IN "
                                      "(SELECT clip_id FROM my_takes WHERE keep)", {sketches(1, 53)[0]}))
        plan += *r.back() + "\n";
    EXPECT_NE(plan.find("VIRTUAL TABLE INDEX"), std::string::npos) << plan;
}

// The drawing's left-right mirror (left and right joints swapped, x negated).
std::map<Role, glm::dvec2> mirror_of(const std::map<Role, glm::dvec2>& joints) {
    std::map<Role, glm::dvec2> out;
    for (const auto& [role, p] : joints) {
        std::string name = role_name(role);
        if (name.rfind("left_", 0) == 0) name = "right_" + name.substr(5);
        else if (name.rfind("right_", 0) == 0) name = "left_" + name.substr(6);
        out[*role_from_name(name)] = {-p.x, p.y};
    }
    return out;
}

std::map<Role, glm::dvec2> parsed_joints(const std::string& joints) {
    const Sketch s = parse_sketch_json(joints);
    std::map<Role, glm::dvec2> out;
    for (int r = 0; r < kRoleCount; ++r)
        if (s.joints[r]) out[Role(r)] = *s.joints[r];
    return out;
}

// "mirror": true searches the drawing and its mirror together: its unmirrored
// rows are the drawing's own search, its mirrored rows the mirror's search,
// and the merged list is ranked by score.
TEST_F(SketchSearchSql, MirrorSearchesTheDrawingAndItsMirrorTogether) {
    Db db(path_);
    const std::string columns = "clip_id, start_frame, end_frame, matched_parts, parts, score, best_frame";
    long mirrored_rows = 0;
    for (const std::string& joints : sketches(10, 61)) {
        const std::string mirror = sketch_json(mirror_of(parsed_joints(joints)));
        const std::string all = "{\"limit\": 100000, \"distinct_s\": 0}";
        const Rows plain = query(db.db, "SELECT " + columns + " FROM sketch_search(?, ?) ORDER BY rank", {joints, all});
        const Rows of_mirror = query(db.db, "SELECT " + columns + " FROM sketch_search(?, ?) ORDER BY rank", {mirror, all});
        const std::string both = "{\"limit\": 100000, \"distinct_s\": 0, \"mirror\": true}";
        Rows unmirrored_half, mirrored_half;
        for (const auto& r : query(db.db, "SELECT mirrored, " + columns + " FROM sketch_search(?, ?) ORDER BY rank",
                                   {joints, both})) {
            ASSERT_TRUE(r[0] == Value("0") || r[0] == Value("1"));
            (r[0] == Value("1") ? mirrored_half : unmirrored_half).push_back(std::vector<Value>(r.begin() + 1, r.end()));
        }
        EXPECT_EQ(unmirrored_half, plain) << joints;
        EXPECT_EQ(mirrored_half, of_mirror) << joints;
        mirrored_rows += static_cast<long>(mirrored_half.size());
        // Ranked together: matched parts first, then score.
        const Rows ranked = query(db.db, "SELECT matched_parts, score FROM sketch_search(?, ?) ORDER BY rank",
                                  {joints, "{\"mirror\": true, \"limit\": 50}"});
        for (std::size_t k = 1; k < ranked.size(); ++k) {
            const int a = std::stoi(*ranked[k - 1][0]), b = std::stoi(*ranked[k][0]);
            EXPECT_TRUE(a > b || (a == b && std::stod(*ranked[k - 1][1]) <= std::stod(*ranked[k][1])))
                << joints << " row " << k;
        }
        // Without the option every row is unmirrored.
        for (const auto& r : query(db.db, "SELECT mirrored FROM sketch_search(?)", {joints})) EXPECT_EQ(r[0], Value("0"));
    }
    EXPECT_GT(mirrored_rows, 50);
    EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search(?, '{\"mirror\": 1}')", {sketches(1, 62)[0]})
                  .find("search option 'mirror' must be true or false"),
              std::string::npos);
}

// The drawing of a frame seen from view psi (METHOD §7): x = cos psi left -
// sin psi forward, y = up; empty when a bone points along the line of sight.
std::optional<std::map<Role, glm::dvec2>> drawing_from_view(const BoneFrame& frame, UpAxis up_axis, double view_deg) {
    const glm::dvec3 up = up_of(up_axis);
    glm::dvec3 forward(frame.root_vector);
    forward = glm::normalize(forward - up * glm::dot(forward, up));
    const glm::dvec3 left = glm::cross(up, forward);
    const double psi = view_deg * M_PI / 180.0;
    const glm::dvec3 x = std::cos(psi) * left - std::sin(psi) * forward;
    std::map<Role, glm::dvec2> joints;
    joints[Role::pelvis] = {0.0, 0.0};
    joints[Role::right_hip] = joints[Role::left_hip] = {0.0, 0.0};
    bool ok = true;
    auto place = [&](Bone b) {
        const glm::dvec3 v(frame.bones[int(b)]);
        const glm::dvec2 p(glm::dot(v, x), glm::dot(v, up));
        if (glm::length(p) < 0.2 * glm::length(v)) ok = false;
        joints[bone_to(b)] = joints.at(bone_from(b)) + p;
    };
    place(Bone::torso);
    place(Bone::head);
    joints[Role::right_shoulder] = joints[Role::left_shoulder] = joints[Role::neck];
    for (Bone b : {Bone::right_upper_arm, Bone::right_forearm, Bone::left_upper_arm, Bone::left_forearm,
                   Bone::right_thigh, Bone::right_shin, Bone::left_thigh, Bone::left_shin})
        place(b);
    if (!ok) return std::nullopt;
    return joints;
}

// A drawing made from a frame seen from the side, searched with view_deg 90,
// finds that frame as a whole-body match scored near 0; one seen from 20°,
// searched from the front with a view tolerance of 30°, too. view_deg 0 is
// the frontal search.
TEST_F(SketchSearchSql, ViewDegReadsADrawingSeenFromThatView) {
    Db db(path_);
    std::mt19937 rng(71);
    int checked = 0;
    for (int attempt = 0; attempt < 200 && checked < 12; ++attempt) {
        const auto& clip = clips_[rng() % clips_.size()];
        const long frame = rng() % clip.frames.size();
        const double view = attempt % 2 ? 90.0 : 20.0;
        const auto joints = drawing_from_view(clip.frames[frame], clip.up, view);
        if (!joints) continue;
        const std::string options = view == 90.0 ? "{\"view_deg\": 90, \"limit\": 100000}"
                                                 : "{\"view_tolerance_deg\": 30, \"limit\": 100000}";
        const Rows hits = query(db.db,
                                "SELECT matched_parts, score FROM sketch_search(?, ?) "
                                "WHERE clip_id = ? AND start_frame <= ? AND end_frame >= ?",
                                {sketch_json(*joints), options, std::to_string(clip.id), std::to_string(frame),
                                 std::to_string(frame)});
        ASSERT_EQ(hits.size(), 1u) << "clip " << clip.id << " frame " << frame << " view " << view;
        EXPECT_EQ(hits[0][0], Value("5"));
        EXPECT_LT(std::stod(*hits[0][1]), 0.5) << "the frame fits its own drawing from that view";
        ++checked;
    }
    EXPECT_GE(checked, 12);
    const std::string joints = sketches(1, 72)[0];
    EXPECT_EQ(query(db.db, "SELECT rank, clip_id, start_frame, score FROM sketch_search(?, '{\"view_deg\": 0}')", {joints}),
              query(db.db, "SELECT rank, clip_id, start_frame, score FROM sketch_search(?)", {joints}));
    EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search(?, '{\"view_tolerance_deg\": 200}')", {joints})
                  .find("search option 'view_tolerance_deg' must be"),
              std::string::npos);
}

// A part drawn in part constrains nothing, and the column says so; a joint
// given twice is an error.
TEST_F(SketchSearchSql, IncompletePartsAreNamedAndDuplicateJointsRefused) {
    Db db(path_);
    // The torso drawn whole; the right arm without its wrist, the left leg without its ankle.
    const std::string joints = R"({"pelvis": [0, 0], "neck": [0, 10], "head": [1, 14], "right_shoulder": [-2, 9],)"
                               R"( "right_elbow": [-6, 5], "left_hip": [2, 0], "left_knee": [2, -8]})";
    const Rows rows = query(db.db, "SELECT parts, incomplete_parts FROM sketch_search(?, '{\"limit\": 3}')", {joints});
    ASSERT_FALSE(rows.empty());
    for (const auto& r : rows) {
        EXPECT_EQ(r[0], Value("torso"));
        EXPECT_EQ(r[1], Value("right_arm,left_leg"));
    }
    const std::string whole = R"({"pelvis": [0, 0], "neck": [0, 10], "head": [1, 14]})";
    for (const auto& r : query(db.db, "SELECT incomplete_parts FROM sketch_search(?, '{\"limit\": 3}')", {whole}))
        EXPECT_EQ(r[0], Value(""));
    const std::string twice = R"({"pelvis": [0, 0], "neck": [0, 10], "head": [1, 14], "head": [2, 14]})";
    EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search(?)", {twice}).find("'head' is given twice"),
              std::string::npos)
        << error_of(db.db, "SELECT * FROM sketch_search(?)", {twice});
}

// The default ranking passes over a result whose best frame lies within
// distinct_s seconds of a higher-ranked result's in the same clip;
// "distinct_s": 0 turns that off and gives the shape ranking's plain list,
// which the default list is cut from.
TEST_F(SketchSearchSql, DefaultRankingReturnsOneResultPerMoment) {
    Db db(path_);
    long passed_over = 0;
    for (const std::string& joints : sketches(12, 81)) {
        const Rows plain = query(db.db, "SELECT clip_id, best_frame, score, start_frame FROM sketch_search(?, ?) ORDER BY rank",
                                 {joints, "{\"distinct_s\": 0, \"length_weight_deg\": 0, \"limit\": 100000}"});
        Rows expected;
        for (const auto& r : plain) {
            if (expected.size() == 10) break;
            // 0.25 s as a whole number of frames of the clip, as the benchmark counts it.
            const long window = std::lround(0.25 / index_->frame_time(std::stoll(*r[0])));
            bool repeats = false;
            for (const auto& k : expected)
                repeats = repeats || (*k[0] == *r[0] && std::labs(std::stol(*k[1]) - std::stol(*r[1])) < window);
            if (!repeats) expected.push_back(r);
            else ++passed_over;
        }
        EXPECT_EQ(query(db.db,
                        "SELECT clip_id, best_frame, score, start_frame FROM sketch_search(?, "
                        "'{\"limit\": 10, \"length_weight_deg\": 0}') ORDER BY rank",
                        {joints}),
                  expected)
            << joints;
    }
    EXPECT_GT(passed_over, 0) << "some results should repeat a moment";
    EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search(?, '{\"distinct_s\": -1}')", {sketches(1, 82)[0]})
                  .find("search option 'distinct_s' must be"),
              std::string::npos);
}

// The default ranking weighs drawn lengths: a row's score is its angle score
// (the same row with "length_weight_deg": 0) plus 20° times the length
// mismatch of its best frame (query/length_fit.h, worked by hand in its
// tests); the weight scales it; scores rise within a level.
TEST_F(SketchSearchSql, DefaultRankingAddsTheLengthTermOfEachBestFrame) {
    Db db(path_);
    long compared = 0;
    for (const std::string& joints : sketches(12, 91)) {
        const Sketch sketch = parse_sketch_json(joints);
        const Rows angles = query(db.db,
                                  "SELECT clip_id, start_frame, best_frame, score FROM sketch_search(?, "
                                  "'{\"limit\": 100000, \"length_weight_deg\": 0, \"distinct_s\": 0}')",
                                  {joints});
        std::map<std::tuple<std::string, std::string, std::string>, double> angle_of;
        for (const auto& r : angles) angle_of[{*r[0], *r[1], *r[2]}] = std::stod(*r[3]);
        for (const char* weight : {"20", "45"}) {
            const Rows rows = query(db.db,
                                    std::string("SELECT clip_id, start_frame, best_frame, score, matched_parts FROM "
                                                "sketch_search(?, '{\"limit\": 10, \"length_weight_deg\": ") +
                                        weight + "}') ORDER BY rank",
                                    {joints});
            for (std::size_t i = 0; i < rows.size(); ++i) {
                const auto& r = rows[i];
                const auto clip_it = std::find_if(clips_.begin(), clips_.end(), [&](const SyntheticClip& c) {
                    return c.id == std::stoll(*r[0]);
                });
                ASSERT_NE(clip_it, clips_.end());
                const SyntheticClip& clip = *clip_it;
                const double mismatch = length_mismatch(sketch, clip.frames.at(std::stol(*r[2])), clip.up, 0.0);
                const auto it = angle_of.find({*r[0], *r[1], *r[2]});
                ASSERT_NE(it, angle_of.end()) << joints << " row " << i;
                EXPECT_NEAR(std::stod(*r[3]), it->second + std::stod(weight) * mismatch, 1e-6) << joints << " row " << i;
                if (i && *rows[i - 1][4] == *r[4]) {
                    EXPECT_LE(std::stod(*rows[i - 1][3]), std::stod(*r[3]));
                }
                ++compared;
            }
        }
    }
    EXPECT_GT(compared, 150);
    EXPECT_NE(error_of(db.db, "SELECT * FROM sketch_search(?, '{\"rank\": \"paper\", \"length_weight_deg\": 5}')",
                       {sketches(1, 92)[0]})
                  .find("search option 'length_weight_deg' needs the shape ranking"),
              std::string::npos);
}

// ---- clips imported from the corpus ----------------------------------------------

// A drawing made from a frame's own vectors: that frame's keys are candidates
// by construction, so its frames must come back as a whole-body match.
TEST(SketchSearchCorpus, FindsTheFrameADrawingWasMadeFrom) {
    POSESKETCH_REQUIRE_CORPUS();
    const fs::path dir = testing::fresh_temp_dir("d-sketch-search-corpus");
    std::vector<fs::path> files;
    for (const char* folder : {"bandai-namco-1", "cmu-daz", "xia-style"}) {
        std::vector<fs::path> in_folder;
        for (const auto& e : fs::directory_iterator(testing::corpus_dir() / folder))
            if (e.path().extension() == ".bvh") in_folder.push_back(e.path());
        std::sort(in_folder.begin(), in_folder.end());
        files.insert(files.end(), in_folder.begin(), in_folder.begin() + std::min<std::size_t>(2, in_folder.size()));
    }
    {
        Db db(dir / "corpus.db");
        for (const auto& f : files) ASSERT_FALSE(query(db.db, "SELECT bvh_import(?)", {f.string()}).empty()) << f;
        const Rows clips = query(db.db, "SELECT c.clip_id, c.frame_count, k.up_axis FROM clips AS c "
                                        "JOIN skeletons AS k USING (skeleton_id) WHERE k.indexed");
        ASSERT_EQ(clips.size(), files.size());
        std::mt19937 rng(8);
        int checked = 0;
        for (const auto& clip : clips) {
            const long frames = std::stol(*clip[1]);
            const UpAxis up = *clip[2] == "z" ? UpAxis::z : UpAxis::y;
            for (int k = 0; k < 5; ++k) {
                const long frame = rng() % frames;
                sqlite3_stmt* stmt = nullptr;
                ASSERT_EQ(sqlite3_prepare_v2(db.db, "SELECT vectors FROM frame_vectors WHERE clip_id = ? AND frame = ?",
                                             -1, &stmt, nullptr),
                          SQLITE_OK);
                sqlite3_bind_int64(stmt, 1, std::stoll(*clip[0]));
                sqlite3_bind_int64(stmt, 2, frame);
                ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
                const BoneFrame bf = decode_vectors(sqlite3_column_blob(stmt, 0), sqlite3_column_bytes(stmt, 0));
                sqlite3_finalize(stmt);
                const auto joints = drawing_of(bf, up, 0.0, rng);
                if (!joints) continue;
                const Rows hits = query(db.db,
                                        "SELECT matched_parts, score FROM sketch_search(?, '{\"limit\": 100000}') "
                                        "WHERE clip_id = ? AND start_frame <= ? AND end_frame >= ?",
                                        {sketch_json(*joints), *clip[0], std::to_string(frame), std::to_string(frame)});
                ASSERT_EQ(hits.size(), 1u) << "clip " << *clip[0] << " frame " << frame;
                EXPECT_EQ(hits[0][0], Value("5"));
                // Scores come from the stored direction cells: within half a cell.
                EXPECT_LE(std::stod(*hits[0][1]), kDegreesPerCell / 2 + 1e-9) << "the frame itself fits its own drawing";
                ++checked;
            }
        }
        EXPECT_GT(checked, 20);
    }
    fs::remove_all(dir);
}

// ---- Debian's python3 loading the extension -----------------------------------

TEST_F(SketchSearchSql, Python3LoadsTheExtension) {
    const char* env = std::getenv("POSESKETCH_EXTENSION");
    const fs::path extension = env ? fs::path(env) : testing::extension_path();
    ASSERT_TRUE(fs::exists(extension)) << extension << " is missing: build the posesketch target";
    ASSERT_TRUE(fs::exists("/usr/bin/python3"));
    const std::string joints = sketches(1, 6)[0];
    const fs::path script = dir_ / "query.py";
    {
        std::ofstream py(script);
        py << "import sqlite3, sys\n"
              "con = sqlite3.connect(sys.argv[1])\n"
              "con.enable_load_extension(True)\n"
              "con.load_extension(sys.argv[2])\n"
              "joints = open(sys.argv[3]).read()\n"
              "for row in con.execute('SELECT s.rank, s.clip_id, s.start_frame, s.end_frame, c.name '\n"
              "                       'FROM sketch_search(?, \\'{\"limit\": 20}\\') AS s JOIN clips AS c USING (clip_id)',\n"
              "                       (joints,)):\n"
              "    print('|'.join(str(v) for v in row))\n"
              "try:\n"
              "    con.execute('SELECT * FROM sketch_search(?)', ('{\"wing\": [0, 1]}',)).fetchall()\n"
              "except sqlite3.Error as e:\n"
              "    print('error:', e)\n"
              "con.close()\n";
    }
    const fs::path joints_file = dir_ / "joints.json";
    std::ofstream(joints_file) << joints;
    std::string output;
    const int status = testing::run_command(testing::extension_host_prefix() + "/usr/bin/python3 " + script.string() + " " + path_.string() + " " +
                                                extension.string() + " " + joints_file.string(),
                                            &output);
    ASSERT_EQ(status, 0) << output;
    std::string expected;
    {
        Db db(path_);
        for (const auto& r : query(db.db, "SELECT s.rank, s.clip_id, s.start_frame, s.end_frame, c.name FROM "
                                          "sketch_search(?, '{\"limit\": 20}') AS s JOIN clips AS c USING (clip_id)",
                                   {joints}))
            expected += *r[0] + "|" + *r[1] + "|" + *r[2] + "|" + *r[3] + "|" + *r[4] + "\n";
    }
    ASSERT_FALSE(expected.empty());
    expected += "error: sketch_search: unknown joint name 'wing'";
    EXPECT_EQ(output.substr(0, expected.size()), expected) << output;
}

}  // namespace
}  // namespace posesketch
