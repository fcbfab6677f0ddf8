#pragma once
namespace posesketch {
// The library's version, CMake's project version: returned by SQL's
// posesketch_version() and printed by every program's --version.
const char* version();
// The database schema version this build reads and writes (sql/schema.sql).
constexpr int kSchemaVersion = 4;
}  // namespace posesketch
