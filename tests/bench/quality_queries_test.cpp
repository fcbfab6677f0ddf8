// The quality benchmark's query generator, scorer, boundary distance and
// nearest-neighbour scan, on hand-built poses and hand-made result lists whose
// answers are worked out here.
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "cell_boundary.h"
#include "corpus.h"
#include "deterministic_random.h"
#include "nearest_neighbour_scan.h"
#include "quality_scores.h"
#include "query/closest_frame.h"
#include "query_generator.h"

namespace posesketch::quality {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::dvec2 joint(const Sketch& s, Role r) { return *s.joints[static_cast<int>(r)]; }
void set_bone(BoneFrame& f, Bone b, glm::vec3 v) { f.bones[static_cast<int>(b)] = v; }
double degrees_between(glm::dvec2 a, glm::dvec2 b) {
    return std::abs(std::atan2(a.x * b.y - a.y * b.x, a.x * b.x + a.y * b.y)) * 180.0 / kPi;
}

// A T-pose facing +X with +Y up: the performer's left is up × front = -Z.
// Torso 50 long, so the drawing's scale is exactly 2.
DrawablePose t_pose_facing_x() {
    DrawablePose p;
    p.frame.root_vector = {1.0f, 0.0f, 0.0f};
    set_bone(p.frame, Bone::torso, {0, 50, 0});
    set_bone(p.frame, Bone::head, {0, 20, 0});
    set_bone(p.frame, Bone::left_upper_arm, {0, 0, -30});
    set_bone(p.frame, Bone::left_forearm, {0, 0, -25});
    set_bone(p.frame, Bone::right_upper_arm, {0, 0, 30});
    set_bone(p.frame, Bone::right_forearm, {0, 0, 25});
    set_bone(p.frame, Bone::left_thigh, {0, -45, 0});
    set_bone(p.frame, Bone::left_shin, {0, -40, 0});
    set_bone(p.frame, Bone::right_thigh, {0, -45, 0});
    set_bone(p.frame, Bone::right_shin, {0, -40, 0});
    p.neck_to_left_shoulder = {0, 0, -15};
    p.neck_to_right_shoulder = {0, 0, 15};
    p.pelvis_to_left_hip = {0, 0, -10};
    p.pelvis_to_right_hip = {0, 0, 10};
    return p;
}

DrawingStyle exact_style() {
    DrawingStyle s;
    s.length_min = s.length_max = 1.0;
    return s;
}

TEST(QueryGenerator, TPoseFacingXGivesHorizontalArmsWithTheLeftArmOnTheViewersRight) {
    DeterministicRandom random(1);
    const auto q = draw_query(t_pose_facing_x(), UpAxis::y, exact_style(), random);
    ASSERT_TRUE(q);
    const Sketch& s = q->sketch;
    // Hand-worked: x = 2 × (component along -Z), y = 2 × (component along +Y).
    EXPECT_EQ(joint(s, Role::pelvis), glm::dvec2(0, 0));
    EXPECT_EQ(joint(s, Role::neck), glm::dvec2(0, 100));
    EXPECT_EQ(joint(s, Role::head), glm::dvec2(0, 140));
    EXPECT_EQ(joint(s, Role::left_shoulder), glm::dvec2(30, 100));
    EXPECT_EQ(joint(s, Role::left_elbow), glm::dvec2(90, 100));
    EXPECT_EQ(joint(s, Role::left_wrist), glm::dvec2(140, 100));
    EXPECT_EQ(joint(s, Role::right_shoulder), glm::dvec2(-30, 100));
    EXPECT_EQ(joint(s, Role::right_elbow), glm::dvec2(-90, 100));
    EXPECT_EQ(joint(s, Role::right_wrist), glm::dvec2(-140, 100));
    EXPECT_EQ(joint(s, Role::left_hip), glm::dvec2(20, 0));
    EXPECT_EQ(joint(s, Role::left_knee), glm::dvec2(20, -90));
    EXPECT_EQ(joint(s, Role::left_ankle), glm::dvec2(20, -170));
    EXPECT_EQ(joint(s, Role::right_ankle), glm::dvec2(-20, -170));
    // The JSON is what sketch_search receives; it must parse to the same figure.
    const Sketch reparsed = parse_sketch_json(q->joints_json);
    for (int r = 0; r < kRoleCount; ++r) EXPECT_EQ(*reparsed.joints[r], *s.joints[r]) << role_name(static_cast<Role>(r));
}

TEST(QueryGenerator, ZUpTPoseFacingMinusYKeepsTheLeftArmOnTheViewersRight) {
    // A Z-up performer facing -Y has left = +Z × -Y = +X.
    DrawablePose p = t_pose_facing_x();
    p.frame.root_vector = {0.0f, -1.0f, 0.0f};
    for (auto& b : p.frame.bones) b = {-b.z, 0.0f, b.y};  // Y-up T-pose turned onto Z-up with left +X
    DeterministicRandom random(1);
    const auto q = draw_query(p, UpAxis::z, exact_style(), random);
    ASSERT_TRUE(q);
    EXPECT_EQ(joint(q->sketch, Role::neck), glm::dvec2(0, 100));
    EXPECT_GT(joint(q->sketch, Role::left_wrist).x, 0.0);
    EXPECT_LT(joint(q->sketch, Role::right_wrist).x, 0.0);
    EXPECT_EQ(*q->sketch.bone(Bone::left_forearm), glm::dvec2(50, 0));
}

// An arbitrary pose: every bone a different direction, facing 37° from +Z.
DrawablePose odd_pose() {
    DrawablePose p;
    const double a = 37.0 * kPi / 180.0;
    p.frame.root_vector = {static_cast<float>(std::sin(a)), 0.0f, static_cast<float>(std::cos(a))};
    const float dirs[kBoneCount][3] = {{-9, -20, 4},  {-3, -18, 12}, {14, -5, 10}, {8, 16, 3},  {-4, -40, 9},
                                       {-2, -38, -12}, {5, -41, -3}, {6, -30, 22}, {3, 48, 7}, {1, 19, 4}};
    for (int b = 0; b < kBoneCount; ++b) p.frame.bones[b] = {dirs[b][0], dirs[b][1], dirs[b][2]};
    p.neck_to_left_shoulder = {12, -2, -5};
    p.neck_to_right_shoulder = {-12, -2, 5};
    p.pelvis_to_left_hip = {8, 0, -3};
    p.pelvis_to_right_hip = {-8, 0, 3};
    return p;
}

// The frontal projection of METHOD §4, computed here on its own.
glm::dvec2 expected_projection(const BoneFrame& f, int bone) {
    const glm::dvec3 r = glm::normalize(glm::dvec3(f.root_vector));  // unit as float, not as double
    const glm::dvec3 left(r.z, 0.0, -r.x);                           // (0,1,0) × (rx, 0, rz)
    const glm::dvec3 v(f.bones[bone]);
    return {v.x * left.x + v.z * left.z, v.y};
}

TEST(QueryGenerator, NoJitterAndUnitLengthsReproduceTheExactFrontalProjection) {
    const DrawablePose p = odd_pose();
    DeterministicRandom random(7);
    const auto q = draw_query(p, UpAxis::y, exact_style(), random);
    ASSERT_TRUE(q);
    const double scale = 100.0 / glm::length(glm::dvec3(p.frame.bones[static_cast<int>(Bone::torso)]));
    for (int b = 0; b < kBoneCount; ++b) {
        const glm::dvec2 want = expected_projection(p.frame, b) * scale;
        const glm::dvec2 got = *q->sketch.bone(static_cast<Bone>(b));
        EXPECT_NEAR(got.x, want.x, 1e-9) << bone_name(static_cast<Bone>(b));
        EXPECT_NEAR(got.y, want.y, 1e-9) << bone_name(static_cast<Bone>(b));
    }
    // And the ranking's shape distance between the drawing and its frame is 0.
    EXPECT_NEAR(shape_distance(q->sketch, p.frame, UpAxis::y), 0.0, 1e-9);
}

TEST(QueryGenerator, JitterAndLengthsStayInTheirRangesAndUseThem) {
    const DrawablePose p = odd_pose();
    DrawingStyle style;
    style.jitter_deg = 10.0;
    double largest_angle = 0.0, smallest_ratio = 9.0, largest_ratio = 0.0;
    int clockwise = 0, counter_clockwise = 0;
    for (int seed = 0; seed < 200; ++seed) {
        DeterministicRandom random(static_cast<std::uint64_t>(seed));
        const auto q = draw_query(p, UpAxis::y, style, random);
        ASSERT_TRUE(q);
        const double scale = 100.0 / glm::length(glm::dvec3(p.frame.bones[static_cast<int>(Bone::torso)]));
        for (int b = 0; b < kBoneCount; ++b) {
            const glm::dvec2 exact = expected_projection(p.frame, b) * scale;
            const glm::dvec2 drawn = *q->sketch.bone(static_cast<Bone>(b));
            const double angle = degrees_between(exact, drawn);
            const double cross = exact.x * drawn.y - exact.y * drawn.x;
            (cross > 0 ? counter_clockwise : clockwise) += 1;
            largest_angle = std::max(largest_angle, angle);
            const double ratio = glm::length(drawn) / glm::length(exact);
            smallest_ratio = std::min(smallest_ratio, ratio);
            largest_ratio = std::max(largest_ratio, ratio);
        }
    }
    EXPECT_LE(largest_angle, 10.0 + 1e-9);
    EXPECT_GT(largest_angle, 9.5);  // 2000 uniform draws nearly reach the edge
    EXPECT_GE(smallest_ratio, 0.6 - 1e-9);
    EXPECT_LT(smallest_ratio, 0.65);
    EXPECT_LE(largest_ratio, 1.4 + 1e-9);
    EXPECT_GT(largest_ratio, 1.35);
    // Both ways, about equally often (binomial 2000, sd about 22).
    EXPECT_NEAR(clockwise, 1000, 120);
    EXPECT_NEAR(counter_clockwise, 1000, 120);
}

TEST(QueryGenerator, NormalJitterHasTheStandardDeviationAsked) {
    const DrawablePose p = odd_pose();
    DrawingStyle style;
    style.jitter_deg = 10.0;
    style.normal_jitter = true;
    style.length_min = style.length_max = 1.0;
    const double scale = 100.0 / glm::length(glm::dvec3(p.frame.bones[static_cast<int>(Bone::torso)]));
    double sum = 0.0, sum_sq = 0.0;
    int n = 0, beyond = 0;
    for (int seed = 0; seed < 400; ++seed) {
        DeterministicRandom random(static_cast<std::uint64_t>(seed));
        const auto q = draw_query(p, UpAxis::y, style, random);
        ASSERT_TRUE(q);
        for (int b = 0; b < kBoneCount; ++b) {
            const glm::dvec2 exact = expected_projection(p.frame, b) * scale;
            const glm::dvec2 drawn = *q->sketch.bone(static_cast<Bone>(b));
            const double cross = exact.x * drawn.y - exact.y * drawn.x;
            const double signed_deg = (cross < 0 ? -1.0 : 1.0) * degrees_between(exact, drawn);
            sum += signed_deg;
            sum_sq += signed_deg * signed_deg;
            beyond += std::abs(signed_deg) > 10.0 ? 1 : 0;
            ++n;
        }
    }
    const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.5);  // standard error 10/sqrt(4000) = 0.16
    EXPECT_NEAR(sd, 10.0, 0.5);
    // About 31.7% of a normal lies beyond one standard deviation.
    EXPECT_NEAR(static_cast<double>(beyond) / n, 0.317, 0.03);
}

