#include "connection_pool.h"

#include <stdexcept>

#include "database.h"
#include "statement.h"

extern "C" int sqlite3_posesketch_init(sqlite3* db, char** error_message, const sqlite3_api_routines* api);

namespace posesketch {

ReadOnlyConnection::ReadOnlyConnection(const std::string& path) {
    // One thread at a time uses a connection (the pool sees to it): SQLite's
    // own mutex on it would only cost.
    const int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr);
    try {
        if (rc != SQLITE_OK) throw_sqlite_error(db_, rc, path + ": cannot open");
        exec_sql(db_, "PRAGMA query_only = 1");
        // An import in another process holds the write lock for a moment
        // (in rollback-journal mode readers wait for its commit).
        sqlite3_busy_timeout(db_, 5000);
        const int init = sqlite3_posesketch_init(db_, nullptr, nullptr);
        if (init != SQLITE_OK) throw_sqlite_error(db_, init, "cannot register the posesketch functions");
        check_schema(db_);
    } catch (...) {
        sqlite3_close_v2(db_);
        throw;
    }
}

ReadOnlyConnection::~ReadOnlyConnection() { sqlite3_close_v2(db_); }

ConnectionPool::ConnectionPool(std::string path, int size) : path_(std::move(path)), size_(size) {
    if (size_ < 1) throw std::invalid_argument("a connection pool needs at least one connection");
    idle_.push_back(std::make_unique<ReadOnlyConnection>(path_));
    opened_ = 1;
}

ConnectionPool::Lease ConnectionPool::acquire() {
    std::unique_lock<std::mutex> lock(mutex_);
    returned_.wait(lock, [&] { return !idle_.empty() || opened_ < size_; });
    if (!idle_.empty()) {
        auto connection = std::move(idle_.back());
        idle_.pop_back();
        return Lease(*this, std::move(connection));
    }
    ++opened_;
    lock.unlock();
    try {
        return Lease(*this, std::make_unique<ReadOnlyConnection>(path_));
    } catch (...) {
        lock.lock();
        --opened_;
        returned_.notify_one();
        throw;
    }
}

void ConnectionPool::give_back(std::unique_ptr<ReadOnlyConnection> connection) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        idle_.push_back(std::move(connection));
    }
    returned_.notify_one();
}

ConnectionPool::Lease::~Lease() {
    if (connection_) pool_->give_back(std::move(connection_));
}

}  // namespace posesketch
