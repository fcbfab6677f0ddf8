// The options object of a search (search_options.h): {"limit": 20,
// "min_frames": 3, "tolerance_deg": 5, "rank": "paper", "y_down": true}.
#include "query/search_options.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "json/json_input.h"

namespace posesketch {
namespace {

constexpr long kMaxLimit = 100000;
constexpr double kMaxToleranceDeg = 45.0;
constexpr double kMaxDistinctSeconds = 60.0;
constexpr double kMaxViewToleranceDeg = 90.0;
constexpr double kMaxLengthWeightDeg = 180.0;

double read_number(const nlohmann::json& v, const char* name, double lo, double hi, const char* unit) {
    const double d = v.is_number() ? v.get<double>() : 0.0;
    if (!v.is_number() || !std::isfinite(d) || d < lo || d > hi) {
        char range[64];
        std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
        throw std::invalid_argument(std::string("search option '") + name + "' must be a number of " + unit +
                                    " in " + range + ", got " + describe_json_value(v));
    }
    return d;
}

std::string describe(const nlohmann::json& v) { return describe_json_value(v); }

// Accepts 20 and 20.0 alike (JavaScript clients send either), nothing else.
long read_whole_number(const nlohmann::json& v, const char* name, long lo, long hi) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v.is_number())
        throw std::invalid_argument(std::string("search option '") + name +
                                    "' must be a whole number in " + range + ", got " + describe(v));
    const double d = v.get<double>();
    if (!std::isfinite(d) || d != std::floor(d) || d < lo || d > hi)
        throw std::invalid_argument(std::string("search option '") + name +
                                    "' must be a whole number in " + range + ", got " + describe(v));
    return static_cast<long>(d);
}

bool read_bool(const nlohmann::json& v, const char* name) {
    if (!v.is_boolean())
        throw std::invalid_argument(std::string("search option '") + name +
                                    "' must be true or false, got " + describe(v));
    return v.get<bool>();
}

// A number of seconds in [0, kMaxGapSeconds].
constexpr double kMaxGapSeconds = 60.0;

double read_seconds(const nlohmann::json& v, const char* name) {
    const double d = v.is_number() ? v.get<double>() : -1.0;
    if (!v.is_number() || !std::isfinite(d) || d < 0.0 || d > kMaxGapSeconds)
        throw std::invalid_argument(std::string("search option '") + name +
                                    "' must be a number of seconds in [0, 60], got " + describe(v));
    return d;
}

// An option of a search built on this one (a sequence's): true when it took
// the name, false to let the name through as unknown.
using ExtraOption = std::function<bool(const std::string& name, const nlohmann::json& value)>;

// The search options of `json_text` onto default_search_options(), handing
// names the search does not know to `extra`; `extra_names` lists them for the
// message about an unknown option.
SearchOptions parse_options(const std::string& json_text, const ExtraOption& extra, const std::string& extra_names);

}  // namespace

const char* rank_mode_name(RankMode m) {
    switch (m) {
        case RankMode::paper: return "paper";
        case RankMode::shape: return "shape";
    }
    return "unknown";
}

double default_tolerance_deg(RankMode rank) {
    return rank == RankMode::shape ? 20.0 : 10.0;
}

double default_distinct_s(RankMode rank) { return rank == RankMode::shape ? 0.25 : 0.0; }

double default_length_weight_deg(RankMode rank) { return rank == RankMode::shape ? 20.0 : 0.0; }

SearchOptions default_search_options() {
    SearchOptions options;
    options.rank = RankMode::shape;
    options.tolerance_deg = default_tolerance_deg(options.rank);
    options.distinct_s = default_distinct_s(options.rank);
    options.length_weight_deg = default_length_weight_deg(options.rank);
    return options;
}

SearchOptions parse_search_options(const std::string& json_text) {
    return parse_options(json_text, [](const std::string&, const nlohmann::json&) { return false; }, "");
}

SequenceOptions parse_sequence_options(const std::string& json_text) {
    SequenceOptions sequence;
    const auto extra = [&](const std::string& name, const nlohmann::json& value) {
        if (name == "max_gap_s") sequence.max_gap_s = read_seconds(value, "max_gap_s");
        else if (name == "min_gap_s") sequence.min_gap_s = read_seconds(value, "min_gap_s");
        else if (name == "pose_limit") sequence.pose_limit = read_whole_number(value, "pose_limit", 1, kMaxLimit);
        else return false;
        return true;
    };
    sequence.search = parse_options(json_text, extra, ", max_gap_s, min_gap_s, pose_limit");
    if (sequence.min_gap_s > sequence.max_gap_s)
        throw std::invalid_argument("search option 'min_gap_s' (" + describe(sequence.min_gap_s) +
                                    ") must not exceed 'max_gap_s' (" + describe(sequence.max_gap_s) + ")");
    return sequence;
}