TEST(QueryGenerator, OneSeedGivesOneDrawing) {
    DrawingStyle style;
    style.jitter_deg = 20.0;
    DeterministicRandom a(42), b(42), c(43);
    const auto qa = draw_query(odd_pose(), UpAxis::y, style, a);
    const auto qb = draw_query(odd_pose(), UpAxis::y, style, b);
    const auto qc = draw_query(odd_pose(), UpAxis::y, style, c);
    EXPECT_EQ(qa->joints_json, qb->joints_json);
    EXPECT_NE(qa->joints_json, qc->joints_json);
}

TEST(QueryGenerator, TurnRotatesTheBodyBeforeProjecting) {
    // T-pose facing +Z (left = +X). Turned by +30° about +Y, the left arm
    // (+X) swings to (cos 30°, 0, -sin 30°): its drawing shortens to cos 30°.
    DrawablePose p = t_pose_facing_x();
    p.frame.root_vector = {0.0f, 0.0f, 1.0f};
    for (auto& b : p.frame.bones) b = {-b.z, b.y, b.x};
    DrawingStyle style = exact_style();
    style.turn_deg = 30.0;
    DeterministicRandom random(3);
    const auto q = draw_query(p, UpAxis::y, style, random);
    ASSERT_TRUE(q);
    const glm::dvec2 left_upper = *q->sketch.bone(Bone::left_upper_arm);
    EXPECT_NEAR(left_upper.x, 60.0 * std::cos(30.0 * kPi / 180.0), 1e-9);
    EXPECT_NEAR(left_upper.y, 0.0, 1e-9);
    // The right side comes toward the viewer: turning a vector along -X by
    // +30° gives a positive Z (toward a viewer in front, at +Z).
    EXPECT_GT(turn_about_up({-1, 0, 0}, UpAxis::y, 30.0).z, 0.0);
    // At 90° the arms point along the line of sight: not drawable.
    EXPECT_TRUE(drawable(p, UpAxis::y, 30.0));
    EXPECT_FALSE(drawable(p, UpAxis::y, 90.0));
}

