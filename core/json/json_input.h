// JSON as users hand it in (a sketch, search options, index settings, import
// options, role overrides, picture options): parsed within fixed bounds, and
// described or echoed in messages only in short excerpts.
//
// The bounds exist because the text comes from SQL, inside someone else's
// process: nlohmann's parser itself is iterative, but anything that walks a
// value recursively (dump(), a comparison, our own readers) would overflow
// the stack on 100,000 nested '['. No input of ours needs more than a few
// levels, so kMaxJsonDepth leaves ample room. A NUL byte would end the text
// for nlohmann's lexer, silently dropping what follows it; a key given twice
// would silently keep only its last value. Both are errors here.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "base/excerpt.h"

namespace posesketch {

// Levels of arrays and objects, the outermost counted as 1.
constexpr int kMaxJsonDepth = 64;
// Parses text. Throws std::invalid_argument "<what>: reason" for a NUL byte,
// nesting deeper than max_depth or a key given twice in one object; lets
// nlohmann's own exceptions through for everything else (syntax, a number out
// of range), for the caller to word (json_error_reason).
nlohmann::json parse_json_input(const std::string& text, const std::string& what, int max_depth = kMaxJsonDepth);

// What every option parser calls (rig roles, index config, sketch, search,
// import and picture options, the server's request bodies): parse_json_input
// within max_depth levels, with nlohmann's own errors worded one way as
// std::invalid_argument: "<what> is not valid JSON: <reason>" for a syntax
// error, "<what> holds a number out of range (not a finite number):
// <reason>" for 1e999 (the verb is "are" and "hold" when what ends in "s":
// "search options are"). Never lets one of nlohmann's exceptions, or its
// "[json.exception...]" tag, through.
nlohmann::json read_json_input(const std::string& text, const std::string& what, int max_depth = kMaxJsonDepth);

// The reason in one of nlohmann's exceptions, without the library's
// "[json.exception.parse_error.101] " tag, with the token it quotes cut to
// kMaxExcerptBytes: users read the position and what was wrong.
std::string json_error_reason(const nlohmann::json::exception& e);

// What a value is, for messages that say what was expected instead: the
// number itself, true or false, null, or its kind ("a string", "an array").
std::string describe_json_value(const nlohmann::json& value);

// A value as a message shows it: compact JSON, cut after kMaxExcerptBytes
// with "...", bytes that would garble a terminal shown as \xNN. Never
// serialises the whole value, however large or deep.
std::string json_excerpt(const nlohmann::json& value);

}  // namespace posesketch
