#include "clip_tables.h"

namespace posesketch::testing {

namespace {

std::vector<std::string> column(const SqlConnection& db, const std::string& sql, const std::vector<SqlValue>& params) {
    std::vector<std::string> out;
    for (const auto& row : db.rows(sql, params)) out.push_back(row.at(0).value_or("NULL"));
    return out;
}

}  // namespace

ClipTables clip_tables(const SqlConnection& db, std::int64_t clip_id, long first, long last) {
    const std::string id = std::to_string(clip_id);
    const bool range = last >= first;
    // Frames renumbered from the range's first, as an exported range is.
    // In parentheses: || binds tighter than -.
    const std::string frame = "(frame - " + std::to_string(range ? first : 0) + ")";
    const std::string where = " WHERE clip_id = ?1" + (range ? " AND frame BETWEEN ?2 AND ?3" : std::string());
    const std::vector<SqlValue> params = range ? std::vector<SqlValue>{id, std::to_string(first), std::to_string(last)}
                                               : std::vector<SqlValue>{id};
    ClipTables t;
    if (!range) t.clip = db.value("SELECT frame_count || ' ' || printf('%!.17g', frame_time) FROM clips WHERE clip_id = ?", {id});
    t.skeleton = db.value(
        "SELECT signature || ' ' || up_axis || ' ' || role_overrides || ' ' || joint_count || ' ' || channel_count || ' ' || "
        "indexed || ' ' || ifnull(missing_roles, '-') FROM skeletons WHERE skeleton_id = "
        "(SELECT skeleton_id FROM clips WHERE clip_id = ?)",
        {id});
    t.joints = column(db,
                      "SELECT joint_index || ' ' || ifnull(name, '(end)') || ' ' || ifnull(parent_index, '-') || ' ' || "
                      "printf('%!.17g %!.17g %!.17g', offset_x, offset_y, offset_z) || ' ' || channels || ' ' || "
                      "first_channel || ' ' || ifnull(role, '-') FROM joints WHERE skeleton_id = "
                      "(SELECT skeleton_id FROM clips WHERE clip_id = ?) ORDER BY joint_index",
                      {id});
    t.frames = column(db, "SELECT " + frame + " || ' ' || hex(channels) FROM frames" + where + " ORDER BY frame", params);
    t.vectors = column(db, "SELECT " + frame + " || ' ' || hex(vectors) FROM frame_vectors" + where + " ORDER BY frame", params);
    t.keys = column(db,
                    "SELECT " + frame + " || ' ' || right_arm || ' ' || left_arm || ' ' || right_leg || ' ' || left_leg || ' ' || "
                    "torso FROM frame_keys" + where + " ORDER BY frame",
                    params);
    if (!range)
        t.segments = column(db,
                            "SELECT part || ' ' || key || ' ' || start_frame || ' ' || end_frame || ' ' || hex(directions) "
                            "FROM segments WHERE clip_id = ? ORDER BY part, key, start_frame",
                            {id});
    return t;
}

}  // namespace posesketch::testing