TEST(QueryGenerator, ABoneAlongTheLineOfSightMakesTheFrameUndrawable) {
    DrawablePose p = t_pose_facing_x();
    // Facing +X, the viewer looks along -X: a forearm reaching forward.
    set_bone(p.frame, Bone::right_forearm, {25, 0, 2});  // projects to 2/25.08 < 0.1 of it
    EXPECT_FALSE(drawable(p, UpAxis::y, 0.0));
    DeterministicRandom random(1);
    EXPECT_FALSE(draw_query(p, UpAxis::y, exact_style(), random));
    set_bone(p.frame, Bone::right_forearm, {25, 0, 3});  // 3/25.18 > 0.1: still drawable
    EXPECT_TRUE(drawable(p, UpAxis::y, 0.0));
    set_bone(p.frame, Bone::head, {0, 0, 0});
    EXPECT_FALSE(drawable(p, UpAxis::y, 0.0));
}

TEST(DeterministicRandom, StaysInRangeAndRepeats) {
    DeterministicRandom a(5), b(5);
    for (int i = 0; i < 1000; ++i) {
        const double u = a.unit();
        EXPECT_GE(u, 0.0);
        EXPECT_LT(u, 1.0);
        EXPECT_EQ(u, b.unit());
        EXPECT_LT(a.below(7), 7u);
        b.below(7);
    }
    EXPECT_NE(mix_seed(1, 0), mix_seed(1, 1));
    EXPECT_NE(mix_seed(1, 0), mix_seed(2, 0));
}

