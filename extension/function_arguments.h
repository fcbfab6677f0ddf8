// Arguments and results of the posesketch scalar functions, read and written
// one way in all of them: NULL stays apart (a function given a NULL clip or
// frame returns NULL), a wrong type is an error naming the argument, and an
// error message always starts with the function's name.
#pragma once

#include <cstdint>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>

#include "sqlite_api.h"

namespace posesketch {

class ArgumentError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

// nullopt for NULL. An integer, or a real with a whole value (clients that
// send every number as a double); anything else throws ArgumentError
// "<name> must be an integer, got ...".
std::optional<std::int64_t> integer_argument(sqlite3_value* value, const char* name);
// The same as a frame number; whether the clip has that frame is the
// caller's to check (StoredClip::check_frame), so that the message can say.
std::optional<long> frame_argument(sqlite3_value* value, const char* name);

// nullopt for NULL; the text of any other value.
std::optional<std::string> text_argument(sqlite3_value* value);

void result_text(sqlite3_context* ctx, const std::string& text);
// "<function>: <message>"
void result_error(sqlite3_context* ctx, const char* function, const std::string& message);

// Runs a function's body; whatever it throws becomes the function's error.
template <typename Body>
void run_function(sqlite3_context* ctx, const char* function, Body&& body) {
    try {
        body();
    } catch (const std::bad_alloc&) {
        sqlite3_result_error_nomem(ctx);
    } catch (const std::exception& e) {
        result_error(ctx, function, e.what());
    }
}

}  // namespace posesketch
