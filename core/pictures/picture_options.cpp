#include "pictures/picture_options.h"

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "json/json_input.h"

namespace posesketch {

namespace {

std::string option_names(PictureKind kind) {
    switch (kind) {
        case PictureKind::pose: return "view, size, sketch, y_down (or canvas)";
        case PictureKind::sketch: return "size, y_down (or canvas)";
        case PictureKind::motion: return "view, size, poses";
    }
    return "";
}

bool takes(PictureKind kind, const std::string& name) {
    if (name == "size") return true;
    if (name == "view") return kind != PictureKind::sketch;
    if (name == "y_down" || name == "canvas") return kind != PictureKind::motion;
    if (name == "sketch") return kind == PictureKind::pose;
    if (name == "poses") return kind == PictureKind::motion;
    return false;
}

int read_whole_number(const nlohmann::json& v, const std::string& name, int lo, int hi) {
    const double d = v.is_number() ? v.get<double>() : std::nan("");
    if (!std::isfinite(d) || d != std::floor(d) || d < lo || d > hi)
        throw std::invalid_argument("option '" + name + "' must be a whole number from " + std::to_string(lo) +
                                    " to " + std::to_string(hi) + ", got " + describe_json_value(v));
    return static_cast<int>(d);
}

View read_view(const nlohmann::json& v) {
    if (v.is_string()) {
        const std::string name = v.get<std::string>();
        if (name == "front") return View::front();
        if (name == "side") return View::side();
        if (name == "top") return View::top();
    } else if (v.is_number() && std::isfinite(v.get<double>())) {
        // Any number of turns; kept in [0, 360) so that names and pictures agree.
        double degrees = std::fmod(v.get<double>(), 360.0);
        if (degrees < 0.0) degrees += 360.0;
        return {false, degrees == 360.0 ? 0.0 : degrees + 0.0};
    }
    throw std::invalid_argument(
        "option 'view' must be \"front\", \"side\" (from the performer's left), \"top\" or a number of "
        "degrees turned about the up axis, got " +
        (v.is_string() ? json_excerpt(v) : describe_json_value(v)));
}

}  // namespace

const char* picture_function_name(PictureKind kind) {
    switch (kind) {
        case PictureKind::pose: return "pose_svg";
        case PictureKind::sketch: return "sketch_svg";
        case PictureKind::motion: return "motion_svg";
    }
    return "?";
}

PictureOptions parse_picture_options(const std::string& json_text, PictureKind kind) {
    PictureOptions options;
    if (json_text.find_first_not_of(" \t\r\n") == std::string::npos) return options;
    const nlohmann::json doc = read_json_input(json_text, "options");
    if (doc.is_null()) return options;
    if (!doc.is_object()) throw std::invalid_argument("options must be a JSON object, got " + describe_json_value(doc));

    std::optional<bool> y_down, canvas;
    const nlohmann::json* sketch = nullptr;
    for (const auto& [name, value] : doc.items()) {
        if (!takes(kind, name))
            throw std::invalid_argument("unknown option " + quoted_excerpt(name) + "; the options of " +
                                        picture_function_name(kind) + " are " + option_names(kind));
        if (name == "view") {
            options.view = read_view(value);
        } else if (name == "size") {
            options.size = read_whole_number(value, name, kSmallestPictureSize, kLargestPictureSize);
        } else if (name == "poses") {
            options.poses = read_whole_number(value, name, 1, kMostStripPoses);
        } else if (name == "y_down" || name == "canvas") {
            if (!value.is_boolean())
                throw std::invalid_argument("option '" + name + "' must be true or false, got " +
                                            describe_json_value(value));
            (name == "y_down" ? y_down : canvas) = value.get<bool>();
        } else if (name == "sketch") {
            if (!value.is_object() && !value.is_string())
                throw std::invalid_argument(
                    "option 'sketch' must be a drawing, {\"head\": [x, y], ...} or a string holding one, got " +
                    describe_json_value(value));
            sketch = &value;
        }
    }
    if (y_down && canvas && *y_down != *canvas)
        throw std::invalid_argument("options 'y_down' and 'canvas' mean the same and must not disagree");
    options.y_down = y_down.value_or(canvas.value_or(false));
    if (sketch) {
        try {
            // Bounded in depth by parse_json_input above, so dump() cannot recurse far.
            options.sketch = parse_sketch_json(sketch->is_string() ? sketch->get<std::string>() : sketch->dump(),
                                               SketchParseOptions{options.y_down});
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("option 'sketch': ") + e.what());
        }
    }
    return options;
}

}  // namespace posesketch
