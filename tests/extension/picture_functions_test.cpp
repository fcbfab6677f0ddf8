// pose_svg, sketch_svg, motion_svg and pose_sketch on real database files:
// the pictures' lines are the frontal projection of the joints that forward
// kinematics, computed here on the file's own text, gives (within a pixel),
// left limbs on the viewer's right whichever way the performer faces;
// sketch_search finds a frame first from its pose_sketch; and every wrong
// call is an error naming it.
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "bvh/bvh_reader.h"
#include "features/kinematics.h"
#include "query/sketch.h"
#include "rig/rig_mapping.h"
#include "sql_connection.h"
#include "svg_reader.h"
#include "test_clips.h"
#include "test_data.h"

namespace posesketch {
namespace {

using namespace posesketch::testing;
namespace fs = std::filesystem;

// The role joints of one frame on its frontal plane, from the clip's text
// alone: kinematics, the rig mapping, r from the hips (METHOD §1, §2, §4).
std::map<std::string, std::pair<double, double>> frontal_joints(const GeneratedClip& clip, int frame,
                                                               const glm::dvec3& up = {0, 1, 0}) {
    MemorySource source(clip.text);
    BvhReader reader(source, "clip.bvh");
    const Skeleton skeleton = reader.read_header();
    const RigMapping mapping = map_rig(skeleton);
    ForwardKinematics fk(skeleton);
    std::vector<glm::dvec3> world;
    fk.solve(clip.values[frame].data(), world);
    const auto at = [&](Role r) { return world[mapping[r]]; };
    const glm::dvec3 front = glm::normalize(glm::cross(at(Role::left_hip) - at(Role::right_hip), up));
    const glm::dvec3 left = glm::cross(up, front);
    std::map<std::string, std::pair<double, double>> out;
    for (int r = 0; r < kRoleCount; ++r) {
        const glm::dvec3 p = at(static_cast<Role>(r)) - at(Role::pelvis);
        out[role_name(static_cast<Role>(r))] = {glm::dot(p, left), glm::dot(p, up)};
    }
    return out;
}

class PictureFunctions : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fresh_temp_dir("pictures");
        db_path_ = dir_ / "clips.db";
        db_ = std::make_unique<SqlConnection>(db_path_);
        specs_ = {{40, 1.0 / 30, 6, 1.0, 1}, {30, 1.0 / 30, 6, 1.0, 2, true, -1, 130.0},
                  {20, 1.0 / 30, 6, 0.0, 3, true, -1, -70.0}, {10, 1.0 / 30, 6, 1.0, 4, false}};
        for (std::size_t i = 0; i < specs_.size(); ++i) {
            const fs::path file = write_clip(dir_ / ("clip" + std::to_string(i + 1) + ".bvh"), specs_[i]);
            ASSERT_EQ(db_->value("SELECT bvh_import(?)", {file.string()}), std::to_string(i + 1));
        }
    }
    void TearDown() override {
        db_.reset();
        fs::remove_all(dir_);
    }

    fs::path dir_, db_path_;
    std::unique_ptr<SqlConnection> db_;
    std::vector<ClipSpec> specs_;
};

const SvgGroup& group_of(const SvgPicture& picture, const std::string& kind) {
    for (const auto& g : picture.groups)
        if (g.kind == kind) return g;
    static const SvgGroup none;
    ADD_FAILURE() << "no " << kind << " group";
    return none;
}

// A Z-up import reads the same text with another up axis: the figure lies
// down, and is still drawn on the frontal plane that up gives.
TEST_F(PictureFunctions, AZUpClipIsDrawnWithItsOwnUpAxis) {
    const fs::path file = write_clip(dir_ / "zup.bvh", {40, 1.0 / 30, 6, 1.0, 11});
    ASSERT_EQ(db_->value(R"(SELECT bvh_import(?, '{"up": "z"}'))", {file.string()}), "5");
    for (int frame : {0, 21}) {
        const SvgPicture picture = read_svg(db_->value("SELECT pose_svg(5, ?)", {std::to_string(frame)}));
        ASSERT_TRUE(picture.parsed) << picture.error;
        const auto expected = frontal_joints(make_clip({40, 1.0 / 30, 6, 1.0, 11}), frame, {0, 0, 1});
        const PictureFit fit = fit_picture(expected, drawn_joints(group_of(picture, "pose")));
        EXPECT_GT(fit.scale, 0.0);
        EXPECT_LT(fit.worst, 0.01) << frame;
        const SqlRows top = db_->rows("SELECT clip_id FROM sketch_search(pose_sketch(5, ?)) WHERE rank = 1",
                                      {std::to_string(frame)});
        ASSERT_EQ(top.size(), 1u);
        EXPECT_EQ(*top[0][0], "5");
    }
}

