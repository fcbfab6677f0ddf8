// The libFuzzer targets, as functions: each fuzz executable calls one from
// LLVMFuzzerTestOneInput (fuzz_main.cpp), and fuzz_regressions_test.cpp
// replays the kept inputs (seeds/ and every crash or hang once found)
// through all of them in the ordinary test suite. A target returns 0, or
// calls std::abort() when an invariant breaks, which both report.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace posesketch::fuzz {

// The BVH reader: parses or fails as "path:line: reason"; what parses comes
// back bit for bit through the writer.
int bvh_reader(const std::uint8_t* data, std::size_t size);
// The whole ingest over memory (bvh_import of a BLOB): parse, kinematics,
// index and the SQLite writes into an in-memory database, rolled back after
// each input; what imports is whole, what fails leaves nothing.
int ingest(const std::uint8_t* data, std::size_t size);
// A drawn sketch: parsed, its candidate keys, and a search over a small index.
int sketch(const std::uint8_t* data, std::size_t size);
// Search options: parsed to values in their ranges, or a short error.
int search_options(const std::uint8_t* data, std::size_t size);
// Index settings: applied, written and read back to the same settings.
int index_config(const std::uint8_t* data, std::size_t size);
// Role overrides: read, written and read back, and a rig mapped with them.
int role_overrides(const std::uint8_t* data, std::size_t size);
// An index image as a database keeps it: decoded or refused; what decodes
// searches and encodes back to the same bytes.
int index_image(const std::uint8_t* data, std::size_t size);

// Messages a user's input may produce are short (excerpts, never the input).
void abort_if_long(const std::string& message);

}  // namespace posesketch::fuzz
