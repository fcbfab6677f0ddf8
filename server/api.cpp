#include "api.h"

#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "base/version.h"
#include "bvh_export.h"
#include "database.h"
#include "json/json_input.h"
#include "pictures/figure_pose.h"
#include "pictures/view_plane.h"
#include "playback.h"
#include "query/search.h"
#include "query/sequence.h"
#include "query/sketch.h"
#include "segment_index_cache.h"
#include "statement.h"
#include "stored_clip.h"

namespace posesketch {

namespace {

using nlohmann::json;

// Levels of arrays and objects a request body may nest: a search needs 3.
constexpr int kMostJsonDepth = 16;
constexpr long kDefaultResults = 12;

[[noreturn]] void bad_request(const std::string& message) { throw ApiError(400, message); }

json parse_body(const std::string& body) {
    if (body.find_first_not_of(" \t\r\n") == std::string::npos)
        bad_request("the request has no body: send a JSON object, e.g. {\"sketch\": {...}}");
    json doc;
    try {
        // The parser itself is iterative, but dump() and the destructor are
        // not: a body of nested brackets is refused while it is read.
        doc = read_json_input(body, "the body", kMostJsonDepth);
    } catch (const std::invalid_argument& e) {
        bad_request(e.what());
    }
    if (!doc.is_object()) bad_request("the body must be a JSON object, got " + std::string(doc.type_name()));
    return doc;
}

// A whole number within [lowest, highest], or a 400 naming it.
long whole_number(const json& value, const std::string& name, long lowest, long highest) {
    if (!value.is_number_integer())
        bad_request(name + " must be a whole number, got " + std::string(value.type_name()));
    const auto n = value.get<std::int64_t>();
    if (n < lowest || n > highest)
        bad_request(name + " must be from " + std::to_string(lowest) + " to " + std::to_string(highest) + ", got " +
                    std::to_string(n));
    return static_cast<long>(n);
}

// The query string of a GET: only the parameters it knows, each once.
class Params {
public:
    Params(const QueryParams& params, std::initializer_list<const char*> known) : params_(params) {
        std::string list;
        for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
        for (auto it = params.begin(); it != params.end(); it = params.upper_bound(it->first)) {
            bool ok = false;
            for (const char* k : known) ok = ok || it->first == k;
            if (!ok)
                bad_request("unknown parameter '" + it->first + "'" +
                            (list.empty() ? " (this request takes none)" : "; the parameters are " + list));
            if (params.count(it->first) > 1) bad_request("parameter '" + it->first + "' is given more than once");
        }
    }

    std::optional<long> number(const char* name, long lowest, long highest) const {
        const auto it = params_.find(name);
        if (it == params_.end()) return std::nullopt;
        const std::string& text = it->second;
        long long n = 0;
        const auto r = std::from_chars(text.data(), text.data() + text.size(), n);
        if (r.ec != std::errc() || r.ptr != text.data() + text.size() || text.empty())
            bad_request(std::string(name) + " must be a whole number, got '" + text + "'");
        if (n < lowest || n > highest)
            bad_request(std::string(name) + " must be from " + std::to_string(lowest) + " to " +
                        std::to_string(highest) + ", got " + text);
        return static_cast<long>(n);
    }

private:
    const QueryParams& params_;
};

// The clip a path names, or 404.
StoredClip clip_of(sqlite3* db, const std::string& id) {
    std::int64_t clip_id = 0;
    const auto r = std::from_chars(id.data(), id.data() + id.size(), clip_id);
    if (r.ec != std::errc() || r.ptr != id.data() + id.size()) throw ApiError(404, "no clip " + id + " in this database");
    try {
        return load_clip(db, clip_id);
    } catch (const ClipRequestError& e) {
        throw ApiError(404, e.what());
    }
}

// A request about frames the clip cannot give is the client's mistake.
template <typename Body>
auto frames_of(Body&& body) -> decltype(body()) {
    try {
        return body();
    } catch (const ClipRequestError& e) {
        bad_request(e.what());
    }
}

double rounded(double v, double step) { return std::round(v / step) * step; }

// A frame as pose_sketch draws it (the same joints, text for text) and how
// far toward the viewer each joint lies, for drawing far limbs fainter.
struct DrawnPose {
    json joints;
    json depth;
};

class PoseDrawer {
public:
    PoseDrawer(sqlite3* db, ClipCache& clips) : db_(db), clips_(clips) {}

