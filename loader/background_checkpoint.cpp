#include "background_checkpoint.h"

#include "database.h"

namespace posesketch {

namespace {

// SQLite's own automatic checkpoint size: new WAL pages since the last request.
constexpr int kCheckpointPages = 1000;
// The WAL starts over only once a checkpoint has caught up with it before a
// transaction begins, which a background checkpoint never does while the
// writer commits every few milliseconds; past this size the writer catches
// it up itself, so that the WAL stays bounded (64 MiB at the 16 KiB pages of
// a new database, 32 MiB at 8 KiB).
constexpr int kCatchUpPages = 4096;

}  // namespace

BackgroundCheckpoint::BackgroundCheckpoint(sqlite3* db) : db_(db) {
    const char* file = sqlite3_db_filename(db, "main");
    if (!file || !*file || journal_mode(db) != "wal") return;
    path_ = file;
    // The writer's VFS, so that this connection's writes are treated as its own.
    sqlite3_vfs* vfs = nullptr;
    if (sqlite3_file_control(db, "main", SQLITE_FCNTL_VFS_POINTER, &vfs) == SQLITE_OK && vfs) vfs_ = vfs->zName;
    thread_ = std::thread([this] { run(); });
    sqlite3_wal_hook(db_, &BackgroundCheckpoint::on_commit, this);
}

BackgroundCheckpoint::~BackgroundCheckpoint() {
    if (!thread_.joinable()) return;
    sqlite3_wal_autocheckpoint(db_, kCheckpointPages);
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

int BackgroundCheckpoint::on_commit(void* self, sqlite3* db, const char* schema, int wal_pages) {
    auto* checkpoint = static_cast<BackgroundCheckpoint*>(self);
    if (wal_pages < checkpoint->requested_at_) checkpoint->requested_at_ = 0;  // the WAL started over
    if (wal_pages >= kCatchUpPages) {
        // Busy while the background one runs; the next commit tries again.
        sqlite3_wal_checkpoint_v2(db, schema, SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
    } else if (wal_pages - checkpoint->requested_at_ >= kCheckpointPages) {
        checkpoint->requested_at_ = wal_pages;
        {
            std::lock_guard<std::mutex> lock(checkpoint->mutex_);
            checkpoint->wanted_ = true;
        }
        checkpoint->wake_.notify_one();
    }
    return SQLITE_OK;
}

void BackgroundCheckpoint::run() {
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(path_.c_str(), &db, SQLITE_OPEN_READWRITE, vfs_.empty() ? nullptr : vfs_.c_str()) != SQLITE_OK) {
        // Without a connection of its own the WAL just grows until the
        // writer's last commit checkpoints it at close.
        sqlite3_close(db);
        return;
    }
    sqlite3_exec(db, "PRAGMA synchronous = NORMAL", nullptr, nullptr, nullptr);
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return wanted_ || stopping_; });
        if (stopping_) break;
        wanted_ = false;
        lock.unlock();
        // Busy (another checkpoint running) or not: the next commit asks again.
        sqlite3_wal_checkpoint_v2(db, "main", SQLITE_CHECKPOINT_PASSIVE, nullptr, nullptr);
        lock.lock();
    }
    lock.unlock();
    sqlite3_close(db);
}

}  // namespace posesketch
