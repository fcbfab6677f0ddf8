// The server's connections to its database: read-only (SQLITE_OPEN_READONLY
// and PRAGMA query_only, so that no request can ever write), each with the
// posesketch functions registered, handed out to one request at a time.
// They all read through one segment index in memory (the extension shares
// it between the connections of a process: segment_index_cache.h).
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sqlite_api.h"
#include "stored_clip.h"

namespace posesketch {

class ReadOnlyConnection {
public:
    // Throws std::runtime_error "PATH: cannot open ..." when the file cannot
    // be opened, SchemaError when it holds no posesketch database.
    explicit ReadOnlyConnection(const std::string& path);
    ~ReadOnlyConnection();
    ReadOnlyConnection(const ReadOnlyConnection&) = delete;
    ReadOnlyConnection& operator=(const ReadOnlyConnection&) = delete;
    sqlite3* get() const { return db_; }
    // The clips this connection has read, kept while the database does not
    // change: a page of results reads each skeleton once.
    ClipCache& clips() { return clips_; }

private:
    sqlite3* db_ = nullptr;
    ClipCache clips_;
};

class ConnectionPool {
public:
    // Opens one connection at once, so that a database that cannot be
    // served fails here; the others as requests need them, up to size.
    ConnectionPool(std::string path, int size);

    class Lease {
    public:
        Lease(ConnectionPool& pool, std::unique_ptr<ReadOnlyConnection> connection)
            : pool_(&pool), connection_(std::move(connection)) {}
        ~Lease();
        Lease(Lease&& other) noexcept = default;
        Lease(const Lease&) = delete;
        Lease& operator=(const Lease&) = delete;
        Lease& operator=(Lease&&) = delete;
        sqlite3* get() const { return connection_->get(); }
        ClipCache& clips() const { return connection_->clips(); }

    private:
        ConnectionPool* pool_;
        std::unique_ptr<ReadOnlyConnection> connection_;
    };

    // Waits while every connection is in use.
    Lease acquire();

    const std::string& path() const { return path_; }

private:
    void give_back(std::unique_ptr<ReadOnlyConnection> connection);

    std::string path_;
    int size_;
    int opened_ = 0;
    std::mutex mutex_;
    std::condition_variable returned_;
    std::vector<std::unique_ptr<ReadOnlyConnection>> idle_;
};

}  // namespace posesketch
