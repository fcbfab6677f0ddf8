// Checkpoints the WAL on a thread of its own while an import writes. Copying
// pages from the WAL into the database file (reads, writes, a sync) is about
// half of what the one writing thread would otherwise spend in the kernel;
// done beside it, the writer only appends. A passive checkpoint never blocks
// the writer, and the database's content does not depend on when it runs.
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "sqlite_api.h"

namespace posesketch {

class BackgroundCheckpoint {
public:
    // db: the writing connection, whose automatic checkpoints this replaces
    // (nothing happens unless its database is a file in WAL mode).
    explicit BackgroundCheckpoint(sqlite3* db);
    // Stops the thread and gives db its automatic checkpoints back.
    ~BackgroundCheckpoint();
    BackgroundCheckpoint(const BackgroundCheckpoint&) = delete;
    BackgroundCheckpoint& operator=(const BackgroundCheckpoint&) = delete;

private:
    static int on_commit(void* self, sqlite3* db, const char* schema, int wal_pages);
    void run();

    sqlite3* db_;
    std::string path_;
    std::string vfs_;
    int requested_at_ = 0;  // WAL size at the last request (writer's thread only)
    std::mutex mutex_;
    std::condition_variable wake_;
    bool wanted_ = false;
    bool stopping_ = false;
    std::thread thread_;
};

}  // namespace posesketch