// ---- scorer -----------------------------------------------------------------

RankedResult result(int clip, long start, long end, double distance = 0.0) {
    RankedResult r;
    r.clip = clip;
    r.start_frame = start;
    r.end_frame = end;
    r.best_frame = start;
    r.best_frame_distance_deg = distance;
    return r;
}

TEST(QualityScores, HitWindowIsAQuarterSecondOfFrames) {
    EXPECT_EQ(hit_window_frames(1.0 / 120.0), 30);
    EXPECT_EQ(hit_window_frames(1.0 / 60.0), 15);
    EXPECT_EQ(hit_window_frames(0.0333333), 8);  // 7.5 frames rounds up
    EXPECT_EQ(hit_window_frames(1.0), 0);
    EXPECT_THROW(hit_window_frames(0.0), std::invalid_argument);
}

TEST(QualityScores, APoseHitIsTheSourceClipWithinTheWindow) {
    const QueryTarget t{4, 118, 8};
    EXPECT_TRUE(is_pose_hit(result(4, 100, 110), t));    // 110 + 8 = 118
    EXPECT_FALSE(is_pose_hit(result(4, 100, 109), t));   // 117 < 118
    EXPECT_TRUE(is_pose_hit(result(4, 126, 130), t));    // 126 - 8 = 118
    EXPECT_FALSE(is_pose_hit(result(4, 127, 130), t));
    EXPECT_TRUE(is_pose_hit(result(4, 118, 118), t));
    EXPECT_FALSE(is_pose_hit(result(5, 100, 130), t));   // another clip
    const QueryTarget exact{4, 118, 0};
    EXPECT_FALSE(is_pose_hit(result(4, 100, 117), exact));
    EXPECT_TRUE(is_pose_hit(result(4, 100, 118), exact));
}

