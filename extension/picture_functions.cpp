// SQL functions that show what a search found and turn a found frame into a
// query: pose_svg, sketch_svg, motion_svg and pose_sketch. Each reads the
// clip's skeleton and frames back (stored_clip.h) and leaves the figure,
// its projection and the SVG to the core (figure_pose.h, view_plane.h,
// figure_svg.h). A NULL clip, frame or drawing gives NULL; NULL options are
// the defaults; anything else wrong is an error naming it.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "pictures/figure_svg.h"
#include "pictures/picture_options.h"
#include "pictures/view_plane.h"
#include "query/sketch.h"
#include "sql_translation.h"
#include "sqlite_api.h"
#include "stored_clip.h"

namespace posesketch {

namespace {

constexpr const char* kPoseSketch = "pose_sketch";
constexpr const char* kHasNoFigure = "has no figure to draw";

PictureOptions options_argument(int argc, int index, sqlite3_value** argv, PictureKind kind) {
    if (argc <= index) return {};
    return parse_picture_options(text_argument(argv[index]).value_or(""), kind);
}

// pose_svg(clip_id, frame [, options_json])
void pose_svg_function(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
    const PictureKind kind = PictureKind::pose;
    run_function(ctx, picture_function_name(kind), [&] {
        const auto clip_id = integer_argument(argv[0], "clip_id");
        const auto frame = frame_argument(argv[1], "frame");
        const PictureOptions options = options_argument(argc, 2, argv, kind);
        if (!clip_id || !frame) return sqlite3_result_null(ctx);
        sqlite3* db = sqlite3_context_db_handle(ctx);
        const std::shared_ptr<const StoredClip> stored = clip_cache(ctx).clip(db, *clip_id);
        const StoredClip& clip = *stored;
        clip.check_frame(*frame);
        clip.require_indexed(kHasNoFigure);
        FigureReader reader(db, clip);
        const std::string title = clip.label() + ", frame " + std::to_string(*frame);
        result_text(ctx, pose_svg(reader.figure(*frame), *frame, options.view, options.size,
                                  options.sketch ? &*options.sketch : nullptr, title));
    });
}

// sketch_svg(joints_json [, options_json])
void sketch_svg_function(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
    const PictureKind kind = PictureKind::sketch;
    run_function(ctx, picture_function_name(kind), [&] {
        const auto joints = text_argument(argv[0]);
        const PictureOptions options = options_argument(argc, 1, argv, kind);
        if (!joints) return sqlite3_result_null(ctx);
        const Sketch drawing = parse_sketch_json(*joints, SketchParseOptions{options.y_down});
        result_text(ctx, sketch_svg(drawing, options.size, "drawing"));
    });
}

// The frames a strip shows: n evenly spaced from first to last, both ends
// included; one alone is the middle one.
std::vector<long> strip_frames(long first, long last, int poses) {
    const long count = last - first + 1;
    const long n = std::min<long>(poses, count);
    if (n == 1) return {first + (count - 1) / 2};
    std::vector<long> frames;
    for (long i = 0; i < n; ++i)
        frames.push_back(first + std::lround(static_cast<double>(i) * (last - first) / static_cast<double>(n - 1)));
    return frames;
}

// motion_svg(clip_id, first_frame, last_frame [, options_json])
void motion_svg_function(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
    const PictureKind kind = PictureKind::motion;
    run_function(ctx, picture_function_name(kind), [&] {
        const auto clip_id = integer_argument(argv[0], "clip_id");
        const auto first = frame_argument(argv[1], "first_frame");
        const auto last = frame_argument(argv[2], "last_frame");
        const PictureOptions options = options_argument(argc, 3, argv, kind);
        if (!clip_id || !first || !last) return sqlite3_result_null(ctx);
        sqlite3* db = sqlite3_context_db_handle(ctx);
        const std::shared_ptr<const StoredClip> stored = clip_cache(ctx).clip(db, *clip_id);
        const StoredClip& clip = *stored;
        clip.check_range(*first, *last);
        clip.require_indexed(kHasNoFigure);
        FigureReader reader(db, clip);
        std::vector<StripPose> poses;
        for (long frame : strip_frames(*first, *last, options.poses)) poses.push_back({frame, reader.figure(frame)});
        const std::string title =
            clip.label() + ", frames " + std::to_string(*first) + " to " + std::to_string(*last);
        result_text(ctx, motion_svg(poses, options.view, options.size, title));
    });
}

// pose_sketch(clip_id, frame): the frame as a drawing, on its own frontal
// plane, pelvis at [0, 0], in the clip's units.
void pose_sketch_function(sqlite3_context* ctx, int, sqlite3_value** argv) {
    run_function(ctx, kPoseSketch, [&] {
        const auto clip_id = integer_argument(argv[0], "clip_id");
        const auto frame = frame_argument(argv[1], "frame");
        if (!clip_id || !frame) return sqlite3_result_null(ctx);
        sqlite3* db = sqlite3_context_db_handle(ctx);
        const std::shared_ptr<const StoredClip> stored = clip_cache(ctx).clip(db, *clip_id);
        const StoredClip& clip = *stored;
        clip.check_frame(*frame);
        clip.require_indexed("has no figure to make a drawing of");
        FigureReader reader(db, clip);
        result_text(ctx, sketch_to_json(project_figure(reader.figure(*frame), View::front()).joints));
    });
}

}  // namespace

int register_picture_functions(sqlite3* db) {
    // They read the posesketch tables only: safe wherever SQL may appear.
    const int reads = SQLITE_UTF8 | SQLITE_INNOCUOUS;
    const int pure = reads | SQLITE_DETERMINISTIC;
    struct Registration {
        const char* name;
        int args;
        int flags;
        void (*function)(sqlite3_context*, int, sqlite3_value**);
    };
    const Registration functions[] = {
        {"pose_svg", 2, reads, pose_svg_function},       {"pose_svg", 3, reads, pose_svg_function},
        {"sketch_svg", 1, pure, sketch_svg_function},    {"sketch_svg", 2, pure, sketch_svg_function},
        {"motion_svg", 3, reads, motion_svg_function},   {"motion_svg", 4, reads, motion_svg_function},
        {kPoseSketch, 2, reads, pose_sketch_function},
    };
    // One cache of clips for all of them: a page draws and searches the same clips.
    const auto cache = std::make_shared<ClipCache>();
    for (const Registration& r : functions) {
        const int rc = create_clip_function(db, r.name, r.args, r.flags, r.function, cache);
        if (rc != SQLITE_OK) return rc;
    }
    return SQLITE_OK;
}

}  // namespace posesketch