TEST_F(PictureFunctions, PoseLinesAreTheFrontalProjectionOfTheFramesJointsWithinAPixel) {
    for (int clip = 1; clip <= 3; ++clip)
        for (int frame : {0, 7, 19}) {
            SCOPED_TRACE("clip " + std::to_string(clip) + " frame " + std::to_string(frame));
            const SvgPicture picture = read_svg(db_->value("SELECT pose_svg(?, ?)", {std::to_string(clip), std::to_string(frame)}));
            ASSERT_TRUE(picture.parsed) << picture.error;
            EXPECT_EQ(picture.width, 240);
            EXPECT_NE(picture.title.find("clip " + std::to_string(clip) + " ('clip" + std::to_string(clip) + "'), frame " +
                                         std::to_string(frame)),
                      std::string::npos);
            const DrawnJoints joints = drawn_joints(group_of(picture, "pose"));
            EXPECT_TRUE(joints.consistent);
            const auto expected = frontal_joints(make_clip(specs_[clip - 1]), frame);
            const PictureFit fit = fit_picture(expected, joints);
            EXPECT_EQ(fit.joints, 15);
            EXPECT_GT(fit.scale, 0.0);
            EXPECT_LT(fit.worst, 1.0);
            EXPECT_LT(fit.worst, 0.01);  // in fact: two decimals
        }
}

// Clip 3 stands still in the rest pose, turned 70° to its right: drawn on its
// own frontal plane it still faces the viewer.
TEST_F(PictureFunctions, LeftLimbsAreOnTheViewersRightWhicheverWayThePerformerFaces) {
    for (int clip : {2, 3}) {
        const SvgPicture picture = read_svg(db_->value("SELECT pose_svg(?, 5)", {std::to_string(clip)}));
        const DrawnJoints joints = drawn_joints(group_of(picture, "pose"));
        for (const char* joint : {"shoulder", "elbow", "wrist", "hip", "knee", "ankle"})
            EXPECT_GT(joints.at.at(std::string("left_") + joint).first, joints.at.at(std::string("right_") + joint).first)
                << "clip " << clip << " " << joint;
    }
}

TEST_F(PictureFunctions, PoseSvgTakesAViewASizeAndADrawingToLayOver) {
    const SvgPicture side = read_svg(db_->value(R"(SELECT pose_svg(1, 3, '{"view": "side", "size": 320}'))"));
    ASSERT_TRUE(side.parsed);
    EXPECT_EQ(side.width, 320);
    EXPECT_EQ(group_of(side, "pose").attributes.at("data-view"), "side");
    const std::string drawing = db_->value("SELECT pose_sketch(1, 3)");
    const SvgPicture over = read_svg(db_->value("SELECT pose_svg(1, 3, json_object('sketch', json(?)))", {drawing}));
    ASSERT_TRUE(over.parsed) << over.error;
    // The frame's own drawing lies exactly on it.
    const DrawnJoints pose = drawn_joints(group_of(over, "pose")), sketch = drawn_joints(group_of(over, "sketch"));
    ASSERT_EQ(sketch.at.size(), 15u);
    for (const auto& [role, p] : pose.at) {
        EXPECT_NEAR(sketch.at.at(role).first, p.first, 0.02) << role;
        EXPECT_NEAR(sketch.at.at(role).second, p.second, 0.02) << role;
    }
    // As a string holding the JSON too, read with y down on request.
    EXPECT_EQ(db_->value("SELECT pose_svg(1, 3, json_object('sketch', ?, 'y_down', json('true'))) LIKE '%class=\"sketch\"%'",
                         {drawing}),
              "1");
}

