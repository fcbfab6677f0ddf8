#include "sql_translation.h"

#include <charconv>
#include <cmath>

namespace posesketch {

namespace {

std::string kind_of(sqlite3_value* value) {
    switch (sqlite3_value_type(value)) {
        case SQLITE_TEXT: return "a text value";
        case SQLITE_BLOB: return "a blob";
        case SQLITE_FLOAT: {
            const double d = sqlite3_value_double(value);
            if (!std::isfinite(d)) return "a real that is not finite";
            char text[32];
            const auto written = std::to_chars(text, text + sizeof text, d);
            return "the real " + std::string(text, written.ptr);
        }
        default: return "a value of another type";
    }
}

}  // namespace

std::optional<std::int64_t> integer_argument(sqlite3_value* value, const char* name) {
    switch (sqlite3_value_type(value)) {
        case SQLITE_NULL: return std::nullopt;
        case SQLITE_INTEGER: return sqlite3_value_int64(value);
        case SQLITE_FLOAT: {
            const double d = sqlite3_value_double(value);
            // 2^63 itself does not fit; below it every whole double does.
            if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9223372036854775808.0)
                return static_cast<std::int64_t>(d);
            break;
        }
        default: break;
    }
    throw ArgumentError(std::string(name) + " must be an integer, got " + kind_of(value));
}

std::optional<long> frame_argument(sqlite3_value* value, const char* name) {
    static_assert(sizeof(long) == sizeof(std::int64_t), "a frame number is read as a 64-bit long");
    const auto frame = integer_argument(value, name);
    if (!frame) return std::nullopt;
    return static_cast<long>(*frame);
}

std::optional<std::string> text_argument(sqlite3_value* value) {
    if (sqlite3_value_type(value) == SQLITE_NULL) return std::nullopt;
    const unsigned char* text = sqlite3_value_text(value);
    if (!text) return std::string();
    return std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(sqlite3_value_bytes(value)));
}

void result_text(sqlite3_context* ctx, const std::string& text) {
    sqlite3_result_text64(ctx, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
}

int sqlite_code_of_current_exception(std::string& message) {
    try {
        throw;
    } catch (const std::bad_alloc&) {
        message.clear();
        return SQLITE_NOMEM;
    } catch (const SqliteError& e) {
        message = e.what();
        return e.code() == SQLITE_OK ? SQLITE_ERROR : e.code();
    } catch (const std::exception& e) {
        message = e.what();
        return SQLITE_ERROR;
    } catch (...) {
        message = "unknown error";
        return SQLITE_ERROR;
    }
}

void set_table_error(sqlite3_vtab* table, const char* name, const std::string& message) {
    sqlite3_free(table->zErrMsg);
    table->zErrMsg = sqlite3_mprintf("%s: %s", name, message.c_str());
}

void result_error(sqlite3_context* ctx, const char* function, const std::string& message) {
    const std::string full = *function ? std::string(function) + ": " + message : message;
    sqlite3_result_error(ctx, full.c_str(), static_cast<int>(full.size()));
}

}  // namespace posesketch
