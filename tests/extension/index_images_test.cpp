// The index kept as images in the database (index_images.h): every import,
// replace and reindex leaves them whole (the very bytes a rewrite from the
// segments gives); a new connection loads from them and searches exactly as
// from the segments, on the shared corpus too; a segment edited by hand, an
// image changed by hand, even with the stamp set by hand to hide it, is never
// read as the index (an image missing is, when the stamp is forged too: the
// stamp is the guarantee); a database made before them gets them from its next import.
#include "index_images.h"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "database.h"
#include "index/segment_index_image.h"
#include "ingest.h"
#include "reindex.h"
#include "segment_index_cache.h"
#include "sql_connection.h"
#include "statement.h"
#include "test_clips.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

// Drawings of sql/examples (arms raised, T-pose, bow, arms only), searched at
// both rankings with a limit past every answer.
const char* const kSketches[] = {
    R"({"head":[0,175], "neck":[0,150], "pelvis":[0,100], "left_shoulder":[15,145], "left_elbow":[22,175],
        "left_wrist":[26,205], "right_shoulder":[-15,145], "right_elbow":[-22,175], "right_wrist":[-26,205],
        "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8], "right_hip":[-10,95], "right_knee":[-11,52],
        "right_ankle":[-12,8]})",
    R"({"head":[0,175], "neck":[0,150], "pelvis":[0,100], "left_shoulder":[15,145], "left_elbow":[45,145],
        "left_wrist":[75,145], "right_shoulder":[-15,145], "right_elbow":[-45,145], "right_wrist":[-75,145],
        "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8], "right_hip":[-10,95], "right_knee":[-11,52],
        "right_ankle":[-12,8]})",
    R"({"head":[0,122], "neck":[0,132], "pelvis":[0,100], "left_shoulder":[15,128], "left_elbow":[18,100],
        "left_wrist":[20,76], "right_shoulder":[-15,128], "right_elbow":[-18,100], "right_wrist":[-20,76],
        "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8], "right_hip":[-10,95], "right_knee":[-11,52],
        "right_ankle":[-12,8]})",
    R"({"right_shoulder":[-15,145], "right_elbow":[-25,175], "right_wrist":[-30,205], "left_shoulder":[15,145],
        "left_elbow":[18,115], "left_wrist":[20,85]})",
};

// Every answer of a new connection, one line a row, with the index loads it took.
struct Answers {
    std::string rows;
    std::uint64_t loads = 0, from_images = 0, rejected = 0;
};

Answers search_all(const fs::path& path) {
    const std::uint64_t loads = segment_index_loads(), images = index_image_loads(),
                        rejected = index_images_rejected();
    Answers out;
    {
        SqlConnection db(path);
        for (const char* sketch : kSketches)
            for (const char* options : {R"({"limit": 5000})", R"({"limit": 5000, "rank": "paper"})"})
                for (const auto& row :
                     db.rows("SELECT rank, clip_id, start_frame, end_frame, parts, frequency, best_frame, "
                             "printf('%.9f', score) FROM sketch_search(?1, ?2)",
                             {sketch, options})) {
                    for (const auto& v : row) out.rows += v.value_or("NULL") + "|";
                    out.rows += "\n";
                }
    }  // closed: no connection holds the index, the next one loads it again
    out.loads = segment_index_loads() - loads;
    out.from_images = index_image_loads() - images;
    out.rejected = index_images_rejected() - rejected;
    return out;
}

std::string stored_images(sqlite3* db) {
    Statement query(db, "SELECT clip_id, hex(image) FROM segment_index_images ORDER BY clip_id");
    std::string out;
    while (query.step()) out += query.column_text(0) + ":" + query.column_text(1) + "\n";
    return out;
}

// The images a rewrite from the segments gives, as text.
std::string images_from_segments(sqlite3* db) {
    const auto index = load_segment_index(db);
    std::string out;
    for (std::uint32_t c = 0; c < index->clip_count(); ++c) {
        const std::string image = encode_clip_image(*index, c);
        static const char* hex = "0123456789ABCDEF";
        std::string text;
        for (unsigned char b : image) text += std::string{hex[b >> 4], hex[b & 15]};
        out += std::to_string(index->clip_id(c)) + ":" + text + "\n";
    }
    return out;
}

// The low byte of clip 2's first segment's key (bytes 46..49 from 1, after
// the 37 bytes of the header and the segment's start and end), changed by
// hand; || makes text, so the result is made a blob again.
const char* const kChangeOneByte =
    "UPDATE segment_index_images SET image = CAST(substr(image, 1, 45) || x'7f' || substr(image, 47) AS BLOB) "
    "WHERE clip_id = 2";

class IndexImagesTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fresh_temp_dir("index-images");
        path_ = dir_ / "library.db";
        for (int i = 0; i < 3; ++i) {
            ClipSpec spec;
            spec.frames = 60 + 50 * i;
            spec.seed = i;
            files_.push_back(write_clip(dir_ / ("c" + std::to_string(i) + ".bvh"), spec).string());
        }
        ClipSpec legless;  // not indexed: no segments, no image
        legless.legs = false;
        files_.push_back(write_clip(dir_ / "legless.bvh", legless).string());
    }
    void TearDown() override { fs::remove_all(dir_); }

    // The first n files, imported on a connection of their own.
    void import_first(int n) {
        SqlConnection db(path_);
        Ingester ingester(db.get());
        for (int i = 0; i < n; ++i) ingester.ingest_file(files_[i], {});
    }

    void expect_whole(sqlite3* db) {
        EXPECT_TRUE(index_images_current(db));
        EXPECT_EQ(stored_images(db), images_from_segments(db));
    }

    fs::path dir_, path_;
    std::vector<std::string> files_;
};

TEST_F(IndexImagesTest, EveryImportLeavesThemWholeAndSearchesLoadFromThem) {
    SqlConnection db(path_);
    Ingester ingester(db.get());
    for (const auto& file : files_) {
        ingester.ingest_file(file, {});
        expect_whole(db.get());
    }
    EXPECT_EQ(db.value("SELECT count(*) FROM segment_index_images"), "3");
    IngestOptions replace;
    replace.replace = true;
    ingester.ingest_file(files_[1], replace);  // the same content again, replaced
    expect_whole(db.get());
    EXPECT_EQ(db.value("SELECT count(*) FROM segment_index_images"), "3");

    const Answers from_images = search_all(path_);
    EXPECT_EQ(from_images.loads, 1u);
    EXPECT_EQ(from_images.from_images, 1u);
    EXPECT_FALSE(from_images.rows.empty());
    db.value("DELETE FROM posesketch_meta WHERE key = 'index_images_stamp'");  // no longer current
    const Answers from_segments = search_all(path_);
    EXPECT_EQ(from_segments.loads, 1u);
    EXPECT_EQ(from_segments.from_images, 0u);
    EXPECT_EQ(from_images.rows, from_segments.rows);
}

TEST_F(IndexImagesTest, ASegmentEditedByHandIsSeenAndTheNextImportMakesThemWholeAgain) {
    import_first(2);
    const Answers before = search_all(path_);
    EXPECT_EQ(before.from_images, 1u);
    SqlConnection db(path_);
    // Every torso segment of clip 1 keyed as clip 2's first torso segment is.
    db.value("UPDATE segments SET key = (SELECT key FROM segments WHERE part = 4 AND clip_id = 2 LIMIT 1) "
             "WHERE part = 4 AND clip_id = 1");
    EXPECT_FALSE(index_images_current(db.get()));
    const Answers edited = search_all(path_);
    EXPECT_EQ(edited.loads, 1u);
    EXPECT_EQ(edited.from_images, 0u) << "stale images are never read";
    EXPECT_NE(edited.rows, before.rows) << "the edit is searched";
    // The same as a database whose images are made from the edited segments.
    rewrite_index_images(db.get());
    const Answers rewritten = search_all(path_);
    EXPECT_EQ(rewritten.from_images, 1u);
    EXPECT_EQ(rewritten.rows, edited.rows);
    // An edit again; then an import writes every image again, the edit's included.
    db.value("UPDATE segments SET key = key + 1 WHERE part = 0 AND clip_id = 2");
    EXPECT_FALSE(index_images_current(db.get()));
    Ingester ingester(db.get());
    ingester.ingest_file(files_[2], {});
    expect_whole(db.get());
}

