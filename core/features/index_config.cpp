#include "features/index_config.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "json/json_input.h"

namespace posesketch {

namespace {

using nlohmann::json;
// Insertion order, so the stored text lists parts in METHOD order whatever
// the map's key order would be.
using nlohmann::ordered_json;

constexpr double kMaxHorizontalDeg = 360.0;
constexpr double kMaxVerticalDeg = 180.0;
constexpr double kMinCellDeg = 1.0;
// Exclusive bound: at 45° the caps would already hold bones tilted halfway
// to horizontal, whose direction a sketch does show.
constexpr double kMaxPolarCapDeg = 45.0;

[[noreturn]] void fail(const std::string& what) {
    throw std::invalid_argument("index config: " + what);
}

// Integral values are written without a fraction ("90", not "90.0"), which
// also folds -0 into 0, so that equal configs give equal bytes.
ordered_json canonical_number(double x) {
    constexpr double kExactIntegerLimit = 9007199254740992.0;  // 2^53
    if (x == std::floor(x) && std::fabs(x) < kExactIntegerLimit)
        return ordered_json(static_cast<std::int64_t>(x));
    return ordered_json(x);
}

double number_at(const json& value, const std::string& where) {
    if (!value.is_number())
        fail(where + ": expected a number, got " + std::string(value.type_name()) + " " + json_excerpt(value));
    return value.get<double>();
}

// range_text: how the allowed range reads in a message, e.g. "[1, 360]".
void check_range(double x, double low, double high, bool high_inclusive, const std::string& where,
                 const json& written, const char* range_text) {
    bool inside = std::isfinite(x) && x >= low && (high_inclusive ? x <= high : x < high);
    if (!inside) fail(where + ": " + json_excerpt(written) + " is out of range " + range_text);
}

// One number for both bones, or [first, second].
std::array<double, 2> cell_pair(const json& value, double max_deg, const std::string& where) {
    const char* range_text = max_deg == kMaxHorizontalDeg ? "[1, 360]" : "[1, 180]";
    std::array<double, 2> sizes{};
    if (value.is_array()) {
        if (value.size() != 2)
            fail(where + ": expected one number or a pair [first, second], got an array of " +
                 std::to_string(value.size()));
        for (std::size_t i = 0; i < 2; ++i) {
            std::string at = where + "[" + std::to_string(i) + "]";
            sizes[i] = number_at(value[i], at);
            check_range(sizes[i], kMinCellDeg, max_deg, true, at, value[i], range_text);
        }
    } else if (value.is_number()) {
        sizes[0] = sizes[1] = value.get<double>();
        check_range(sizes[0], kMinCellDeg, max_deg, true, where, value, range_text);
    } else {
        fail(where + ": expected one number or a pair [first, second], got " +
             std::string(value.type_name()) + " " + json_excerpt(value));
    }
    return sizes;
}

struct PartChange {
    std::string where;  // as the user wrote it, for messages
    std::vector<Part> parts;
    bool every_part;  // "all"
    const json* settings;
};

std::string known_parts_text() {
    std::string text;
    for (int p = 0; p < kPartCount; ++p) {
        text += part_name(static_cast<Part>(p));
        text += ", ";
    }
    return text + "all";
}

PartChange part_change(const std::string& name, const json& settings, const std::string& where) {
    PartChange change{where, {}, name == "all", &settings};
    if (name == "all") {
        for (int p = 0; p < kPartCount; ++p) change.parts.push_back(static_cast<Part>(p));
    } else if (auto part = part_from_name(name)) {
        change.parts.push_back(*part);
    } else {
        fail("unknown part " + quoted_excerpt(name) + " (expected " + known_parts_text() + ")");
    }
    if (!settings.is_object())
        fail(where + ": expected an object such as {\"horizontal_deg\": 90, \"vertical_deg\": 90}, got " +
             std::string(settings.type_name()) + " " + json_excerpt(settings));
    return change;
}

double polar_cap_at(const json& value, const std::string& where) {
    double cap = number_at(value, where);
    check_range(cap, 0.0, kMaxPolarCapDeg, false, where, value, "[0, 45) degrees");
    return cap == 0.0 ? 0.0 : cap;  // folds -0
}

void set_every_part_cap(double cap, IndexConfig& config) {
    config.polar_cap_deg = cap;
    config.part_polar_cap_deg.fill(std::nullopt);
}

void apply_part_change(const PartChange& change, IndexConfig& config) {
    for (const auto& [setting, value] : change.settings->items()) {
        std::string where = change.where + "." + setting;
        if (setting == "polar_cap_deg") {
            double cap = polar_cap_at(value, where);
            if (change.every_part) {
                set_every_part_cap(cap, config);
            } else {
                for (Part part : change.parts) config.part_polar_cap_deg[static_cast<int>(part)] = cap;
            }
            continue;
        }
        bool horizontal = setting == "horizontal_deg";
        if (!horizontal && setting != "vertical_deg")
            fail("unknown setting " + quoted_excerpt(where) + " (expected horizontal_deg, vertical_deg or polar_cap_deg)");
        auto sizes = cell_pair(value, horizontal ? kMaxHorizontalDeg : kMaxVerticalDeg, where);
        for (Part part : change.parts) {
            for (int bone = 0; bone < 2; ++bone) {
                BoneCells& cells = config.cells[static_cast<int>(part)][bone];
                (horizontal ? cells.horizontal_deg : cells.vertical_deg) = sizes[bone];
            }
        }
    }
}

// The cap most parts use, the smallest of a tie: chosen from the caps alone,
// so that the stored text does not depend on how they were set.
double shared_polar_cap(const IndexConfig& config) {
    double shared = 0.0;
    int shared_uses = 0;
    for (int p = 0; p < kPartCount; ++p) {
        double cap = config.polar_cap_for(static_cast<Part>(p));
        int uses = 0;
        for (int q = 0; q < kPartCount; ++q) uses += config.polar_cap_for(static_cast<Part>(q)) == cap;
        if (uses > shared_uses || (uses == shared_uses && cap < shared)) {
            shared = cap;
            shared_uses = uses;
        }
    }
    return shared;
}

}  // namespace

std::string IndexConfig::to_json() const {
    const double shared_cap = shared_polar_cap(*this);
    ordered_json parts = ordered_json::object();
    for (int p = 0; p < kPartCount; ++p) {
        ordered_json horizontal = ordered_json::array(), vertical = ordered_json::array();
        for (int bone = 0; bone < 2; ++bone) {
            horizontal.push_back(canonical_number(cells[p][bone].horizontal_deg));
            vertical.push_back(canonical_number(cells[p][bone].vertical_deg));
        }
        ordered_json part = {{"horizontal_deg", horizontal}, {"vertical_deg", vertical}};
        const double cap = polar_cap_for(static_cast<Part>(p));
        if (cap != shared_cap) part["polar_cap_deg"] = canonical_number(cap);
        parts[part_name(static_cast<Part>(p))] = part;
    }
    ordered_json doc = ordered_json::object();
    doc["cells"] = parts;
    doc["min_segment_seconds"] = canonical_number(min_segment_seconds);
    doc["polar_cap_deg"] = canonical_number(shared_cap);
    return doc.dump();
}

IndexConfig apply_index_config_json(const IndexConfig& base, const std::string& json_text) {
    const json doc = read_json_input(json_text, "index config");
    if (!doc.is_object())
        fail("expected a JSON object, got " + std::string(doc.type_name()) + " " + json_excerpt(doc));

    IndexConfig config = base;
    // "all" is applied before single parts whatever the order in the text, so
    // {"all": ..., "torso": ...} means "everything, except the torso". The
    // top-level cap, which is every part's, comes first of all.
    std::optional<double> every_part_cap;
    std::vector<PartChange> all_changes, part_changes;
    auto collect = [&](const std::string& name, const json& settings, const std::string& where) {
        PartChange change = part_change(name, settings, where);
        (name == "all" ? all_changes : part_changes).push_back(std::move(change));
    };

    for (const auto& [name, value] : doc.items()) {
        if (name == "cells") {
            if (!value.is_object())
                fail("cells: expected an object of parts, got " + std::string(value.type_name()) + " " +
                     json_excerpt(value));
            for (const auto& [part, settings] : value.items()) collect(part, settings, "cells." + part);
        } else if (name == "min_segment_seconds") {
            double seconds = number_at(value, name);
            check_range(seconds, 0.0, HUGE_VAL, false, name, value, "(a finite number of seconds >= 0)");
            config.min_segment_seconds = seconds == 0.0 ? 0.0 : seconds;
        } else if (name == "polar_cap_deg") {
            every_part_cap = polar_cap_at(value, name);
        } else if (name == "all" || part_from_name(name)) {
            collect(name, value, name);
        } else {
            fail("unknown setting " + quoted_excerpt(name) + " (expected a part name (" + known_parts_text() +
                 "), cells, min_segment_seconds or polar_cap_deg)");
        }
    }
    if (every_part_cap) set_every_part_cap(*every_part_cap, config);
    for (const auto& change : all_changes) apply_part_change(change, config);
    for (const auto& change : part_changes) apply_part_change(change, config);
    return config;
}

}  // namespace posesketch
