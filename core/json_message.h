// The reason in one of nlohmann json's exceptions, without the library's
// "[json.exception.parse_error.101] " tag: users read the position and what
// was wrong, not the library's error numbering.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace posesketch {

inline std::string json_error_reason(const nlohmann::json::exception& e) {
    std::string detail = e.what();
    const auto tag_end = detail.find("] ");
    if (tag_end != std::string::npos) detail = detail.substr(tag_end + 2);
    return detail;
}

}  // namespace posesketch