TEST_F(IndexImagesTest, AnImageChangedByHandIsNeverReadEvenWithTheStampSetToHideIt) {
    import_first(3);
    const Answers good = search_all(path_);
    ASSERT_EQ(good.from_images, 1u);
    SqlConnection db(path_);
    // One byte of a segment's key changed: the write moves the stamp.
    const std::string before = db.value("SELECT hex(image) FROM segment_index_images WHERE clip_id = 2");
    db.value(kChangeOneByte);
    EXPECT_EQ(db.value("SELECT typeof(image) FROM segment_index_images WHERE clip_id = 2"), "blob");
    const std::string after = db.value("SELECT hex(image) FROM segment_index_images WHERE clip_id = 2");
    ASSERT_EQ(after.size(), before.size());
    EXPECT_EQ(after.substr(90, 2), "7F");
    EXPECT_NE(after, before);
    EXPECT_FALSE(index_images_current(db.get()));
    Answers tampered = search_all(path_);
    EXPECT_EQ(tampered.from_images, 0u);
    EXPECT_EQ(tampered.rows, good.rows);
    db.value("DELETE FROM segment_index_images WHERE clip_id = 3");
    EXPECT_FALSE(index_images_current(db.get()));
    EXPECT_EQ(search_all(path_).from_images, 0u);
    rewrite_index_images(db.get());
    db.value(kChangeOneByte);
    // The stamp set by hand to say they are current: the checksum refuses the image.
    db.value("UPDATE posesketch_meta SET value = (SELECT value FROM posesketch_meta WHERE key = 'index_stamp') "
             "WHERE key = 'index_images_stamp'");
    EXPECT_TRUE(index_images_current(db.get()));
    tampered = search_all(path_);
    EXPECT_EQ(tampered.loads, 1u);
    EXPECT_EQ(tampered.from_images, 0u);
    EXPECT_EQ(tampered.rejected, 1u);
    EXPECT_EQ(tampered.rows, good.rows);
    // Not a blob, one stored under another clip's id, one out of order: refused alike.
    for (const char* damage : {"UPDATE segment_index_images SET image = 'text' WHERE clip_id = 1",
                               "INSERT INTO segment_index_images SELECT 9, image FROM segment_index_images WHERE clip_id = 1",
                               "UPDATE segment_index_images SET image = (SELECT image FROM segment_index_images "
                               "WHERE clip_id = 3) WHERE clip_id = 2"}) {
        SCOPED_TRACE(damage);
        rewrite_index_images(db.get());
        db.value(damage);
        db.value("UPDATE posesketch_meta SET value = (SELECT value FROM posesketch_meta WHERE key = 'index_stamp') "
                 "WHERE key = 'index_images_stamp'");
        tampered = search_all(path_);
        EXPECT_EQ(tampered.from_images, 0u);
        EXPECT_EQ(tampered.rows, good.rows);
    }
}

TEST_F(IndexImagesTest, ReindexWritesThemAndADatabaseMadeBeforeThemGetsThemFromItsNextImport) {
    import_first(2);
    SqlConnection db(path_);
    reindex(db.get(), R"({"all": {"horizontal_deg": 45}})");
    expect_whole(db.get());
    // A stamp deleted and added again starts from 0 and could meet the images' number again.
    db.value("DELETE FROM posesketch_meta WHERE key = 'index_stamp'");
    ensure_index_stamp(db.get());
    EXPECT_FALSE(index_images_current(db.get()));
    rewrite_index_images(db.get());
    expect_whole(db.get());
    // As a database written only by a posesketch from before the images.
    db.value("DROP TRIGGER posesketch_stamp_image_insert");
    db.value("DROP TRIGGER posesketch_stamp_image_delete");
    db.value("DROP TRIGGER posesketch_stamp_image_update");
    db.value("DROP TABLE segment_index_images");
    db.value("DELETE FROM posesketch_meta WHERE key = 'index_images_stamp'");
    const Answers old = search_all(path_);
    EXPECT_EQ(old.loads, 1u);
    EXPECT_EQ(old.from_images, 0u);
    Ingester ingester(db.get());
    ingester.ingest_file(files_[2], {});
    expect_whole(db.get());
    EXPECT_EQ(db.value("SELECT count(*) FROM segment_index_images"), "3");
    EXPECT_EQ(search_all(path_).from_images, 1u);
}

TEST(IndexImagesCorpus, SearchesAlikeFromImagesAndFromSegments) {
    POSESKETCH_REQUIRE_CORPUS();
    const fs::path dir = fresh_temp_dir("index-images-corpus");
    const fs::path path = dir / "corpus.db";
    {
        SqlConnection db(path);
        Ingester ingester(db.get());
        for (const auto& entry : fs::recursive_directory_iterator(corpus_dir()))
            if (entry.path().extension() == ".bvh") ingester.ingest_file(entry.path().string(), {});
        EXPECT_TRUE(index_images_current(db.get()));
        EXPECT_EQ(db.value("SELECT count(*) FROM segment_index_images"),
                  db.value("SELECT count(DISTINCT clip_id) FROM segments"));
    }
    const Answers from_images = search_all(path);
    EXPECT_EQ(from_images.from_images, 1u);
    {
        SqlConnection db(path);
        db.value("DELETE FROM posesketch_meta WHERE key = 'index_images_stamp'");
    }
    const Answers from_segments = search_all(path);
    EXPECT_EQ(from_segments.from_images, 0u);
    EXPECT_EQ(from_segments.loads, 1u);
    EXPECT_GT(std::count(from_images.rows.begin(), from_images.rows.end(), '\n'), 10000);
    EXPECT_EQ(from_images.rows, from_segments.rows);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace posesketch
