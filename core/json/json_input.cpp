#include "json/json_input.h"

#include <set>
#include <stdexcept>
#include <vector>

namespace posesketch {

namespace {

using nlohmann::json;

// Writes value as compact JSON until out holds more than kMaxExcerptBytes.
// Every level writes a byte before it descends, so the recursion is at most
// kMaxExcerptBytes deep whatever the value's depth.
void write_excerpt(const json& value, std::string& out) {
    if (out.size() > kMaxExcerptBytes) return;
    switch (value.type()) {
        case json::value_t::string:
            out += '"';
            out += excerpt(value.get_ref<const std::string&>());
            out += '"';
            return;
        case json::value_t::array: {
            out += '[';
            bool first = true;
            for (const json& element : value) {
                if (out.size() > kMaxExcerptBytes) return;
                if (!first) out += ',';
                first = false;
                write_excerpt(element, out);
            }
            out += ']';
            return;
        }
        case json::value_t::object: {
            out += '{';
            bool first = true;
            for (const auto& [key, element] : value.items()) {
                if (out.size() > kMaxExcerptBytes) return;
                if (!first) out += ',';
                first = false;
                out += '"' + excerpt(key) + "\":";
                write_excerpt(element, out);
            }
            out += '}';
            return;
        }
        case json::value_t::binary:
            out += "<binary>";
            return;
        default:  // numbers, booleans and null are short
            out += value.dump();
    }
}

}  // namespace

json parse_json_input(const std::string& text, const std::string& what, int max_depth) {
    const auto nul = text.find('\0');
    if (nul != std::string::npos)
        throw std::invalid_argument(what + ": a NUL byte at byte " + std::to_string(nul) +
                                    " (JSON text has none, and the parser would stop there)");
    // The keys of every open array or object (arrays' sets stay empty), so
    // that the stack follows the nesting whichever closes.
    std::vector<std::set<std::string>> open;
    const json::parser_callback_t check = [&](int depth, json::parse_event_t event, json& parsed) {
        switch (event) {
            case json::parse_event_t::object_start:
            case json::parse_event_t::array_start:
                // depth counts the arrays and objects around this one.
                if (depth >= max_depth)
                    throw std::invalid_argument(what + ": arrays and objects nest deeper than " +
                                                std::to_string(max_depth) + " levels");
                open.emplace_back();
                break;
            case json::parse_event_t::object_end:
            case json::parse_event_t::array_end:
                open.pop_back();
                break;
            case json::parse_event_t::key:
                if (!open.empty() && !open.back().insert(parsed.get<std::string>()).second)
                    throw std::invalid_argument(what + ": the key " + quoted_excerpt(parsed.get<std::string>()) +
                                                " is given twice in one object");
                break;
            default:
                break;
        }
        return true;
    };
    return json::parse(text, check);
}

json read_json_input(const std::string& text, const std::string& what, int max_depth) {
    const bool plural = !what.empty() && what.back() == 's';
    try {
        return parse_json_input(text, what, max_depth);
    } catch (const json::parse_error& e) {
        throw std::invalid_argument(what + (plural ? " are" : " is") + " not valid JSON: " + json_error_reason(e));
    } catch (const json::exception& e) {  // out_of_range: the parser's word for 1e999
        throw std::invalid_argument(what + (plural ? " hold" : " holds") +
                                    " a number out of range (not a finite number): " + json_error_reason(e));
    }
}

std::string json_error_reason(const json::exception& e) {
    std::string detail = e.what();
    const auto tag_end = detail.find("] ");
    if (tag_end != std::string::npos) detail = detail.substr(tag_end + 2);
    // The token the library quotes ("last read: '...'", "parsing '...'") is
    // the user's text, as long as it is, and may hold anything, quotes and
    // "; expected" included. It runs to the message's last quote, or to the
    // "; expected <what>" the parser adds after it, whose <what> is one of
    // its own few token names.
    static const char* const kExpected[] = {
        "'[', '{', or a literal", "true literal", "false literal", "null literal", "string literal",
        "number literal", "'['", "'{'", "']'", "'}'", "':'", "','", "<parse error>", "end of input",
        "unknown token", "<uninitialized>",
    };
    for (const char* lead : {"last read: '", "parsing '"}) {
        const auto start = detail.find(lead);
        if (start == std::string::npos) continue;
        const auto from = start + std::char_traits<char>::length(lead);
        auto to = std::string::npos;
        for (const char* expected : kExpected) {
            const std::string suffix = std::string("'; expected ") + expected;
            if (detail.size() >= from + suffix.size() &&
                detail.compare(detail.size() - suffix.size(), suffix.size(), suffix) == 0) {
                to = detail.size() - suffix.size();
                break;
            }
        }
        if (to == std::string::npos && detail.size() > from && detail.back() == '\'') to = detail.size() - 1;
        if (to != std::string::npos && to - from > kMaxExcerptBytes)
            detail = detail.substr(0, from - 1) + quoted_excerpt(std::string_view(detail).substr(from, to - from)) +
                     detail.substr(to + 1);
        break;
    }
    // Whatever the library wrote, the message stays short.
    constexpr std::size_t kMostBytes = 300;
    if (detail.size() > kMostBytes) {
        detail.resize(kMostBytes);
        detail += "...";
    }
    return detail;
}

std::string describe_json_value(const json& value) {
    if (value.is_null()) return "null";
    if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
    if (value.is_number()) return value.dump();
    if (value.is_string()) return "a string";
    if (value.is_array()) return "an array";
    if (value.is_object()) return "an object";
    return value.type_name();
}

std::string json_excerpt(const json& value) {
    std::string out;
    write_excerpt(value, out);
    if (out.size() > kMaxExcerptBytes) {
        out.resize(kMaxExcerptBytes);
        out += "...";
    }
    return out;
}

}  // namespace posesketch
