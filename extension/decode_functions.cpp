#include "decode_functions.h"

#include <charconv>
#include <string>

#include "features/body_frame.h"
#include "features/frame_encoding.h"
#include "sql_translation.h"

namespace posesketch {

namespace {

// posesketch_float(blob, i): the i-th little-endian float32, NULL when the
// blob has no such float (or is not a blob).
void float_at(sqlite3_context* ctx, int, sqlite3_value** argv) {
    if (sqlite3_value_type(argv[0]) != SQLITE_BLOB || sqlite3_value_type(argv[1]) != SQLITE_INTEGER) {
        sqlite3_result_null(ctx);
        return;
    }
    const auto* blob = static_cast<const unsigned char*>(sqlite3_value_blob(argv[0]));
    const sqlite3_int64 count = sqlite3_value_bytes(argv[0]) / 4;
    const sqlite3_int64 i = sqlite3_value_int64(argv[1]);
    if (i < 0 || i >= count) {
        sqlite3_result_null(ctx);
        return;
    }
    sqlite3_result_double(ctx, read_float32_le(blob + 4 * i));
}

// The bone an argument names: its number 0..9 or its name.
int bone_argument(sqlite3_value* value) {
    if (sqlite3_value_type(value) == SQLITE_INTEGER) {
        const sqlite3_int64 b = sqlite3_value_int64(value);
        return b >= 0 && b < kBoneCount ? static_cast<int>(b) : -1;
    }
    if (sqlite3_value_type(value) == SQLITE_TEXT) {
        // All of the text, a NUL included: 'torso' || char(0) || 'x' names no bone.
        const std::string name = *text_argument(value);
        for (int b = 0; b < kBoneCount; ++b)
            if (name == bone_name(static_cast<Bone>(b))) return b;
    }
    return -1;
}

// posesketch_horizontal_deg(vectors, bone, up_axis) and _vertical_deg: METHOD
// §2's angles of one bone, from a frame_vectors blob.
template <bool kHorizontal>
void bone_angle(sqlite3_context* ctx, int, sqlite3_value** argv) {
    const char* name = kHorizontal ? "posesketch_horizontal_deg" : "posesketch_vertical_deg";
    if (sqlite3_value_type(argv[0]) == SQLITE_NULL) {
        sqlite3_result_null(ctx);
        return;
    }
    const int bone = bone_argument(argv[1]);
    if (bone < 0) {
        result_error(ctx, name, "bone must be 0..9 or a bone name such as 'right_forearm'");
        return;
    }
    const auto up_text = text_argument(argv[2]);
    const auto up = up_text ? up_axis_from_name(*up_text) : std::nullopt;
    if (!up) {
        result_error(ctx, name, "up_axis must be 'y' or 'z'");
        return;
    }
    run_function(ctx, name, [&] {
        const BoneFrame frame = decode_vectors(sqlite3_value_blob(argv[0]), sqlite3_value_bytes(argv[0]));
        const BoneAngles angles = compute_angles(frame, *up);
        sqlite3_result_double(ctx, kHorizontal ? angles.horizontal_deg[bone] : angles.vertical_deg[bone]);
    });
}

// posesketch_frame_values(channels): the raw values of a frames.channels blob
// as a JSON array, each in its shortest round-trip form.
void frame_values(sqlite3_context* ctx, int, sqlite3_value** argv) {
    if (sqlite3_value_type(argv[0]) == SQLITE_NULL) {
        sqlite3_result_null(ctx);
        return;
    }
    run_function(ctx, "posesketch_frame_values", [&] {
        const auto values = decode_channels(sqlite3_value_blob(argv[0]), sqlite3_value_bytes(argv[0]));
        std::string json = "[";
        char text[32];
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (i) json += ',';
            const auto written = std::to_chars(text, text + sizeof text, values[i]);
            json.append(text, written.ptr);
        }
        json += ']';
        result_text(ctx, json);
    });
}

}  // namespace

int register_decode_functions(sqlite3* db) {
    const int flags = SQLITE_UTF8 | SQLITE_DETERMINISTIC | SQLITE_INNOCUOUS;
    int rc = sqlite3_create_function_v2(db, "posesketch_float", 2, flags, nullptr, float_at, nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK)
        rc = sqlite3_create_function_v2(db, "posesketch_horizontal_deg", 3, flags, nullptr, bone_angle<true>, nullptr,
                                        nullptr, nullptr);
    if (rc == SQLITE_OK)
        rc = sqlite3_create_function_v2(db, "posesketch_vertical_deg", 3, flags, nullptr, bone_angle<false>, nullptr,
                                        nullptr, nullptr);
    if (rc == SQLITE_OK)
        rc = sqlite3_create_function_v2(db, "posesketch_frame_values", 1, flags, nullptr, frame_values, nullptr,
                                        nullptr, nullptr);
    return rc;
}

}  // namespace posesketch