TEST(QualityScores, FirstHitRankAndTally) {
    const QueryTarget t{1, 50, 8};
    const std::vector<RankedResult> list = {result(0, 50, 60), result(1, 0, 10), result(1, 45, 55),
                                            result(1, 50, 50)};
    EXPECT_EQ(first_pose_hit(list, t, 10), 3);
    EXPECT_EQ(first_pose_hit(list, t, 2), 0);
    EXPECT_EQ(first_pose_hit({}, t, 10), 0);

    const std::vector<RankedResult> shapes = {result(0, 0, 0, 35.0), result(0, 0, 0, 20.0)};
    EXPECT_EQ(first_shape_hit(shapes, 10), 2);  // 20° counts
    EXPECT_EQ(first_shape_hit(shapes, 1), 0);

    RankTally tally;
    for (int rank : {1, 3, 0, 7, 11}) tally.add(rank);
    EXPECT_EQ(tally.queries, 5);
    EXPECT_DOUBLE_EQ(tally.hit_at(1), 1.0 / 5);
    EXPECT_DOUBLE_EQ(tally.hit_at(5), 2.0 / 5);
    EXPECT_DOUBLE_EQ(tally.hit_at(10), 3.0 / 5);
    EXPECT_DOUBLE_EQ(tally.mean_reciprocal_rank(), (1.0 + 1.0 / 3 + 1.0 / 7) / 5);
    EXPECT_THROW(tally.hit_at(3), std::invalid_argument);
}

TEST(QualityScores, LabelPrecisionCountsOtherClipsWithTheLabelOverTheDepth) {
    const std::vector<std::string> labels = {"kick", "kick", "punch", "", "kick"};
    const QueryTarget t{0, 10, 8};
    // Own clip (0) never counts, unlabelled (3) and other labels (2) miss.
    const std::vector<RankedResult> list = {result(0, 0, 20), result(1, 0, 5), result(2, 0, 5),
                                            result(3, 0, 5), result(4, 0, 5), result(1, 9, 9)};
    EXPECT_DOUBLE_EQ(label_precision(list, t, labels, 10), 3.0 / 10);
    EXPECT_DOUBLE_EQ(label_precision(list, t, labels, 2), 1.0 / 2);
    EXPECT_THROW(label_precision(list, {3, 0, 0}, labels, 10), std::invalid_argument);
}