namespace {

SearchOptions parse_options(const std::string& json_text, const ExtraOption& extra, const std::string& extra_names) {
    SearchOptions options = default_search_options();
    if (json_text.find_first_not_of(" \t\r\n") == std::string::npos) return options;

    const nlohmann::json doc = read_json_input(json_text, "search options");
    if (doc.is_null()) return options;
    if (!doc.is_object())
        throw std::invalid_argument("search options must be a JSON object, got " + describe(doc));

    const nlohmann::json* y_down = nullptr;
    const nlohmann::json* canvas = nullptr;
    bool tolerance_given = false;
    bool distinct_given = false;
    bool length_weight_given = false;
    for (const auto& [name, value] : doc.items()) {
        if (name == "limit") {
            options.limit = read_whole_number(value, "limit", 1, kMaxLimit);
        } else if (name == "min_frames") {
            options.min_frames = read_whole_number(value, "min_frames", 1, 1000000000L);
        } else if (name == "tolerance_deg") {
            const double t = value.is_number() ? value.get<double>() : -1.0;
            if (!value.is_number() || !std::isfinite(t) || t < 0.0 || t > kMaxToleranceDeg)
                throw std::invalid_argument(
                    "search option 'tolerance_deg' must be a number of degrees in [0, 45], got " +
                    describe(value));
            options.tolerance_deg = t;
            tolerance_given = true;
        } else if (name == "rank") {
            const std::string mode = value.is_string() ? value.get<std::string>() : "";
            if (mode == "paper") options.rank = RankMode::paper;
            else if (mode == "shape") options.rank = RankMode::shape;
            else
                throw std::invalid_argument(
                    "search option 'rank' must be \"paper\" or \"shape\", got " +
                    (value.is_string() ? json_excerpt(value) : describe(value)));
        } else if (name == "distinct_s") {
            options.distinct_s = read_number(value, "distinct_s", 0.0, kMaxDistinctSeconds, "seconds");
            distinct_given = true;
        } else if (name == "length_weight_deg") {
            options.length_weight_deg = read_number(value, "length_weight_deg", 0.0, kMaxLengthWeightDeg, "degrees");
            length_weight_given = true;
        } else if (name == "mirror") {
            options.mirror = read_bool(value, "mirror");
        } else if (name == "view_deg") {
            options.view_deg = read_number(value, "view_deg", -360.0, 360.0, "degrees");
        } else if (name == "view_tolerance_deg") {
            options.view_tolerance_deg =
                read_number(value, "view_tolerance_deg", 0.0, kMaxViewToleranceDeg, "degrees");
        } else if (name == "y_down") {
            y_down = &value;
            options.canvas_coordinates = read_bool(value, "y_down");
        } else if (name == "canvas") {
            canvas = &value;
            options.canvas_coordinates = read_bool(value, "canvas");
        } else if (!extra(name, value)) {
            throw std::invalid_argument(
                "unknown search option " + quoted_excerpt(name) +
                "; the options are limit, min_frames, tolerance_deg, rank, distinct_s, mirror, view_deg, "
                "view_tolerance_deg, length_weight_deg, y_down (or canvas)" + extra_names);
        }
    }
    if (!tolerance_given) options.tolerance_deg = default_tolerance_deg(options.rank);
    if (!distinct_given) options.distinct_s = default_distinct_s(options.rank);
    if (!length_weight_given) options.length_weight_deg = default_length_weight_deg(options.rank);
    if (options.length_weight_deg > 0.0 && options.rank != RankMode::shape)
        throw std::invalid_argument(
            "search option 'length_weight_deg' needs the shape ranking, which scores each result's best frame");
    if (options.distinct_s > 0.0 && options.rank != RankMode::shape)
        throw std::invalid_argument(
            "search option 'distinct_s' needs the shape ranking, which finds each result's best frame; "
            "with \"rank\": \"paper\" every result is kept");
    if (y_down && canvas && y_down->get<bool>() != canvas->get<bool>())
        throw std::invalid_argument(
            "search options 'y_down' and 'canvas' mean the same and must not disagree");
    return options;
}

}  // namespace

}  // namespace posesketch
