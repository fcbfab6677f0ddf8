// The one translation between SQLite and the posesketch code, used by every
// function and the sketch_search table: arguments read one way (NULL stays
// apart: a function given a NULL clip or frame returns NULL; a wrong type is
// an error naming the argument), results written one way, and every
// exception turned into SQLite's answer one way (sqlite_code_of): an error
// message always starts with the function's name, std::bad_alloc is
// SQLITE_NOMEM everywhere.
#pragma once

#include <cstdint>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>

#include "sqlite_api.h"
#include "statement.h"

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

// nullopt for NULL; the text of any other value, all of it (a NUL byte
// included: the callers that cannot take one refuse it).
std::optional<std::string> text_argument(sqlite3_value* value);

void result_text(sqlite3_context* ctx, const std::string& text);
// "<function>: <message>"; the message alone when function is "" (an
// import's error, which names its file first).
void result_error(sqlite3_context* ctx, const char* function, const std::string& message);

// SQLite's answer to the exception being handled (call it in a catch block):
// SQLITE_NOMEM for std::bad_alloc, an SqliteError's own code (SQLITE_ERROR
// where it has none), SQLITE_ERROR for anything else; `message` gets what()
// (empty for SQLITE_NOMEM, which SQLite words itself).
int sqlite_code_of_current_exception(std::string& message);

// Runs a function's body; whatever it throws becomes the function's error:
// "<function>: <message>", or SQLite's out-of-memory answer.
template <typename Body>
void run_function(sqlite3_context* ctx, const char* function, Body&& body) {
    try {
        body();
    } catch (...) {
        std::string message;
        if (sqlite_code_of_current_exception(message) == SQLITE_NOMEM) sqlite3_result_error_nomem(ctx);
        else result_error(ctx, function, message);
    }
}

// The same for a method of the sketch_search table: the error goes to the
// table's zErrMsg as "<name>: <message>"; returns the code for SQLite.
void set_table_error(sqlite3_vtab* table, const char* name, const std::string& message);
template <typename Body>
int run_table_method(sqlite3_vtab* table, const char* name, Body&& body) {
    try {
        body();
        return SQLITE_OK;
    } catch (...) {
        std::string message;
        const int code = sqlite_code_of_current_exception(message);
        if (code != SQLITE_NOMEM) set_table_error(table, name, message);
        return code;
    }
}

}  // namespace posesketch