TEST_F(PictureFunctions, PoseSketchIsTheFrameOnItsFrontalPlaneInTheSketchFormat) {
    const std::string json = db_->value("SELECT pose_sketch(2, 11)");
    const Sketch sketch = parse_sketch_json(json);
    const auto expected = frontal_joints(make_clip(specs_[1]), 11);
    for (int r = 0; r < kRoleCount; ++r) {
        const auto& want = expected.at(role_name(static_cast<Role>(r)));
        ASSERT_TRUE(sketch.joints[r]);
        EXPECT_NEAR(sketch.joints[r]->x, want.first, 1e-4) << role_name(static_cast<Role>(r));
        EXPECT_NEAR(sketch.joints[r]->y, want.second, 1e-4) << role_name(static_cast<Role>(r));
    }
    EXPECT_EQ(json.rfind(R"({"pelvis":[0,0],"neck":[)", 0), 0u) << json;
}

// "More like this": every frame of every indexed clip comes back in the
// first result, by the default ranking, at a score of about zero.
TEST_F(PictureFunctions, SketchSearchFindsEveryFrameFirstFromItsPoseSketch) {
    int frames = 0;
    for (int clip = 1; clip <= 3; ++clip)
        for (int frame = 0; frame < specs_[clip - 1].frames; ++frame) {
            const SqlRows rows = db_->rows(
                "SELECT clip_id, start_frame, end_frame, score FROM sketch_search(pose_sketch(?, ?)) WHERE rank = 1",
                {std::to_string(clip), std::to_string(frame)});
            ASSERT_EQ(rows.size(), 1u);
            const long first = std::stol(*rows[0][1]), last = std::stol(*rows[0][2]);
            // Clip 3 stands still: all its frames are one pose, so its
            // first frame's result holds them all.
            EXPECT_EQ(*rows[0][0], std::to_string(clip)) << frame;
            EXPECT_LE(first, frame);
            EXPECT_GE(last, frame);
            EXPECT_LT(std::stod(*rows[0][3]), 0.01);
            ++frames;
        }
    EXPECT_EQ(frames, 90);
}

TEST_F(PictureFunctions, MotionSvgShowsEvenlySpacedPosesLabelledWithTheirFrames) {
    const SvgPicture strip = read_svg(db_->value("SELECT motion_svg(1, 0, 39)"));
    ASSERT_TRUE(strip.parsed) << strip.error;
    std::vector<std::string> labels;
    for (const auto& g : strip.groups) labels.push_back(g.texts.at(0));
    EXPECT_EQ(labels, (std::vector<std::string>{"0", "10", "20", "29", "39"}));
    EXPECT_EQ(strip.width, 5 * 180);
    for (std::size_t i = 0; i < strip.groups.size(); ++i) {
        const int frame = std::stoi(labels[i]);
        const PictureFit fit = fit_picture(frontal_joints(make_clip(specs_[0]), frame), drawn_joints(strip.groups[i]));
        EXPECT_LT(fit.worst, 0.01) << frame;
    }
    const SvgPicture few = read_svg(db_->value(R"(SELECT motion_svg(1, 5, 7, '{"poses": 8, "view": "top"}'))"));
    ASSERT_EQ(few.groups.size(), 3u);  // no more poses than frames
    EXPECT_EQ(few.groups[2].texts.at(0), "7");
    const SvgPicture one = read_svg(db_->value(R"(SELECT motion_svg(1, 10, 20, '{"poses": 1}'))"));
    ASSERT_EQ(one.groups.size(), 1u);
    EXPECT_EQ(one.groups[0].texts.at(0), "15");  // the middle frame
}

TEST_F(PictureFunctions, SketchSvgDrawsADrawingAsSketchSearchReadsIt) {
    const std::string drawing = R"({"pelvis": [0, 100], "neck": [0, 50], "head": [0, 30]})";
    const SvgPicture up = read_svg(db_->value("SELECT sketch_svg(?)", {drawing}));
    const SvgPicture down = read_svg(db_->value(R"(SELECT sketch_svg(?, '{"y_down": true, "size": 100}'))", {drawing}));
    ASSERT_TRUE(up.parsed && down.parsed);
    EXPECT_EQ(down.width, 100);
    const DrawnJoints a = drawn_joints(group_of(up, "sketch")), b = drawn_joints(group_of(down, "sketch"));
    EXPECT_GT(a.at.at("head").second, a.at.at("pelvis").second);  // y up: the head low on the page
    EXPECT_LT(b.at.at("head").second, b.at.at("pelvis").second);  // a canvas: the head high
}

