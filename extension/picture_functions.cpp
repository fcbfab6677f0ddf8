// SQL functions that show what a search found and turn a found frame into a
// query: pose_svg, sketch_svg, motion_svg and pose_sketch. Each reads the
// clip's skeleton and frames back (stored_clip.h) and leaves the figure,
// its projection and the SVG to the core (figure_pose.h, view_plane.h,
// figure_svg.h). A NULL clip, frame or drawing gives NULL; NULL options are
// the defaults; anything else wrong is an error naming it.
#include <cmath>
#include <string>
#include <vector>

#include "function_arguments.h"
#include "sketch.h"
#include "sqlite_api.h"
#include "stored_clip.h"
#include "view_plane.h"

namespace posesketch {

namespace {

constexpr const char* kPoseSketch = "pose_sketch";

// pose_sketch(clip_id, frame): the frame as a drawing, on its own frontal
// plane, pelvis at [0, 0], in the clip's units.
void pose_sketch_function(sqlite3_context* ctx, int, sqlite3_value** argv) {
    run_function(ctx, kPoseSketch, [&] {
        const auto clip_id = integer_argument(argv[0], "clip_id");
        const auto frame = frame_argument(argv[1], "frame");
        if (!clip_id || !frame) return sqlite3_result_null(ctx);
        sqlite3* db = sqlite3_context_db_handle(ctx);
        const StoredClip clip = load_clip(db, *clip_id);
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
    struct Registration {
        const char* name;
        int args;
        int flags;
        void (*function)(sqlite3_context*, int, sqlite3_value**);
    };
    const Registration functions[] = {
        {kPoseSketch, 2, reads, pose_sketch_function},
    };
    for (const Registration& r : functions) {
        const int rc = sqlite3_create_function_v2(db, r.name, r.args, r.flags, nullptr, r.function, nullptr, nullptr,
                                                  nullptr);
        if (rc != SQLITE_OK) return rc;
    }
    return SQLITE_OK;
}

}  // namespace posesketch
