#include "query/closest_frame.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "index/segment_index.h"

namespace posesketch {
namespace {

Sketch right_arm_sketch() {
    Sketch s;
    s.joints[int(Role::right_shoulder)] = glm::dvec2(0.0, 0.0);
    s.joints[int(Role::right_elbow)] = glm::dvec2(-1.0, 0.0);  // out to the figure's right
    return s;
}

BoneFrame frame_with(glm::vec3 upper_arm, glm::vec3 root = {0.0f, 0.0f, 1.0f}) {
    BoneFrame f{};
    f.root_vector = root;
    f.bones[int(Bone::right_upper_arm)] = upper_arm;
    return f;
}

TEST(ShapeDistance, HandWorkedAngles) {
    const Sketch s = right_arm_sketch();
    // Facing +Z with +Y up, the performer's right is -X: the drawn direction.
    EXPECT_NEAR(shape_distance(s, frame_with({-1, 0, 0}), UpAxis::y), 0.0, 1e-12);
    // Depth does not count; raised by 45 degrees in the frontal plane does.
    EXPECT_NEAR(shape_distance(s, frame_with({-1, 1, 5}), UpAxis::y), 45.0, 1e-12);
    EXPECT_NEAR(shape_distance(s, frame_with({1, 0, 0}), UpAxis::y), 180.0, 1e-12);
    // Pointing at the viewer: no direction in the drawing plane.
    EXPECT_NEAR(shape_distance(s, frame_with({0, 0, 1}), UpAxis::y), 90.0, 1e-12);
    // Turned to face +X: the performer's right is +Z.
    EXPECT_NEAR(shape_distance(s, frame_with({0, 0, 1}, {1, 0, 0}), UpAxis::y), 0.0, 1e-12);
    // A root vector off the ground plane is projected onto it first.
    EXPECT_NEAR(shape_distance(s, frame_with({-1, 0, 0}, {0, 0.5f, 1}), UpAxis::y), 0.0, 1e-6);
}

TEST(ShapeDistance, ZUp) {
    const Sketch s = right_arm_sketch();
    // Z up, facing -Y: left is up x front = +Z x -Y = +X, so right is -X.
    EXPECT_NEAR(shape_distance(s, frame_with({-1, 0, 0}, {0, -1, 0}), UpAxis::z), 0.0, 1e-12);
    EXPECT_NEAR(shape_distance(s, frame_with({0, 0, 1}, {0, -1, 0}), UpAxis::z), 90.0, 1e-12);
    EXPECT_NEAR(shape_distance(s, frame_with({-1, 0, -1}, {0, -1, 0}), UpAxis::z), 45.0, 1e-6);
}

TEST(ShapeDistance, MeanOverEveryDrawnBone) {
    Sketch s = right_arm_sketch();
    s.joints[int(Role::right_wrist)] = glm::dvec2(-1.0, -1.0);  // forearm straight down
    BoneFrame f = frame_with({-1, 1, 0});                     // upper arm 45 degrees off
    f.bones[int(Bone::right_forearm)] = glm::vec3(0, -1, 0);  // forearm exact
    EXPECT_NEAR(shape_distance(s, f, UpAxis::y), 22.5, 1e-9);
    EXPECT_THROW(shape_distance(Sketch{}, f, UpAxis::y), std::invalid_argument);
}

std::vector<DirectionCell> cells_of(const std::vector<BoneFrame>& frames, UpAxis up) {
    std::vector<DirectionCell> cells;
    for (const BoneFrame& f : frames) {
        const auto row = frame_direction_cells(f, up);
        cells.insert(cells.end(), row.begin(), row.end());
    }
    return cells;
}

// The drawn arm points at 180° (the figure's right, drawn to the left): its
// cell 32768 scores half a cell from the cell's middle.
constexpr double kHalfCell = kDegreesPerCell / 2;

TEST(ClosestFrame, FromTheCellsEarliestOnTies) {
    const Sketch s = right_arm_sketch();
    const DrawingCells drawing(s);
    const std::vector<BoneFrame> frames = {frame_with({0, 0, 1}), frame_with({-1, 1, 0}), frame_with({-2, 0, 0}),
                                           frame_with({-1, 0, 3}), frame_with({1, 1, 0})};
    const auto cells = cells_of(frames, UpAxis::y);
    // Frames 12 and 13 point the same way (depth does not count): the earlier wins.
    const ShapeFit fit = closest_frame(drawing, cells.data(), 10, 14);
    EXPECT_EQ(fit.best_frame, 12);
    EXPECT_NEAR(fit.score, kHalfCell, 1e-12);
    EXPECT_EQ(fit.units, 0x8000u);
    // One frame at a time: pointing at the viewer is 90°, raised by 45° is 45°.
    EXPECT_NEAR(closest_frame(drawing, cells.data(), 10, 10).score, 90.0, 1e-12);
    EXPECT_NEAR(closest_frame(drawing, cells.data() + kBoneCount, 11, 11).score, 45.0, kHalfCell + 1e-12);
    EXPECT_EQ(closest_frame(drawing, cells.data() + kBoneCount, 11, 11).best_frame, 11);
}

// Within a limit: nothing above it, a score equal to it kept (it may still
// win a tie on clip order), and the same frame as without a limit.
TEST(ClosestFrame, WithinALimit) {
    const DrawingCells drawing(right_arm_sketch());
    const std::vector<BoneFrame> frames = {frame_with({-1, 1, 0}), frame_with({0, 0, 1}), frame_with({-2, 0, 0}),
                                           frame_with({-1, 0, 3})};
    const auto cells = cells_of(frames, UpAxis::y);
    const ShapeFit best = closest_frame(drawing, cells.data(), 0, 3);
    EXPECT_EQ(best.best_frame, 2);
    EXPECT_FALSE(closest_frame_within(drawing, cells.data(), 0, 3, best.units - 1));
    const auto at_limit = closest_frame_within(drawing, cells.data(), 0, 3, best.units);
    ASSERT_TRUE(at_limit);
    EXPECT_EQ(at_limit->best_frame, 2);  // frame 3 ties it: the earlier wins
    EXPECT_EQ(at_limit->units, best.units);
    // Only frame 0 (45°) and frame 1 (90°): the limit between them keeps frame 0.
    const auto first_two = closest_frame_within(drawing, cells.data(), 0, 1, kRightAngleUnits);
    ASSERT_TRUE(first_two);
    EXPECT_EQ(first_two->best_frame, 0);
    EXPECT_NEAR(first_two->score, 45.0, kHalfCell + 1e-12);
}

// Clip 4 holds frames 20.. of `stored`, Z up; asked for more, it returns what it has.
class StoredFrames : public FrameSource {
public:
    explicit StoredFrames(std::vector<BoneFrame> stored) : stored_(std::move(stored)) {}
    void frames(std::int64_t clip_id, long start, long end, std::vector<BoneFrame>& out) override {
        EXPECT_EQ(clip_id, 4);
        ++reads;
        for (long f = start; f <= end && f - 20 < long(stored_.size()); ++f) out.push_back(stored_.at(f - 20));
    }
    double frame_time(std::int64_t) override { return 0.1; }
    UpAxis up_axis(std::int64_t) override { return UpAxis::z; }