    DrawnPose draw(std::int64_t clip_id, long frame) {
        auto it = readers_.find(clip_id);
        if (it == readers_.end()) {
            auto clip = clips_.clip(db_, clip_id);
            clip->require_indexed("has no figure to draw");
            auto reader = std::make_unique<FigureReader>(db_, *clip);
            it = readers_.emplace(clip_id, Reader{std::move(clip), std::move(reader)}).first;
        }
        const ProjectedFigure figure = project_figure(it->second.reader->figure(frame), View::front());
        DrawnPose drawn{json::parse(sketch_to_json(figure.joints)), json::object()};
        const double reach = scale(figure);
        for (int r = 0; r < kRoleCount; ++r)
            drawn.depth[role_name(static_cast<Role>(r))] = rounded(figure.depth[r] / reach, 1e-3);
        return drawn;
    }

private:
    // Depth in units of the figure's reach on the picture (its joint
    // farthest from the pelvis), so that a page need not know the clip's units.
    static double scale(const ProjectedFigure& figure) {
        double reach = 0.0;
        for (const auto& joint : figure.joints.joints) reach = std::max(reach, std::hypot(joint->x, joint->y));
        return reach > 0 ? reach : 1.0;
    }

    struct Reader {
        std::shared_ptr<const StoredClip> clip;  // FigureReader keeps a reference to it
        std::unique_ptr<FigureReader> reader;
    };
    sqlite3* db_;
    ClipCache& clips_;
    std::map<std::int64_t, Reader> readers_;
};

json text_list(const std::string& comma_separated) {
    json list = json::array();
    std::size_t from = 0;
    while (from < comma_separated.size()) {
        const std::size_t end = std::min(comma_separated.find(',', from), comma_separated.size());
        if (end > from) list.push_back(comma_separated.substr(from, end - from));
        from = end + 1;
    }
    return list;
}

std::string safe_file_name(const std::string& name) {
    std::string out;
    for (unsigned char c : name)
        out += (std::isalnum(c) || c == '-' || c == '_' || c == '.') && c < 128 ? static_cast<char>(c) : '_';
    while (!out.empty() && out.front() == '.') out.erase(out.begin());  // no hidden files
    return out.empty() ? "clip" : out;
}

}  // namespace

json Api::info() {
    auto lease = pool_.acquire();
    sqlite3* db = lease.get();
    Statement counts(db, "SELECT count(*), coalesce(sum(frame_count), 0) FROM clips");
    counts.step();
    json out;
    out["version"] = version();
    out["clips"] = counts.column_int64(0);
    out["frames"] = counts.column_int64(1);
    counts.reset();
    out["index_config"] = json::parse(read_index_config_json(db));
    // How often the segments were read from the database by this process:
    // once per change of the index, however many workers search.
    out["index_loads"] = segment_index_loads();
    out["limits"] = {{"body_bytes", kMostBodyBytes}, {"count", kMostResults},     {"offset", kMostOffset},
                     {"poses", kMostPoses},          {"around", kMostAround},     {"export_frames", kMostExportFrames}};
    return out;
}

namespace {

// What a search request asks for: the drawing (or drawings), as JSON text,
// the options, and the page.
struct PageRequest {
    std::string drawing_text;
    json options = json::object();
    long offset = 0;
    long count = kDefaultResults;
};

// {"<drawing>": ..., "options": {...}, "offset": 0, "count": 12}; the
// drawing field is "sketch" (an object) or "sketches" (an array of them).
PageRequest page_request(const std::string& body, bool sequence) {
    const json request = parse_body(body);
    const char* field = sequence ? "sketches" : "sketch";
    PageRequest page;
    bool has_drawing = false;
    for (const auto& [key, value] : request.items()) {
        if (key == field) {
            if (value.is_string()) page.drawing_text = value.get<std::string>();
            else if (sequence ? value.is_array() : value.is_object()) page.drawing_text = value.dump();
            else if (sequence)
                bad_request("sketches must be a JSON array of 2 to 8 drawings, e.g. [{\"head\": [0, 1.9], ...}, {...}], got " +
                            std::string(value.type_name()));
            else
                bad_request("sketch must be a JSON object of joints, e.g. {\"head\": [0, 1.9], ...}, got " +
                            std::string(value.type_name()));
            has_drawing = true;
        } else if (key == "options") {
            if (!value.is_object()) bad_request("options must be a JSON object, got " + std::string(value.type_name()));
            page.options = value;
        } else if (key == "offset") {
            page.offset = whole_number(value, "offset", 0, kMostOffset);
        } else if (key == "count") {
            page.count = whole_number(value, "count", 1, kMostResults);
        } else {
            bad_request("unknown field '" + key + "'; the fields are " + field + ", options, offset, count");
        }
    }
    if (!has_drawing)
        bad_request(sequence ? "the body has no sketches: send {\"sketches\": [{\"head\": [0, 1.9], ...}, {...}]}"
                             : "the body has no sketch: send {\"sketch\": {\"head\": [0, 1.9], ...}}");
    if (page.options.contains("limit")) bad_request("options.limit is set by the page: ask with offset and count");
    // One more than the page, to tell whether another page follows.
    page.options["limit"] = page.offset + page.count + 1;
    return page;
}

// The answer to a page: the statement's rows (ranks after the offset), each
// made by `row`; the one row beyond the count only tells that another page follows.
template <typename Row>
json page_answer(const PageRequest& page, Statement& rows, Row&& row, std::chrono::steady_clock::time_point started) {
    json results = json::array();
    bool more = false;
    while (rows.step()) {
        if (static_cast<long>(results.size()) == page.count) {
            more = true;
            rows.reset();
            break;
        }
        results.push_back(row());
    }
    json out;
    out["offset"] = page.offset;
    out["count"] = page.count;
    out["more"] = more;
    out["results"] = std::move(results);
    out["options"] = page.options;
    out["options"].erase("limit");
    out["took_ms"] = rounded(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count(), 0.01);
    return out;
}

}  // namespace

json Api::search(const std::string& body) {
    const auto started = std::chrono::steady_clock::now();
    const PageRequest page = page_request(body, false);
    const std::string options_text = page.options.dump();
    // The same readers sketch_search runs, so that a mistake is a 400 with
    // their message, and only the server's own failures are a 500.
    try {
        const SearchOptions parsed = parse_search_options(options_text);
        parse_sketch_json(page.drawing_text, SketchParseOptions{parsed.canvas_coordinates});
    } catch (const std::invalid_argument& e) {
        bad_request(e.what());
    }

    auto lease = pool_.acquire();
    sqlite3* db = lease.get();
    Statement rows(db,
                   "SELECT s.rank, s.clip_id, c.name, s.start_frame, s.end_frame, s.frame_count, s.start_s, "
                   "s.duration_s, s.matched_parts, s.parts, s.frequency, s.score, s.best_frame "
                   "FROM sketch_search(?1, ?2) AS s JOIN clips AS c USING (clip_id) WHERE s.rank > ?3 ORDER BY s.rank");
    rows.bind_text(1, page.drawing_text).bind_text(2, options_text).bind(3, static_cast<std::int64_t>(page.offset));
    PoseDrawer drawer(db, lease.clips());
    return page_answer(page, rows, [&] {
        json r;
        r["rank"] = rows.column_int64(0);
        r["clip_id"] = rows.column_int64(1);
        r["clip"] = rows.column_text(2);
        r["start_frame"] = rows.column_int64(3);
        r["end_frame"] = rows.column_int64(4);
        r["frame_count"] = rows.column_int64(5);
        r["start_s"] = rows.column_double(6);
        r["duration_s"] = rows.column_double(7);
        r["matched_parts"] = rows.column_int64(8);
        r["parts"] = text_list(rows.column_text(9));
        r["frequency"] = rows.column_int64(10);
        r["score"] = rows.column_is_null(11) ? json(nullptr) : json(rows.column_double(11));
        r["best_frame"] = rows.column_int64(12);
        const DrawnPose pose = drawer.draw(r["clip_id"].get<std::int64_t>(), r["best_frame"].get<long>());
        r["pose"] = pose.joints;
        r["depth"] = pose.depth;
        return r;
    }, started);
}

json Api::sequence(const std::string& body) {
    const auto started = std::chrono::steady_clock::now();
    const PageRequest page = page_request(body, true);
    const std::string options_text = page.options.dump();
    try {
        const SequenceOptions parsed = parse_sequence_options(options_text);
        parse_sketches_json(page.drawing_text, SketchParseOptions{parsed.search.canvas_coordinates});
    } catch (const std::invalid_argument& e) {
        bad_request(e.what());
    }

    auto lease = pool_.acquire();
    sqlite3* db = lease.get();
    Statement rows(db,
                   "SELECT s.rank, s.clip_id, c.name, s.start_frame, s.end_frame, s.frames, s.score, s.matched_parts, "
                   "s.duration_s, s.start_frame * c.frame_time "
                   "FROM sketch_sequence(?1, ?2) AS s JOIN clips AS c USING (clip_id) WHERE s.rank > ?3 ORDER BY s.rank");
    rows.bind_text(1, page.drawing_text).bind_text(2, options_text).bind(3, static_cast<std::int64_t>(page.offset));
    PoseDrawer drawer(db, lease.clips());
    return page_answer(page, rows, [&] {
        json r;
        r["rank"] = rows.column_int64(0);
        r["clip_id"] = rows.column_int64(1);
        r["clip"] = rows.column_text(2);
        r["start_frame"] = rows.column_int64(3);
        r["end_frame"] = rows.column_int64(4);
        r["frames"] = json::parse(rows.column_text(5));
        r["score"] = rows.column_is_null(6) ? json(nullptr) : json(rows.column_double(6));
        r["matched_parts"] = rows.column_int64(7);
        r["duration_s"] = rows.column_double(8);
        r["start_s"] = rows.column_double(9);
        r["poses"] = json::array();
        r["depths"] = json::array();
        for (const auto& frame : r["frames"]) {
            const DrawnPose pose = drawer.draw(r["clip_id"].get<std::int64_t>(), frame.get<long>());
            r["poses"].push_back(pose.joints);
            r["depths"].push_back(pose.depth);
        }
        return r;
    }, started);
}

json Api::clip(const std::string& id, const QueryParams& params) {
    Params(params, {});
    auto lease = pool_.acquire();
    sqlite3* db = lease.get();
    const StoredClip clip = clip_of(db, id);
    Statement row(db, "SELECT source_path, sha256, byte_size FROM clips WHERE clip_id = ?");
    row.bind(1, clip.clip_id);
    row.step();
    json out;
    out["clip_id"] = clip.clip_id;
    out["name"] = clip.name;
    out["source_path"] = row.column_text(0);
    out["sha256"] = row.column_text(1);
    out["byte_size"] = row.column_int64(2);
    row.reset();
    out["frame_count"] = clip.frame_count;
    out["frame_time"] = clip.frame_time;
    out["fps"] = clip.frame_time > 0 ? rounded(1.0 / clip.frame_time, 0.001) : 0.0;
    out["duration_s"] = clip.frame_count * clip.frame_time;
    json skeleton;
    skeleton["skeleton_id"] = clip.skeleton_id;
    long joints = 0;
    for (const Joint& j : clip.skeleton.joints) joints += j.end_site ? 0 : 1;
    skeleton["joints"] = joints;
    skeleton["channels"] = clip.skeleton.channel_count;
    skeleton["up_axis"] = clip.up == UpAxis::z ? "z" : "y";
    skeleton["indexed"] = clip.indexed;
    skeleton["missing_roles"] = clip.indexed ? json(nullptr) : text_list(clip.missing_roles);
    json roles = json::object();
    for (int r = 0; r < kRoleCount; ++r) {
        const int joint = clip.mapping.joint[r];
        if (joint >= 0) roles[role_name(static_cast<Role>(r))] = clip.skeleton.joints[joint].name;
    }
    skeleton["roles"] = roles;
    out["skeleton"] = skeleton;
    return out;
}

json Api::pose(const std::string& id, const QueryParams& params) {
    const Params p(params, {"frame"});
    const auto frame = p.number("frame", 0, std::numeric_limits<std::int32_t>::max());
    if (!frame) bad_request("the frame is missing: ask for .../pose?frame=N");
    auto lease = pool_.acquire();
    sqlite3* db = lease.get();
    const StoredClip clip = clip_of(db, id);
    frames_of([&] {
        clip.check_frame(*frame);
        clip.require_indexed("has no figure to make a drawing of");
        return 0;
    });
    Statement sketch(db, "SELECT pose_sketch(?1, ?2)");
    sketch.bind(1, clip.clip_id).bind(2, static_cast<std::int64_t>(*frame));
    sketch.step();
    json out;
    out["clip_id"] = clip.clip_id;
    out["frame"] = *frame;
    out["joints"] = json::parse(sketch.column_text(0));
    sketch.reset();
    return out;
}

json Api::poses(const std::string& id, const QueryParams& params) {
    const Params p(params, {"first", "last", "around", "step", "camera"});
    constexpr long kFrames = std::numeric_limits<std::int32_t>::max();
    const auto first = p.number("first", 0, kFrames), last = p.number("last", 0, kFrames);
    if (!first || !last) bad_request("first and last are needed: ask for .../poses?first=A&last=B");
    const long around = p.number("around", 0, kMostAround).value_or(0);
    const long step = p.number("step", 1, kFrames).value_or(1);
    auto lease = pool_.acquire();
    sqlite3* db = lease.get();
    const StoredClip clip = clip_of(db, id);
    const long camera = p.number("camera", 0, kFrames).value_or(*first + (*last - *first) / 2);
    frames_of([&] {
        clip.check_range(*first, *last);
        clip.check_frame(camera);
        clip.require_indexed("has no figure to play");
        return 0;
    });
    const long from = std::max(0L, *first - around), to = std::min(clip.frame_count - 1, *last + around);
    const long poses = (to - from) / step + 1;
    if (poses > kMostPoses)
        bad_request("frames " + std::to_string(from) + " to " + std::to_string(to) + " by " + std::to_string(step) +
                    " are " + std::to_string(poses) + " poses, more than " + std::to_string(kMostPoses) +
                    " a request: ask with a step of at least " + std::to_string((to - from) / kMostPoses + 1));
    json out;
    out["clip_id"] = clip.clip_id;
    out["clip"] = clip.name;
    out["range"] = {{"first", *first}, {"last", *last}};
    out["first"] = from;
    out["last"] = to;
    out["step"] = step;
    out["camera"] = camera;
    out["frame_time"] = clip.frame_time;
    json roles = json::array();
    for (int r = 0; r < kRoleCount; ++r) roles.push_back(role_name(static_cast<Role>(r)));
    out["joints"] = roles;
    json frames = json::array(), list = json::array();
    for (const PlaybackPose& pose : playback_poses(db, clip, from, to, step, camera)) {
        frames.push_back(pose.frame);
        json flat = json::array();  // x, y, depth of each joint in the order of "joints"
        for (int r = 0; r < kRoleCount; ++r) {
            flat.push_back(rounded(pose.joints[r].x, 1e-3));
            flat.push_back(rounded(pose.joints[r].y, 1e-3));
            flat.push_back(rounded(pose.depth[r], 1e-3));
        }
        list.push_back(std::move(flat));
    }
    out["frames"] = std::move(frames);
    out["poses"] = std::move(list);
    return out;
}

Download Api::bvh(const std::string& id, const QueryParams& params) {
    const Params p(params, {"first", "last"});
    constexpr long kFrames = std::numeric_limits<std::int32_t>::max();
    const auto first = p.number("first", 0, kFrames), last = p.number("last", 0, kFrames);
    if (first.has_value() != last.has_value()) bad_request("first and last go together: give both or neither");
    auto lease = pool_.acquire();
    sqlite3* db = lease.get();
    const StoredClip clip = clip_of(db, id);
    std::optional<FrameRange> range;
    if (first) {
        frames_of([&] {
            clip.check_range(*first, *last);
            return 0;
        });
        range = FrameRange{*first, *last};
    }
    const long frames = range ? range->last - range->first + 1 : clip.frame_count;
    if (frames > kMostExportFrames)
        bad_request(std::to_string(frames) + " frames are more than " + std::to_string(kMostExportFrames) +
                    " a download: ask for a range, or use posesketch-load --export");
    std::ostringstream text;
    write_clip_bvh(db, clip.clip_id, range, text);
    Download out;
    out.filename = safe_file_name(clip.name) +
                   (range ? "_" + std::to_string(range->first) + "-" + std::to_string(range->last) : std::string()) +
                   ".bvh";
    out.body = text.str();
    return out;
}

std::string Api::motion_svg(const std::string& id, const QueryParams& params) {
    const Params p(params, {"first", "last", "poses"});
    constexpr long kFrames = std::numeric_limits<std::int32_t>::max();
    const auto first = p.number("first", 0, kFrames), last = p.number("last", 0, kFrames);
    if (!first || !last) bad_request("first and last are needed: ask for .../motion.svg?first=A&last=B");
    const long poses = p.number("poses", 1, 12).value_or(5);
    auto lease = pool_.acquire();
    sqlite3* db = lease.get();
    const StoredClip clip = clip_of(db, id);
    frames_of([&] {
        clip.check_range(*first, *last);
        clip.require_indexed("has no figure to draw");
        return 0;
    });
    Statement strip(db, "SELECT motion_svg(?1, ?2, ?3, ?4)");
    strip.bind(1, clip.clip_id).bind(2, static_cast<std::int64_t>(*first)).bind(3, static_cast<std::int64_t>(*last));
    strip.bind_text(4, json{{"poses", poses}, {"size", 160}}.dump());
    strip.step();
    std::string svg = strip.column_text(0);
    strip.reset();
    return svg;
}

}  // namespace posesketch
