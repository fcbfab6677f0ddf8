// A VFS over SQLite's "unix" that starts the kernel's write-back of the
// database and its WAL while they are being written, instead of leaving it
// all to the fsyncs at the end. An import writes every page twice: into the
// WAL as it goes, and into the database at the checkpoint; each of those
// files is then synced once (the WAL before the checkpoint copies from it,
// the database before the WAL may start over). Linux keeps dirty pages in
// memory for up to a minute, so each fsync found tens of MB still to write
// and the loader waited for the disk with nothing else to do: about a
// quarter of the wall time of a 60 MB file (docs/ingest-bench.md). Here,
// every few MB written to a file ask for those bytes to go to the disk now
// (sync_file_range(SYNC_FILE_RANGE_WRITE), which does not wait), so that the
// disk writes while the loader parses and copies, and the fsyncs find little
// left. It changes when bytes reach the disk, never which bytes nor when
// SQLite syncs: what is durable after each sync is what it was.
#pragma once

#include <cstdint>

#include "sqlite_api.h"

namespace posesketch {

// The VFS's name, for sqlite3_open_v2. Registered on the first call (not as
// the default VFS); nullptr when it cannot be (no "unix" VFS), in which case
// SQLite's default VFS serves.
const char* write_behind_vfs();

// Write-backs asked for so far, by every file of this process.
std::uint64_t write_behind_requests();

}  // namespace posesketch