TEST_F(PictureFunctions, WrongCallsAreErrorsNamingTheProblem) {
    EXPECT_EQ(db_->error("SELECT pose_svg(99, 0)"), "pose_svg: no clip 99 in this database");
    EXPECT_EQ(db_->error("SELECT pose_svg(1, 40)"), "pose_svg: frame 40 is outside clip 1 ('clip1'), whose frames are 0 to 39");
    EXPECT_EQ(db_->error("SELECT pose_sketch(1, -2)"),
              "pose_sketch: frame -2 is outside clip 1 ('clip1'), whose frames are 0 to 39");
    EXPECT_EQ(db_->error("SELECT motion_svg(1, 30, 20)"), "motion_svg: first frame 30 is after last frame 20");
    EXPECT_EQ(db_->error("SELECT motion_svg(1, 30, 45)"),
              "motion_svg: frame 45 is outside clip 1 ('clip1'), whose frames are 0 to 39");
    const std::string not_indexed =
        "clip 4 ('clip4') has no figure to draw: its skeleton is not indexed (no joint for "
        "pelvis, right_hip, right_knee, right_ankle, left_hip, left_knee, left_ankle; see skeletons.missing_roles)";
    EXPECT_EQ(db_->error("SELECT pose_svg(4, 0)"), "pose_svg: " + not_indexed);
    EXPECT_EQ(db_->error("SELECT motion_svg(4, 0, 3)"), "motion_svg: " + not_indexed);
    EXPECT_EQ(db_->error("SELECT pose_sketch(4, 0)").rfind("pose_sketch: clip 4 ('clip4') has no figure to make a drawing of", 0),
              0u);
    EXPECT_EQ(db_->error(R"(SELECT pose_svg(1, 0, '{"view": "back"}'))").rfind("pose_svg: option 'view' must be", 0), 0u);
    EXPECT_EQ(db_->error(R"(SELECT motion_svg(1, 0, 5, '{"sketch": {}}'))"),
              "motion_svg: unknown option 'sketch'; the options of motion_svg are view, size, poses");
    EXPECT_EQ(db_->error("SELECT pose_svg(1, 0, 'not json')").rfind("pose_svg: options are not valid JSON: ", 0), 0u);
    EXPECT_EQ(db_->error("SELECT sketch_svg('{\"hed\": [0, 1]}')").rfind("sketch_svg: unknown joint name 'hed'", 0), 0u);
    EXPECT_EQ(db_->error("SELECT pose_svg('one', 0)"), "pose_svg: clip_id must be an integer, got a text value");
    EXPECT_EQ(db_->error("SELECT pose_sketch(1, x'00')"), "pose_sketch: frame must be an integer, got a blob");
    EXPECT_EQ(db_->error("SELECT pose_sketch(1)"), "wrong number of arguments to function pose_sketch()");
}

TEST_F(PictureFunctions, NullClipFrameOrDrawingGivesNullAndNullOptionsTheDefaults) {
    for (const char* sql : {"SELECT pose_svg(NULL, 0)", "SELECT pose_svg(1, NULL)", "SELECT pose_sketch(NULL, 1)",
                            "SELECT motion_svg(1, NULL, 3)", "SELECT motion_svg(1, 0, NULL, '{}')", "SELECT sketch_svg(NULL)"}) {
        const SqlRows rows = db_->rows(sql);
        ASSERT_EQ(rows.size(), 1u) << sql;
        EXPECT_FALSE(rows[0][0]) << sql;
    }
    EXPECT_EQ(db_->value("SELECT pose_svg(1, 2, NULL) = pose_svg(1, 2)"), "1");
    // A NULL clip with bad options is still an error: the options are wrong whatever the clip.
    EXPECT_EQ(db_->error(R"(SELECT pose_svg(NULL, 0, '{"size": 1}'))"),
              "pose_svg: option 'size' must be a whole number from 32 to 4096, got 1");
}

// sketch_search's results drawn in one query, as a page would show them.
TEST_F(PictureFunctions, ResultsOfASearchCanBeDrawnInTheSameQuery) {
    const SqlRows rows = db_->rows(
        "SELECT s.rank, pose_svg(s.clip_id, s.best_frame, json_object('sketch', json(q.drawing))) "
        "FROM (SELECT pose_sketch(1, 12) AS drawing) AS q, sketch_search(q.drawing, '{\"limit\": 3}') AS s ORDER BY s.rank");
    ASSERT_EQ(rows.size(), 3u);
    for (const auto& row : rows) EXPECT_TRUE(read_svg(row[1].value_or("")).parsed);
}

}  // namespace
}  // namespace posesketch