TEST(QualityScores, DistinctResultsPassOverRepeatsOfTheSameMoment) {
    const std::vector<long> windows = {8, 30};
    auto at = [](int clip, long best) {
        RankedResult r = result(clip, best - 2, best + 2);
        r.best_frame = best;
        return r;
    };
    // Clip 0: 100 kept, 107 repeats it (7 < 8), 108 does not; clip 1 has its
    // own window; other clips never repeat each other.
    const std::vector<RankedResult> list = {at(0, 100), at(0, 107), at(1, 100), at(0, 108), at(1, 129),
                                            at(1, 130), at(0, 93)};
    const auto kept = distinct_results(list, windows, 10);
    ASSERT_EQ(kept.size(), 4u);
    EXPECT_EQ(kept[0].best_frame, 100);
    EXPECT_EQ(kept[1].clip, 1);
    EXPECT_EQ(kept[2].best_frame, 108);
    EXPECT_EQ(kept[3].best_frame, 130);
    EXPECT_EQ(distinct_results(list, windows, 2).size(), 2u);
}

// ---- boundary distance ------------------------------------------------------

glm::dvec2 at_angle(double deg) { return {std::cos(deg * kPi / 180.0), std::sin(deg * kPi / 180.0)}; }

TEST(CellBoundary, WithNinetyDegreeCellsItIsTheAngleToTheNearestAxis) {
    const BoneCells cells;  // 90 × 90
    EXPECT_NEAR(boundary_distance_deg(at_angle(3.0), cells, 0.0, 20.0), 3.0, 1e-4);
    EXPECT_NEAR(boundary_distance_deg(at_angle(-4.0), cells, 0.0, 20.0), 4.0, 1e-4);
    EXPECT_NEAR(boundary_distance_deg(at_angle(100.0), cells, 0.0, 20.0), 10.0, 1e-4);
    EXPECT_NEAR(boundary_distance_deg(at_angle(252.5), cells, 0.0, 20.0), 17.5, 1e-4);
    EXPECT_EQ(boundary_distance_deg({0.0, 1.0}, cells, 0.0, 20.0), 0.0);   // on the axis
    EXPECT_EQ(boundary_distance_deg({-1.0, 0.0}, cells, 0.0, 20.0), 0.0);
    EXPECT_TRUE(std::isinf(boundary_distance_deg(at_angle(45.0), cells, 0.0, 20.0)));

    EXPECT_EQ(boundary_bin(4.99), BoundaryBin::under_5);
    EXPECT_EQ(boundary_bin(5.0), BoundaryBin::from_5_to_15);
    EXPECT_EQ(boundary_bin(15.0), BoundaryBin::from_5_to_15);
    EXPECT_EQ(boundary_bin(15.01), BoundaryBin::over_15);
}

TEST(CellBoundary, ASketchTakesItsNearestBone) {
    DeterministicRandom random(1);
    DrawablePose p = t_pose_facing_x();
    // Arms horizontal: 0° from the axis; lift them all by 30° and tilt the
    // left forearm 6° off its upper arm.
    const double c = std::cos(30.0 * kPi / 180.0) * 30, s = std::sin(30.0 * kPi / 180.0) * 30;
    set_bone(p.frame, Bone::left_upper_arm, {0, static_cast<float>(s), static_cast<float>(-c)});
    set_bone(p.frame, Bone::right_upper_arm, {0, static_cast<float>(s), static_cast<float>(c)});
    set_bone(p.frame, Bone::right_forearm, {0, static_cast<float>(s), static_cast<float>(c)});
    const double t = std::tan(36.0 * kPi / 180.0);
    set_bone(p.frame, Bone::left_forearm, {0, static_cast<float>(30 * t), -30});
    // The vertical torso, head and legs lie on an axis: distance 0.
    const auto q = draw_query(p, UpAxis::y, exact_style(), random);
    ASSERT_TRUE(q);
    EXPECT_EQ(sketch_boundary_distance_deg(q->sketch, IndexConfig{}, 20.0), 0.0);

    // Tilt every vertical bone 8° sideways: now the nearest is those 8°.
    for (Bone b : {Bone::torso, Bone::head, Bone::left_thigh, Bone::left_shin, Bone::right_thigh,
                   Bone::right_shin}) {
        glm::vec3& v = p.frame.bones[static_cast<int>(b)];
        const double len = glm::length(glm::dvec3(v));
        const double sign = v.y > 0 ? 1.0 : -1.0;
        v = {0, static_cast<float>(sign * len * std::cos(8.0 * kPi / 180.0)),
             static_cast<float>(-len * std::sin(8.0 * kPi / 180.0))};
    }
    const auto q2 = draw_query(p, UpAxis::y, exact_style(), random);
    ASSERT_TRUE(q2);
    EXPECT_NEAR(sketch_boundary_distance_deg(q2->sketch, IndexConfig{}, 20.0), 8.0, 1e-3);
}