    int reads = 0;
    const std::vector<BoneFrame>& stored() const { return stored_; }

private:
    std::vector<BoneFrame> stored_;
};

StoredFrames z_up_frames() {
    // Z up, facing -Y: the drawn direction is -X (ShapeDistance.ZUp).
    return StoredFrames({frame_with({0, 0, 1}, {0, -1, 0}), frame_with({-1, 0, -1}, {0, -1, 0}),
                         frame_with({-1, 0, 0}, {0, -1, 0})});
}

TEST(ClosestFrame, ReadsTheRunThroughAFrameSource) {
    const DrawingCells drawing(right_arm_sketch());
    StoredFrames source = z_up_frames();
    std::vector<BoneFrame> buffer = {frame_with({1, 0, 0})};  // left over from an earlier run
    const ShapeFit fit = closest_frame(drawing, source, 4, 20, 21, buffer);
    EXPECT_EQ(fit.best_frame, 21);
    EXPECT_NEAR(fit.score, 45.0, kHalfCell + 1e-9);
    EXPECT_EQ(buffer.size(), 2u);
    try {
        closest_frame(drawing, source, 4, 21, 23, buffer);
        ADD_FAILURE() << "no error for a missing frame";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "frame vectors of clip 4 frames 21..23 are missing (got 2 of 3); rebuild the index");
    }
}

// An index holding clip 4's frames 20..22, with or without their cells.
void index_clip_4(SegmentIndex& index, const std::vector<BoneFrame>& frames, bool with_cells) {
    const auto cells = cells_of(frames, UpAxis::z);
    for (int p = 0; p < kPartCount; ++p) {
        std::vector<std::uint16_t> part_cells;  // the part's two bones, frame by frame
        for (std::size_t f = 0; f < frames.size(); ++f)
            for (Bone b : part_bones(static_cast<Part>(p))) part_cells.push_back(cells[f * kBoneCount + int(b)]);
        // Frames 0..19 hold another key, so that the clip's every frame has a segment.
        index.add(static_cast<Part>(p), 1, 4, 0, 19, with_cells ? std::vector<std::uint16_t>(40, 77).data() : nullptr);
        index.add(static_cast<Part>(p), 2, 4, 20, 22, with_cells ? part_cells.data() : nullptr);
    }
    index.finish();
}

TEST(ClosestFrame, FromTheIndexCellsWithoutReadingAFrame) {
    const DrawingCells drawing(right_arm_sketch());
    std::vector<BoneFrame> buffer;
    for (bool with_cells : {true, false}) {
        StoredFrames source = z_up_frames();
        SegmentIndex index;
        index_clip_4(index, source.stored(), with_cells);
        ASSERT_EQ(index.has_directions(0), with_cells);
        const ShapeFit fit = closest_frame(drawing, index, source, 4, 20, 22, buffer);
        EXPECT_EQ(fit.best_frame, 22);
        EXPECT_NEAR(fit.score, 0.0, kHalfCell + 1e-12);
        // The same answer either way; only the index without cells reads the frames.
        EXPECT_EQ(fit.units, closest_frame(drawing, source, 4, 20, 22, buffer).units);
        EXPECT_EQ(source.reads, with_cells ? 1 : 2) << "with cells: " << with_cells;
    }
}

}  // namespace
}  // namespace posesketch
