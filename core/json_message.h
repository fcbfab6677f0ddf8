// Pieces of error messages about JSON a user wrote: what went wrong in it,
// and what a value is, in plain words.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace posesketch {

// The reason in one of nlohmann json's exceptions, without the library's
// "[json.exception.parse_error.101] " tag: users read the position and what
// was wrong, not the library's error numbering.
inline std::string json_error_reason(const nlohmann::json::exception& e) {
    std::string detail = e.what();
    const auto tag_end = detail.find("] ");
    if (tag_end != std::string::npos) detail = detail.substr(tag_end + 2);
    return detail;
}

// What a value is, for messages that say what was expected instead: the
// number itself, true or false, null, or its kind ("a string", "an array").
inline std::string describe_json_value(const nlohmann::json& v) {
    if (v.is_null()) return "null";
    if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
    if (v.is_number()) return v.dump();
    if (v.is_string()) return "a string";
    if (v.is_array()) return "an array";
    if (v.is_object()) return "an object";
    return v.type_name();
}

}  // namespace posesketch