// ---- nearest-neighbour scan -------------------------------------------------

TEST(NearestNeighbourScan, FindsTheClosestFramesAQuarterSecondApart) {
    Corpus corpus;
    corpus.folders = {"f"};
    // Clip 0 at 4 fps (window 1 frame): frames whose left forearm swings
    // from pointing down-left to up; clip 1 at 120 fps (window 30 frames).
    for (int c = 0; c < 2; ++c) {
        CorpusClip clip;
        clip.folder = "f";
        clip.frame_time = c == 0 ? 0.25 : 1.0 / 120.0;
        const int frames = c == 0 ? 10 : 100;
        for (int f = 0; f < frames; ++f) {
            DrawablePose p = t_pose_facing_x();
            const double deg = c == 0 ? -80.0 + 10.0 * f : 25.0 + 0.1 * f;
            set_bone(p.frame, Bone::left_forearm,
                     {0, static_cast<float>(25 * std::sin(deg * kPi / 180.0)),
                      static_cast<float>(-25 * std::cos(deg * kPi / 180.0))});
            clip.poses.push_back(p);
        }
        corpus.frame_count += frames;
        corpus.clips.push_back(clip);
    }
    const NearestNeighbourScan scan(corpus);

    // Draw clip 0's frame 3 (forearm at -50°) exactly.
    DeterministicRandom random(1);
    const auto q = draw_query(corpus.clips[0].poses[3], UpAxis::y, exact_style(), random);
    ASSERT_TRUE(q);
    const auto found = scan.nearest(q->sketch, 4);
    ASSERT_EQ(found.size(), 4u);
    EXPECT_EQ(found[0].clip, 0);
    EXPECT_EQ(found[0].best_frame, 3);
    EXPECT_NEAR(found[0].best_frame_distance_deg, 0.0, 1e-9);
    // Then frames 2 and 4 (10° off on one bone of ten: 1°; float vectors
    // decide their order), then frame 1 or 5 (2°), before clip 1's best
    // (75° off: 7.5°).
    EXPECT_EQ((std::set<long>{found[1].best_frame, found[2].best_frame}), (std::set<long>{2, 4}));
    EXPECT_NEAR(found[1].best_frame_distance_deg, 1.0, 1e-4);
    EXPECT_EQ(found[3].clip, 0);
    EXPECT_TRUE(found[3].best_frame == 1 || found[3].best_frame == 5) << found[3].best_frame;
    EXPECT_NEAR(found[3].best_frame_distance_deg, 2.0, 1e-4);
    // Every distance equals the ranking's shape distance of that frame.
    for (const auto& r : found)
        EXPECT_NEAR(r.best_frame_distance_deg,
                    shape_distance(q->sketch, corpus.clips[r.clip].poses[r.best_frame].frame, UpAxis::y), 1e-9);

    // Clip 1's frames lie within 0.25 s of each other: only one of them comes back.
    const auto q1 = draw_query(corpus.clips[1].poses[50], UpAxis::y, exact_style(), random);
    const auto near1 = scan.nearest(q1->sketch, 10);
    std::set<long> clip1_frames;
    for (const auto& r : near1)
        if (r.clip == 1) clip1_frames.insert(r.best_frame);
    ASSERT_FALSE(clip1_frames.empty());
    EXPECT_EQ(near1[0].clip, 1);
    EXPECT_EQ(near1[0].best_frame, 50);
    for (long f : clip1_frames) EXPECT_TRUE(f == 50 || std::labs(f - 50) >= 30) << f;
}

}  // namespace
}  // namespace posesketch::quality
